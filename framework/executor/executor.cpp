#include "executor/executor.hpp"

#include <algorithm>
#include <limits>
#include <string>
#include <thread>
#include <unordered_map>

#include "wbc/error.hpp"

namespace wbc {

using Clock = std::chrono::steady_clock;

namespace {
// A failure already naming its instance (a prepare's, an early update's, the second stage's):
// passed through, not named again as an update's.
struct NamedError : RunError {
  using RunError::RunError;
};

NamedError prepare_error(const Instance& inst, const char* message) {
  return NamedError("component '" + inst.name + "' (" + inst.type->name + ") failed in prepare_next_update: " + message);
}

NamedError update_error(const Instance& inst, const char* what, double time, const char* message) {
  return NamedError("component '" + inst.name + "' (" + inst.type->name + ") failed in " + what + " at t=" +
                    Summary::number(time) + " s: " + message);
}
}  // namespace

Executor::Executor(Graph& graph, ExecutorOptions options)
    : graph_(graph), options_(options), rate_hz_(graph.rate_hz) {
  if (options_.threads != 1 && options_.threads != 2)
    throw ConfigError(SourceLoc{"", 0, "--threads"}, "expects 1 or 2, got " + std::to_string(options_.threads));
  entries_.reserve(graph.instances.size());
  for (auto& inst : graph.instances) {
    entries_.push_back({inst->component.get(), inst.get(), inst->divider, 1, inst->io.is_plant(), false,
                        Tick(&stop_reason_, this, entries_.size()), TimingHistogram{}});
    entries_.back().tick.dt = inst->divider / rate_hz_;
    tick_times_.names.push_back(inst->name);
  }
  tick_times_.us.assign(entries_.size(), 0.0);
  // Early inputs, and with two threads the second stage: the components that declare early
  // inputs and every one that reads them, directly or not, in the tick (a delayed input is read
  // from its buffer, written between ticks).
  std::unordered_map<const void*, std::size_t> producer;
  for (std::size_t i = 0; i < graph.instances.size(); ++i)
    for (const PortSpec& port : graph.instances[i]->io.ports())
      if (!port.is_input) producer[port.output_value] = i;
  // The entry before `i` whose output the input reads in the tick; npos for a delayed, defaulted
  // or unconnected one.
  constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  const auto written_by = [&](const PortSpec& port, std::size_t i) {
    const auto it = producer.find(*port.input_slot);
    return it != producer.end() && it->second < i ? it->second : kNone;
  };
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    Entry& e = entries_[i];
    for (const PortSpec& port : graph.instances[i]->io.ports())
      if (port.is_input && port.early) e.early = true;
    if (options_.threads != 2) continue;
    e.stage2 = e.early;
    for (const PortSpec& port : graph.instances[i]->io.ports()) {
      if (!port.is_input) continue;
      const std::size_t p = written_by(port, i);
      if (p != kNone && entries_[p].stage2) e.stage2 = true;
    }
  }
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    Entry& e = entries_[i];
    if (!e.stage2) continue;
    staged_ = true;
    e.tick = Tick(&stage_stop_reason_, this, i);
    e.tick.dt = entries_[i].divider / rate_hz_;
    for (const PortSpec& port : graph.instances[i]->io.ports()) {
      if (!port.is_input) continue;
      const std::size_t p = written_by(port, i);
      if (p == kNone || entries_[p].stage2) continue;
      auto& from = port.early ? e.early_from : e.late_from;
      if (std::find(from.begin(), from.end(), p) == from.end()) from.push_back(p);
    }
  }
  done_ = std::make_unique<std::atomic<std::uint64_t>[]>(entries_.size());
  // The main thread's order: with a second stage, first the components it waits for (and theirs,
  // transitively), then the others (monitors, a viewer), each group in execution order. Their
  // updates read the same values either way.
  std::vector<bool> needed(entries_.size(), false);
  for (std::size_t i = entries_.size(); i-- > 0;) {
    Entry& e = entries_[i];
    if (e.stage2) {
      for (const std::size_t p : e.early_from) needed[p] = true;
      for (const std::size_t p : e.late_from) needed[p] = true;
    } else if (needed[i]) {
      for (const PortSpec& port : graph.instances[i]->io.ports()) {
        if (!port.is_input) continue;
        const std::size_t p = written_by(port, i);
        if (p != kNone) needed[p] = true;
      }
    }
  }
  for (const bool first : {true, false})
    for (std::size_t i = 0; i < entries_.size(); ++i)
      if (!entries_[i].stage2 && needed[i] == first) main_order_.push_back(i);
}

void Executor::start() {
  for (auto& e : entries_) {
    try {
      e.component->start();
    } catch (const std::exception& ex) {
      throw RunError("component '" + e.instance->name + "' (" + e.instance->type->name +
                     ") failed in start: " + ex.what());
    }
    ++started_;
  }
  if (options_.threads == 2) helper_ = std::make_unique<HelperThread>(4);
  main_thread_ = std::this_thread::get_id();
  wall_start_ = Clock::now();
}

void Executor::finish_prepare() {
  if (!preparing_) return;
  Entry& e = *preparing_;
  preparing_ = nullptr;
  try {
    helper_->wait(prepare_job_);
  } catch (const std::exception& ex) {
    throw prepare_error(*e.instance, ex.what());
  }
}

// One component's turn in the tick (either thread): its early update and its update, timed.
void Executor::update_entry(Entry& e, std::size_t i, std::int64_t& control_ns) {
  const auto a = options_.profile ? Clock::now() : Clock::time_point{};
  if (e.early) {
    try {
      e.component->early_update(e.tick);
    } catch (const std::exception& ex) {
      throw update_error(*e.instance, "early_update", e.tick.time, ex.what());
    }
  }
  if (e.stage2 && !wait_done(e.late_from)) return;
  e.component->update(e.tick);
  if (options_.profile) {
    const std::int64_t ns = std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - a).count();
    e.hist.add(ns);
    tick_times_.us[i] = static_cast<double>(ns) * 1e-3;
    if (!e.plant) control_ns += ns;
  }
}

bool Executor::wait_done(const std::vector<std::size_t>& from) const {
  for (const std::size_t p : from)
    while (done_[p].load(std::memory_order_acquire) <= stage_tick_) {
      if (abort_stage_.load(std::memory_order_relaxed)) return false;
      cpu_relax();
    }
  return true;
}

// The tick's second stage, on the helper: its entries in execution order, each once the main
// thread's entries it reads are done.
void Executor::run_stage() {
  stage_control_ns_ = 0;
  const double time = static_cast<double>(stage_tick_) / rate_hz_;
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    Entry& e = entries_[i];
    if (!e.stage2) continue;
    if (--e.countdown != 0) {
      tick_times_.us[i] = std::numeric_limits<double>::quiet_NaN();
      continue;
    }
    e.countdown = e.divider;
    e.tick.index = stage_tick_;
    e.tick.time = time;
    if (!wait_done(e.early ? e.early_from : e.late_from)) return;
    try {
      update_entry(e, i, stage_control_ns_);
    } catch (const NamedError&) {
      throw;
    } catch (const std::exception& ex) {
      throw update_error(*e.instance, "update", time, ex.what());
    }
  }
}

bool Executor::step() {
  const auto t0 = Clock::now();
  const double time = static_cast<double>(tick_) / rate_hz_;
  Entry* current = nullptr;
  std::int64_t control_ns = 0;
  std::uint64_t stage_job = 0;
  if (staged_) {
    stage_tick_ = tick_;
    stage_job = helper_->post([](void* ex) { static_cast<Executor*>(ex)->run_stage(); }, this);
  }
  try {
    try {
      for (const std::size_t i : main_order_) {
        Entry& e = entries_[i];
        if (--e.countdown != 0) {
          tick_times_.us[i] = std::numeric_limits<double>::quiet_NaN();  // not updated this tick
          if (staged_) done_[i].store(tick_ + 1, std::memory_order_release);
          continue;
        }
        e.countdown = e.divider;
        e.tick.index = tick_;
        e.tick.time = time;
        current = &e;
        if (preparing_ == &e) finish_prepare();  // its prepare, on the other thread, is done first
        e.prepared = false;
        update_entry(e, i, control_ns);
        if (staged_) done_[i].store(tick_ + 1, std::memory_order_release);
        if (helper_ && !staged_ && e.plant) {  // its next update's prepare, while the others compute
          finish_prepare();
          e.prepared = true;
          preparing_ = &e;
          prepare_job_ = helper_->post([](void* c) { static_cast<Component*>(c)->prepare_next_update(); }, e.component);
        }
      }
      if (staged_) {
        // The plant's next prepare here, on its own thread, while the second stage computes.
        for (std::size_t i = 0; i < entries_.size(); ++i) {
          Entry& e = entries_[i];
          if (!e.plant || e.stage2 || e.prepared || e.countdown != 1) continue;
          current = &e;
          prepare_now(e);
        }
      }
    } catch (...) {
      if (stage_job) {
        abort_stage_.store(true, std::memory_order_relaxed);
        helper_->drain();
      }
      throw;
    }
    if (stage_job) {
      helper_->wait(stage_job);
      control_ns += stage_control_ns_;
      if (stage_stop_reason_ && !stop_reason_) stop_reason_ = stage_stop_reason_;
    }
  } catch (const NamedError&) {
    throw;
  } catch (const std::exception& ex) {
    throw RunError("component '" + current->instance->name + "' (" + current->instance->type->name +
                   ") failed in update at t=" + Summary::number(time) + " s: " + ex.what());
  }
  if (options_.profile) control_hist_.add(control_ns);
  for (auto& d : graph_.delays) d.type->copy(d.value, d.source);
  if (options_.logger) options_.logger->record(time);
  ++tick_;
  progress_.store(tick_, std::memory_order_relaxed);
  const auto t1 = Clock::now();
  tick_hist_.add(std::chrono::duration_cast<std::chrono::nanoseconds>(t1 - t0).count());
  if (options_.realtime) {
    auto due = wall_start_ + std::chrono::nanoseconds(
                                 static_cast<std::int64_t>(1e9 * static_cast<double>(tick_) / rate_hz_));
    // In slices of at most 20 ms: at a low rate a signal is not held up until the next tick.
    while (Clock::now() < due && !(options_.interrupt && options_.interrupt->load(std::memory_order_relaxed)))
      std::this_thread::sleep_until(std::min(due, Clock::now() + std::chrono::milliseconds(20)));
  }
  if (options_.interrupt && options_.interrupt->load(std::memory_order_relaxed) && !stop_reason_)
    stop_reason_ = "interrupted";
  return stop_reason_ == nullptr;
}

void Executor::prepare_before(std::size_t slot) {
  // From the second stage nothing: the main thread's components are its own, and their prepare
  // comes at the end of its part of the tick.
  if (slot < entries_.size() && entries_[slot].stage2) return;
  for (std::size_t i = 0; i < slot && i < entries_.size(); ++i) {
    Entry& e = entries_[i];
    if (!e.prepared && !e.stage2) prepare_now(e);
  }
}

void Executor::prepare_now(Entry& e) {
  e.prepared = true;
  try {
    e.component->prepare_next_update();
  } catch (const std::exception& ex) {
    throw prepare_error(*e.instance, ex.what());
  }
}

void Executor::hold(bool on) {
  if (std::this_thread::get_id() != main_thread_)
    throw RunError("Tick::hold from a component on the second thread (--threads 2): run it with --threads 1");
  for (std::size_t i = 0; i < started_; ++i) {
    Entry& e = entries_[i];
    try {
      e.component->held(on);
    } catch (const std::exception& ex) {
      throw RunError("component '" + e.instance->name + "' (" + e.instance->type->name + ") failed in held(" +
                     (on ? "true" : "false") + "): " + ex.what());
    }
  }
}

void Executor::run(std::uint64_t max_ticks) {
  while ((max_ticks == 0 || tick_ < max_ticks) && step()) {
  }
}

std::string Executor::stop() {
  std::string first;
  try {
    finish_prepare();
  } catch (const std::exception& ex) {
    first = ex.what();
  }
  if (helper_) helper_->drain();
  while (started_ > 0) {
    Entry& e = entries_[--started_];
    try {
      e.component->stop();
    } catch (const std::exception& ex) {
      if (first.empty())
        first = "component '" + e.instance->name + "' (" + e.instance->type->name +
                ") failed in stop: " + ex.what();
    }
  }
  return first;
}

}  // namespace wbc
