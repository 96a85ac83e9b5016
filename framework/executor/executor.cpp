#include "executor/executor.hpp"

#include <algorithm>
#include <limits>
#include <string>
#include <thread>

#include "wbc/error.hpp"

namespace wbc {

using Clock = std::chrono::steady_clock;

namespace {
// A prepare's failure, already naming its instance: passed through, not named again as an update's.
struct PrepareError : RunError {
  using RunError::RunError;
};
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
  if (options_.threads == 2) prepare_thread_ = std::make_unique<PrepareThread>();
  wall_start_ = Clock::now();
}

void Executor::finish_prepare() {
  if (!preparing_) return;
  Entry& e = *preparing_;
  preparing_ = nullptr;
  try {
    prepare_thread_->wait();
  } catch (const std::exception& ex) {
    throw PrepareError("component '" + e.instance->name + "' (" + e.instance->type->name +
                       ") failed in prepare_next_update: " + ex.what());
  }
}

bool Executor::step() {
  const auto t0 = Clock::now();
  const double time = static_cast<double>(tick_) / rate_hz_;
  Entry* current = nullptr;
  std::int64_t control_ns = 0;
  try {
    for (size_t i = 0; i < entries_.size(); ++i) {
      Entry& e = entries_[i];
      if (--e.countdown != 0) {
        tick_times_.us[i] = std::numeric_limits<double>::quiet_NaN();  // not updated this tick
        continue;
      }
      e.countdown = e.divider;
      e.tick.index = tick_;
      e.tick.time = time;
      current = &e;
      if (preparing_ == &e) finish_prepare();  // its prepare, on the other thread, is done first
      e.prepared = false;
      if (options_.profile) {
        const auto a = Clock::now();
        e.component->update(e.tick);
        const std::int64_t ns =
            std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - a).count();
        e.hist.add(ns);
        tick_times_.us[i] = static_cast<double>(ns) * 1e-3;
        if (!e.plant) control_ns += ns;
      } else {
        e.component->update(e.tick);
      }
      if (prepare_thread_ && e.plant) {  // its next update's prepare, while the others compute
        finish_prepare();
        e.prepared = true;
        preparing_ = &e;
        prepare_thread_->post(e.component);
      }
    }
  } catch (const PrepareError&) {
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
  for (std::size_t i = 0; i < slot && i < entries_.size(); ++i) {
    Entry& e = entries_[i];
    if (e.prepared) continue;
    e.prepared = true;
    try {
      e.component->prepare_next_update();
    } catch (const std::exception& ex) {
      throw RunError("component '" + e.instance->name + "' (" + e.instance->type->name +
                     ") failed in prepare_next_update: " + ex.what());
    }
  }
}

void Executor::hold(bool on) {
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
