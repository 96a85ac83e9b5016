#pragma once
// The unit a plugin provides. Lifecycle: declare (ports, parameters) -> parameters set ->
// configure -> start -> update per tick -> stop. Only update() runs in the real-time loop: it must
// not allocate, block or do I/O. Exceptions from any callback are reported with the instance name.

#include <atomic>
#include <cstddef>
#include <cstdint>

#include "wbc/interface.hpp"
#include "wbc/summary.hpp"

namespace wbc {

// What a Tick can ask of the host that runs it, besides a stop (implemented by the executor).
class TickHost {
 public:
  // Runs prepare_next_update() of the components before `slot` in execution order whose last
  // update has not been prepared for yet.
  virtual void prepare_before(std::size_t slot) = 0;
  // Tells every component that the run is held, or goes on again (Component::held).
  virtual void hold(bool on) = 0;

 protected:
  ~TickHost() = default;
};

// What update() is told about the current tick; made by the executor.
class Tick {
 public:
  std::uint64_t index = 0;  // base-rate tick number since start
  double time = 0.0;        // index / base rate, seconds
  double dt = 0.0;          // this component's period, seconds

  // Ends the run after this tick (the plan is done, the robot fell ...). reason must be a
  // string literal or otherwise outlive the run.
  void request_stop(const char* reason) const {
    if (!*stop_reason_) *stop_reason_ = reason;
  }

  // A component about to block on I/O (a DDS link waiting for its peer) calls this first: the
  // host runs, meanwhile, the prepare_next_update() of the components that updated before it.
  void about_to_wait() const {
    if (host_) host_->prepare_before(slot_);
  }

  // A component that holds the run inside its update() (a viewer its user paused) calls this
  // with true before it waits and with false before it lets the run go on: the host tells every
  // component, so that a link can tell its peer process that the time is held, not lost.
  void hold(bool on) const {
    if (host_) host_->hold(on);
  }

  explicit Tick(const char** stop_reason, TickHost* host = nullptr, std::size_t slot = 0)
      : stop_reason_(stop_reason), host_(host), slot_(slot) {}

 private:
  const char** stop_reason_;
  TickHost* host_;
  std::size_t slot_;
};

class Component {
 public:
  virtual ~Component() = default;
  virtual void declare(Interface& io) = 0;
  // Parameters are in the members; check combinations (throw ParamError), size buffers.
  virtual void configure() {}
  // Inputs are wired and readable; last chance to allocate.
  virtual void start() {}
  virtual void update(const Tick& tick) = 0;
  // Optional: work of the next update() that no input can change (a simulator's half of its next
  // physics step that does not depend on the command), done early when another component of the
  // process is about to wait on I/O (Tick::about_to_wait), at most once between two updates.
  // update() must give the same result whether it ran or not. Real-time rules as update().
  virtual void prepare_next_update() {}
  // Optional: the first part of this tick's update(), reading only the inputs declared .early()
  // (Interface::PortBuilder) and writing only the component's own state and outputs. The
  // executor calls it before update() on every tick the component updates, on the same thread:
  // right before it, or (--threads 2, where such a component and those downstream of it run on
  // the second thread) as soon as the early inputs are written, while the main thread is still
  // updating the components that write the others. Real-time rules as update().
  virtual void early_update(const Tick& /*tick*/) {}
  virtual void stop() {}
  // The run is held by a component's update() (Tick::hold), or goes on again. Called from that
  // update, on the loop's thread; a pause is not real time: a link may write to its peer here.
  virtual void held(bool /*on*/) {}
  // Keys this component adds to the run summary.
  virtual void summarize(Summary&) const {}
  // Called once when the run summary is complete (every component's keys and the host's), before
  // the process exits; not real-time. A bridge forwards it to its peer process.
  virtual void finish(const Summary&) {}
  // A short word on where the run is ("left support", ...) for the host's progress line, or
  // null. Called from another thread while update() runs: return a string literal kept in an
  // std::atomic<const char*>, nothing else.
  virtual const char* progress() const { return nullptr; }

 protected:
  // Seconds between two updates of this component (graph rate / its rate); set before configure.
  double period() const { return period_; }
  // True once the run has been asked to stop (SIGINT / SIGTERM to the host). A component that
  // waits long — for a peer in configure() or start(), for a first message — checks it at least
  // every 20 ms and gives up: the host then ends the run promptly and writes its summary.
  bool interrupted() const { return interrupt_ && interrupt_->load(std::memory_order_relaxed); }

 private:
  friend void set_component_period(Component&, double);
  friend void set_component_interrupt(Component&, const std::atomic<bool>*);
  double period_ = 0.0;
  const std::atomic<bool>* interrupt_ = nullptr;
};

inline void set_component_period(Component& c, double seconds) { c.period_ = seconds; }
inline void set_component_interrupt(Component& c, const std::atomic<bool>* flag) { c.interrupt_ = flag; }

}  // namespace wbc
