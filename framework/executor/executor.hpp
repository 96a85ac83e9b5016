#pragma once
// Runs a configured graph at its base rate: each tick updates the components in execution order
// (a component with divider k on ticks 0, k, 2k ...), then refreshes the delay buffers and hands
// the logged ports to the logger. Nothing here allocates after start(). Faster than real time
// unless `realtime` is set.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <thread>
#include <vector>

#include "executor/helper_thread.hpp"
#include "executor/tick_times.hpp"
#include "executor/timing_histogram.hpp"
#include "graph/graph.hpp"
#include "log/port_logger.hpp"

namespace wbc {

struct ExecutorOptions {
  bool realtime = false;  // pace ticks to the wall clock
  bool profile = true;    // time every update (two clock reads per component per tick)
  // 2: a second thread (HelperThread). In a graph with components that declare early inputs
  // (an early_update()), those components and every one downstream of them run there, each
  // tick, as its second stage, waiting only for the inputs they read while the main thread
  // updates the rest (first the ones the stage reads) and then the plant's
  // prepare_next_update(); each component keeps its thread,
  // so its data stays in that core's cache. Otherwise the plant's prepare_next_update() runs
  // there from the end of its update until its next one. The same bits as 1.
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
    bool early = false;   // declares early inputs: early_update() before each update()
    bool stage2 = false;  // threads 2: updated on the second thread, in the tick's second stage
    // Stage 2: the main thread's entries whose outputs it reads, for early_update() and after.
    std::vector<std::size_t> early_from, late_from;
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
  std::unique_ptr<HelperThread> helper_;  // threads == 2
  Entry* preparing_ = nullptr;            // the plant whose prepare is in flight, if any
  std::uint64_t prepare_job_ = 0;         // its job number
  // The tick's second stage (threads 2, Entry::stage2): the main thread marks each of its entries
  // done for the tick (done_[i] = tick + 1) as it goes; the helper waits for the ones it reads.
  bool staged_ = false;
  std::vector<std::size_t> main_order_;  // the main thread's entries, in the order it updates them
  std::unique_ptr<std::atomic<std::uint64_t>[]> done_;
  std::atomic<bool> abort_stage_{false};  // the main thread failed: the stage stops waiting
  std::uint64_t stage_tick_ = 0;
  std::int64_t stage_control_ns_ = 0;
  const char* stage_stop_reason_ = nullptr;  // what a stage-2 component's Tick::request_stop sets
  std::thread::id main_thread_;
  void finish_prepare();                  // waits for that job; RunError if it threw
  void prepare_now(Entry& e);             // its prepare_next_update() here; RunError if it throws
  void update_entry(Entry& e, std::size_t i, std::int64_t& control_ns);
  void run_stage();                       // on the helper
  bool wait_done(const std::vector<std::size_t>& from) const;  // false: aborted
};

}  // namespace wbc
