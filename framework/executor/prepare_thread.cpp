#include "executor/prepare_thread.hpp"

#include <chrono>

#include "wbc/component.hpp"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define WBC_CPU_RELAX() _mm_pause()
#else
#define WBC_CPU_RELAX() std::this_thread::yield()
#endif

namespace wbc {

namespace {
// How long the helper spins for the next job before it sleeps: longer than a tick at 1 kHz.
constexpr auto kSpin = std::chrono::microseconds(2000);
}  // namespace

PrepareThread::PrepareThread() : thread_([this] { loop(); }) {}

PrepareThread::~PrepareThread() {
  while (state_.load(std::memory_order_acquire) == Posted) WBC_CPU_RELAX();
  state_.store(Quit, std::memory_order_release);
  state_.notify_one();
  thread_.join();
}

void PrepareThread::post(Component* c) {
  wait();
  job_ = c;
  state_.store(Posted, std::memory_order_release);
  state_.notify_one();  // a system call only when the helper sleeps
}

void PrepareThread::wait() {
  while (state_.load(std::memory_order_acquire) == Posted) WBC_CPU_RELAX();
  if (error_) {
    std::exception_ptr e = error_;
    error_ = nullptr;
    std::rethrow_exception(e);
  }
}

void PrepareThread::loop() {
  for (;;) {
    // Spin, then sleep, until posted (or told to quit).
    int s = state_.load(std::memory_order_acquire);
    const auto until = std::chrono::steady_clock::now() + kSpin;
    while (s == Idle && std::chrono::steady_clock::now() < until) {
      WBC_CPU_RELAX();
      s = state_.load(std::memory_order_acquire);
    }
    while (s == Idle) {
      state_.wait(Idle, std::memory_order_acquire);
      s = state_.load(std::memory_order_acquire);
    }
    if (s == Quit) return;
    try {
      job_->prepare_next_update();
    } catch (...) {
      error_ = std::current_exception();
    }
    state_.store(Idle, std::memory_order_release);
  }
}

}  // namespace wbc
