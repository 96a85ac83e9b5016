#pragma once
// Runs a configured graph at its base rate: each tick updates the components in execution order
// (a component with divider k on ticks 0, k, 2k ...), then refreshes the delay buffers and hands
// the logged ports to the logger. Nothing here allocates after start(). Faster than real time
// unless `realtime` is set.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <vector>

#include "executor/prepare_thread.hpp"
#include "executor/tick_times.hpp"
#include "executor/timing_histogram.hpp"
#include "graph/graph.hpp"
#include "log/port_logger.hpp"

namespace wbc {

struct ExecutorOptions {
  bool realtime = false;  // pace ticks to the wall clock
  bool profile = true;    // time every update (two clock reads per component per tick)
  // 2: a plant's prepare_next_update() runs on a second thread (PrepareThread) from the end of
  // its update while the components after it update, until its next update; the same bits as 1.
  int threads = 1;
  PortLogger* logger = nullptr;
  const std::atomic<bool>* interrupt = nullptr;  // set from a signal handler to stop cleanly
};

class Executor : public TickHost {
 public:
  Executor(Graph& graph, ExecutorOptions options);
  // Calls start() in execution order. Throws RunError naming the instance.
  void start();
  // One tick; false once a component requested a stop (or the interrupt flag is set).
  // Throws RunError naming the instance whose update threw.
  bool step();
  // Runs up to max_ticks (0: until a stop is requested).
  void run(std::uint64_t max_ticks);
  void set_logger(PortLogger* logger) { options_.logger = logger; }
  // Calls stop() in reverse order on the components that were started (after a prepare in
  // flight is done); never throws.
  // Returns the first error message, if any.
  std::string stop();

  std::uint64_t ticks() const { return tick_; }
  double sim_time() const { return static_cast<double>(tick_) / rate_hz_; }
  const char* stop_reason() const { return stop_reason_; }
  const TimingHistogram& tick_timing() const { return tick_hist_; }
  // Per tick, the updates of every component but the plant (profile mode only).
  const TimingHistogram& control_timing() const { return control_hist_; }
  const TimingHistogram& timing(size_t instance) const { return entries_[instance].hist; }
  // The last tick's update time of every component (profile mode only), for a per-tick log.
  const TickTimes& tick_times() const { return tick_times_; }
  // For a progress thread: ticks completed so far.
  std::uint64_t progress() const { return progress_.load(std::memory_order_relaxed); }
  void prepare_before(std::size_t slot) override;
  // Component::held(on) of every started component. Throws RunError naming the instance.
  void hold(bool on) override;

 private:
  struct Entry {
    Component* component;
    const Instance* instance;
    int divider;
    int countdown;
    bool plant;
    bool prepared;  // prepare_next_update() ran since the last update
    Tick tick;
    TimingHistogram hist;
  };
  Graph& graph_;
  ExecutorOptions options_;
  double rate_hz_;
  std::vector<Entry> entries_;
  std::uint64_t tick_ = 0;
  size_t started_ = 0;
  const char* stop_reason_ = nullptr;
  TimingHistogram tick_hist_, control_hist_;
  TickTimes tick_times_;
  std::chrono::steady_clock::time_point wall_start_;
  std::atomic<std::uint64_t> progress_{0};
  std::unique_ptr<PrepareThread> prepare_thread_;  // threads == 2
  Entry* preparing_ = nullptr;                     // its job in flight, if any
  void finish_prepare();                           // waits for that job; RunError if it threw
};

}  // namespace wbc
