#include "executor/helper_thread.hpp"

#include <chrono>


namespace wbc {

namespace {
// How long the helper spins for the next job before it sleeps: longer than a tick at 1 kHz.
constexpr auto kSpin = std::chrono::microseconds(2000);
}  // namespace

HelperThread::HelperThread(std::size_t capacity) : jobs_(capacity ? capacity : 1), thread_([this] { loop(); }) {}

HelperThread::~HelperThread() {
  drain();
  quit_.store(true, std::memory_order_release);
  published_.store(posted_ + 1, std::memory_order_release);  // wakes it; no job has that number
  published_.notify_one();
  thread_.join();
}

std::uint64_t HelperThread::post(void (*fn)(void*), void* context) {
  // The slot is the job's `capacity` before: it must be done.
  if (posted_ >= jobs_.size())
    while (done_.load(std::memory_order_acquire) <= posted_ - jobs_.size()) cpu_relax();
  Job& j = jobs_[posted_ % jobs_.size()];
  j.fn = fn;
  j.context = context;
  j.error = nullptr;
  ++posted_;
  published_.store(posted_, std::memory_order_release);
  published_.notify_one();  // a system call only when the helper sleeps
  return posted_;
}

void HelperThread::wait(std::uint64_t job) {
  while (done_.load(std::memory_order_acquire) < job) cpu_relax();
  Job& j = jobs_[(job - 1) % jobs_.size()];
  if (j.error) {
    std::exception_ptr e = j.error;
    j.error = nullptr;
    std::rethrow_exception(e);
  }
}

void HelperThread::drain() {
  while (done_.load(std::memory_order_acquire) < posted_) cpu_relax();
}

void HelperThread::loop() {
  std::uint64_t next = 0;  // jobs run so far
  for (;;) {
    // Spin, then sleep, until posted (or told to quit).
    std::uint64_t p = published_.load(std::memory_order_acquire);
    const auto until = std::chrono::steady_clock::now() + kSpin;
    while (p == next && std::chrono::steady_clock::now() < until) {
      cpu_relax();
      p = published_.load(std::memory_order_acquire);
    }
    while (p == next) {
      published_.wait(p, std::memory_order_acquire);
      p = published_.load(std::memory_order_acquire);
    }
    if (quit_.load(std::memory_order_acquire)) return;  // every job was done before
    for (; next < p; ++next) {
      Job& j = jobs_[next % jobs_.size()];
      try {
        j.fn(j.context);
      } catch (...) {
        j.error = std::current_exception();
      }
      done_.store(next + 1, std::memory_order_release);
    }
  }
}

}  // namespace wbc
