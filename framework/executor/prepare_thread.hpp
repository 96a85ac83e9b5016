#pragma once
// The executor's second thread (--threads 2): runs one component's prepare_next_update() while
// the main thread updates the components after it. One job at a time; post() and wait() are
// called by the main thread only, allocation-free. The helper spins for a while after a job (the
// next one comes within a tick), then sleeps on the atomic until posted, so an idle run (paced to
// real time, waiting on a peer) does not burn its core.

#include <atomic>
#include <exception>
#include <thread>

namespace wbc {

class Component;

class PrepareThread {
 public:
  PrepareThread();
  ~PrepareThread();  // waits for a job in flight, then ends the thread
  PrepareThread(const PrepareThread&) = delete;
  PrepareThread& operator=(const PrepareThread&) = delete;

  // Starts c->prepare_next_update() on the helper (after the job before, if any, is done).
  void post(Component* c);
  // Returns once no job is in flight. If the last job threw, rethrows its exception here.
  void wait();

 private:
  enum State : int { Idle, Posted, Quit };
  void loop();
  std::atomic<int> state_{Idle};
  Component* job_ = nullptr;
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace wbc
