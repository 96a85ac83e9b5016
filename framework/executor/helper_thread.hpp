#pragma once
// The executor's second thread (--threads 2): runs, in the order posted, the executor's jobs (a
// plant's prepare_next_update(), the second stage of a tick) while the main thread updates the
// other components. post(), wait() and drain() are called by
// the main thread only and do not allocate. The helper spins for a while after a job (the next
// one comes within a tick), then sleeps on the atomic until posted, so an idle run (paced to real
// time, waiting on a peer) does not burn its core.

#include <atomic>
#include <cstdint>
#include <exception>
#include <thread>
#include <vector>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace wbc {

// What a thread does on each turn of a spin-wait: a pause that lets the core breathe.
inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  _mm_pause();
#else
  std::this_thread::yield();
#endif
}

class HelperThread {
 public:
  // At most `capacity` jobs posted and not yet done.
  explicit HelperThread(std::size_t capacity);
  ~HelperThread();  // drains, then ends the thread
  HelperThread(const HelperThread&) = delete;
  HelperThread& operator=(const HelperThread&) = delete;

  // Queues fn(context); returns the job's number for wait().
  std::uint64_t post(void (*fn)(void*), void* context);
  // Returns once job `job` is done (and every one before it); rethrows what that job threw.
  void wait(std::uint64_t job);
  // Returns once every job posted is done; what they threw is dropped.
  void drain();

 private:
  struct Job {
    void (*fn)(void*) = nullptr;
    void* context = nullptr;
    std::exception_ptr error;  // written by the helper before it counts the job done
  };
  void loop();
  std::vector<Job> jobs_;                    // a ring of `capacity` jobs
  std::uint64_t posted_ = 0;                 // main thread only
  std::atomic<std::uint64_t> published_{0};  // jobs the helper may run
  std::atomic<std::uint64_t> done_{0};       // jobs it has run
  std::atomic<bool> quit_{false};
  std::thread thread_;
};

}  // namespace wbc
