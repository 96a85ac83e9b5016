#pragma once
// Small components for framework tests: they make ordering, rates, delays and failures visible.
// Registered in-process (register_test_types) or loaded as the plugin wbc_plugin_test_components.

#include <atomic>
#include <cmath>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "loader/plugin_loader.hpp"
#include "wbc/component.hpp"
#include "wbc/types/robot_state.hpp"
#include "wbc/types/signal.hpp"

namespace wbc::test {

// A second port type, to provoke type mismatches.
struct Count {
  long long n = 0;
};

}  // namespace wbc::test

template <>
struct wbc::PortTraits<wbc::test::Count> {
  static constexpr const char* name = "test::Count";
  static void columns(const wbc::test::Count&, std::vector<std::string>& c) { c.push_back("n"); }
  static void write(const wbc::test::Count& v, double* o) { *o = static_cast<double>(v.n); }
};

namespace wbc::test {

// out = number of updates so far (1, 2, ...) in channel 0, tick index in channel 1.
class Counter : public Component {
 public:
  void declare(Interface& io) override {
    io.output("out", out_);
    io.param("scale", scale_, 1.0).range(-1e6, 1e6);
  }
  void configure() override { out_->size = 2; }
  void update(const Tick& t) override {
    ++n_;
    out_->v[0] = scale_ * static_cast<double>(n_);
    out_->v[1] = static_cast<double>(t.index);
  }

 private:
  Output<Signal> out_;
  double scale_ = 1;
  long long n_ = 0;
};

// out = in + offset (+ feedback when connected), and count = number of updates.
class Adder : public Component {
 public:
  void declare(Interface& io) override {
    io.input("in", in_);
    io.input("feedback", fb_).optional();
    io.output("out", out_);
    io.output("count", count_);
    io.param("offset", offset_, 0.0);
  }
  void configure() override { out_->size = in_->size; }
  void update(const Tick&) override {
    out_->size = in_->size;
    for (int k = 0; k < in_->size; ++k)
      out_->v[k] = in_->v[k] + offset_ + (fb_.connected() && k < fb_->size ? fb_->v[k] : 0.0);
    ++count_->n;
  }

 private:
  Input<Signal> in_, fb_;
  Output<Signal> out_;
  Output<Count> count_;
  double offset_ = 0;
};

// Takes a Count; ends the run when it reaches stop_at (0 = never).
class CountSink : public Component {
 public:
  void declare(Interface& io) override {
    io.input("in", in_);
    io.param("stop_at", stop_at_, 0).min(0);
  }
  void update(const Tick& t) override {
    last_ = in_->n;
    if (stop_at_ > 0 && last_ >= stop_at_) t.request_stop("count reached");
  }
  void summarize(Summary& s) const override { s.set("count_sink_last", last_); }

 private:
  Input<Count> in_;
  int stop_at_ = 0;
  long long last_ = 0;
};

// Every parameter kind, with ranges and choices; rejects lo > hi in configure (ParamError).
class AllParams : public Component {
 public:
  void declare(Interface& io) override {
    io.param("d", d_, 0.5).range(0, 1).unit("m");
    io.param("i", i_, 3).range(1, 10);
    io.param("b", b_, false);
    io.param("s", s_, "a").choices({"a", "b"});
    io.param("free", free_, "");
    io.param("v", v_, {1, 2});
    io.param("lo", lo_, 0.0);
    io.param("hi", hi_, 1.0);
    io.param_family("box.", boxes_);
  }
  void configure() override {
    if (lo_ > hi_) throw ParamError("lo", "must not exceed hi (" + std::to_string(hi_) + ")");
    for (const auto& [k, v] : boxes_)
      if (k.find(".height") == std::string::npos) throw ParamError("box." + k, "unknown box attribute");
  }
  void update(const Tick&) override {}

 private:
  double d_, lo_, hi_;
  int i_;
  bool b_;
  std::string s_, free_;
  std::vector<double> v_;
  std::map<std::string, std::string> boxes_;
};

// Throws in the callback its `fail_in` parameter names (configure, start, update at tick N).
class Thrower : public Component {
 public:
  void declare(Interface& io) override {
    io.param("fail_in", fail_in_, "none").choices({"none", "configure", "start", "update"});
    io.param("at_tick", at_tick_, 0).min(0);
  }
  void configure() override {
    if (fail_in_ == "configure") throw std::runtime_error("deliberate configure failure");
  }
  void start() override {
    if (fail_in_ == "start") throw std::runtime_error("deliberate start failure");
  }
  void update(const Tick& t) override {
    if (fail_in_ == "update" && t.index == static_cast<std::uint64_t>(at_tick_))
      throw std::runtime_error("deliberate update failure");
  }

 private:
  std::string fail_in_;
  int at_tick_ = 0;
};

// Sends the same joint command every tick: `torque` on every joint, or NaN when `nan` is set, or
// a command of the wrong size when `joints` is not the state's.
class ConstantTorque : public Component {
 public:
  void declare(Interface& io) override {
    io.input("state", state_);
    io.output("command", command_);
    io.param("torque", torque_, 0.0);
    io.param("nan", nan_, false);
    io.param("joints", joints_, -1).range(-1, kMaxJoints);
  }
  void configure() override { command_->nj = joints_ >= 0 ? joints_ : state_->nj; }
  void update(const Tick&) override {
    command_->step = state_->step;
    for (int j = 0; j < command_->nj; ++j) command_->tau[j] = nan_ ? std::nan("") : torque_;
  }

 private:
  Input<RobotState> state_;
  Output<JointCommand> command_;
  double torque_ = 0;
  bool nan_ = false;
  int joints_ = -1;
};

// out = [updates, prepare_next_update calls, prepares that came before any update or twice
// after one update]: what the executor's prepare hook did to it.
class Preparer : public Component {
 public:
  void declare(Interface& io) override {
    io.input("in", in_).optional();
    io.output("out", out_);
  }
  void configure() override { out_->size = 3; }
  void update(const Tick&) override {
    out_->v[0] += 1;
    prepared_ = false;
  }
  void prepare_next_update() override {
    if (prepared_ || out_->v[0] == 0) out_->v[2] += 1;
    prepared_ = true;
    out_->v[1] += 1;
  }

 private:
  Input<Signal> in_;
  Output<Signal> out_;
  bool prepared_ = false;
};

// A plant whose next update needs work no input changes (as a simulator's next physics step):
// prepare_next_update() does it (a few µs of arithmetic), update() uses it, or does it itself if
// it was not prepared. out = [updates, prepares, prepares on a thread other than update()'s,
// updates entered while a prepare ran, the state]. The state is the same whichever way it went.
// Param fail_prepare_at: the update count after which the prepare throws (-1: never).
class PlantPreparer : public Component {
 public:
  void declare(Interface& io) override {
    io.plant();
    io.input("in", in_).optional();
    io.output("out", out_);
    io.param("fail_prepare_at", fail_at_, -1).range(-1, 1000000);
  }
  void configure() override { out_->size = 5; }
  void update(const Tick&) override {
    if (preparing_.load()) ++overlaps_;
    if (!prepared_) next_ = advance(state_);
    state_ = next_ + (in_.connected() ? in_->v[0] : 0.0) * 1e-9;
    prepared_ = false;
    ++updates_;
    out_->v[0] = static_cast<double>(updates_);
    out_->v[1] = static_cast<double>(prepares_.load());
    out_->v[2] = static_cast<double>(other_thread_.load());
    out_->v[3] = static_cast<double>(overlaps_);
    out_->v[4] = state_;
    update_thread_ = std::this_thread::get_id();
  }
  void prepare_next_update() override {
    preparing_.store(true);
    if (fail_at_ >= 0 && updates_ >= fail_at_) {
      preparing_.store(false);
      throw std::runtime_error("prepare failed on purpose");
    }
    next_ = advance(state_);
    prepared_ = true;
    prepares_.fetch_add(1);
    if (std::this_thread::get_id() != update_thread_) other_thread_.fetch_add(1);
    preparing_.store(false);
  }

 private:
  static double advance(double x) {
    for (int i = 0; i < 2000; ++i) x = x * 0.999999 + std::sin(x) * 1e-6;
    return x + 1.0;
  }
  Input<Signal> in_;
  Output<Signal> out_;
  int fail_at_ = -1;
  double state_ = 0.25, next_ = 0;
  bool prepared_ = false;
  long long updates_ = 0, overlaps_ = 0;
  std::atomic<bool> preparing_{false};
  std::atomic<long long> prepares_{0}, other_thread_{0};
  std::thread::id update_thread_;
};

// A component whose update starts with work on one input only (as the task set's model update on
// the measured state): early_update() reads `in` (early) and does a few µs of arithmetic,
// update() adds the optional `late` input. out = [updates, early updates, updates on a thread
// other than configure()'s, early updates that saw `in` other than update() then did, came twice
// or not at all before an update, or ran on another thread than update(), early updates entered
// while update() ran, the value].
// Params fail_early_at / fail_update_at: the update count after which early_update() / update()
// throws (-1: never).
class EarlySplitter : public Component {
 public:
  void declare(Interface& io) override {
    io.input("in", in_).early();
    io.input("late", late_).optional();
    io.output("out", out_);
    io.param("fail_early_at", fail_at_, -1).range(-1, 1000000);
    io.param("fail_update_at", fail_update_at_, -1).range(-1, 1000000);
  }
  void configure() override {
    out_->size = 6;
    configure_thread_ = std::this_thread::get_id();
  }
  void early_update(const Tick&) override {
    if (updating_.load()) ++overlaps_;
    if (fail_at_ >= 0 && updates_ >= fail_at_) throw std::runtime_error("early update failed on purpose");
    if (pending_) ++wrong_;
    seen_ = in_->size > 0 ? in_->v[in_->size - 1] : 0.0;
    double x = seen_;
    for (int i = 0; i < 2000; ++i) x = x * 0.999999 + std::sin(x) * 1e-6;
    early_value_ = x;
    pending_ = true;
    ++earlies_;
    early_thread_ = std::this_thread::get_id();
  }
  void update(const Tick&) override {
    if (fail_update_at_ >= 0 && updates_ >= fail_update_at_) throw std::runtime_error("update failed on purpose");
    updating_.store(true);
    if (std::this_thread::get_id() != configure_thread_) ++other_thread_;
    if (!pending_ || seen_ != (in_->size > 0 ? in_->v[in_->size - 1] : 0.0) ||
        early_thread_ != std::this_thread::get_id())
      ++wrong_;
    pending_ = false;
    ++updates_;
    out_->v[0] = static_cast<double>(updates_);
    out_->v[1] = static_cast<double>(earlies_);
    out_->v[2] = static_cast<double>(other_thread_);
    out_->v[3] = static_cast<double>(wrong_);
    out_->v[4] = static_cast<double>(overlaps_);
    out_->v[5] = early_value_ + (late_.connected() && late_->size > 0 ? late_->v[0] : 0.0) * 1e-9;
    updating_.store(false);
  }

 private:
  Input<Signal> in_, late_;
  Output<Signal> out_;
  int fail_at_ = -1, fail_update_at_ = -1;
  double seen_ = 0, early_value_ = 0;
  bool pending_ = false;
  long long updates_ = 0, earlies_ = 0, other_thread_ = 0, wrong_ = 0, overlaps_ = 0;
  std::atomic<bool> updating_{false};
  std::thread::id configure_thread_, early_thread_;
};

// Calls Tick::about_to_wait() `calls` times in each update, as a link waiting on I/O would.
class Waiter : public Component {
 public:
  void declare(Interface& io) override {
    io.input("in", in_);
    io.output("out", out_);
    io.param("calls", calls_, 1).range(0, 10);
  }
  void configure() override { out_->size = 1; }
  void update(const Tick& t) override {
    for (int i = 0; i < calls_; ++i) t.about_to_wait();
    out_->v[0] = in_->v[0];
  }

 private:
  Input<Signal> in_;
  Output<Signal> out_;
  int calls_ = 1;
};

inline void register_test_types(TypeRegistry& r) {
  auto add = [&r](const char* name, Component* (*create)()) {
    r.add({name, "test component", create, [](Component* c) { delete c; }, "<test>", "test"});
  };
  add("Counter", []() -> Component* { return new Counter; });
  add("Adder", []() -> Component* { return new Adder; });
  add("CountSink", []() -> Component* { return new CountSink; });
  add("AllParams", []() -> Component* { return new AllParams; });
  add("Thrower", []() -> Component* { return new Thrower; });
  add("ConstantTorque", []() -> Component* { return new ConstantTorque; });
  add("Preparer", []() -> Component* { return new Preparer; });
  add("Waiter", []() -> Component* { return new Waiter; });
  add("PlantPreparer", []() -> Component* { return new PlantPreparer; });
  add("EarlySplitter", []() -> Component* { return new EarlySplitter; });
}

}  // namespace wbc::test
