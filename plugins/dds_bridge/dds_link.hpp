#pragma once
// One process's end of a simulator <-> controller link over Fast DDS: a participant on the
// settings' domain and transport, and the topics of idl/ (robot state, joint command, controller
// status, simulator control, and the controller's run summary), each side writing what it sends
// and reading the rest. Readers keep the last `history` samples. Waiting blocks until a sample
// arrives, or, with Wait::Spin while spinning(true), polls for it yielding the CPU.

#include <chrono>
#include <functional>
#include <memory>

#include "dds_settings.hpp"
#include "wbc/msg/ControllerStatus.h"
#include "wbc/msg/JointCommand.h"
#include "wbc/msg/RobotState.h"
#include "wbc/msg/SimControl.h"
#include "wbc/msg/WalkCommand.h"

namespace wbc::dds {

// Tool: a process that only commands: the simulator on the control topic (pause, resume), the
// controller's planner on the walk command topic (reliable, the last one kept for late joiners).
enum class Side { Simulator, Controller, Tool };

// How long one end of the lockstep waits for its peer's sample. Past the deadline it takes one
// look more, without waiting, at what has already arrived before it calls the peer lost: a
// process that got no CPU for a while wakes past its deadline with the awaited sample queued.
class LinkDeadline {
 public:
  explicit LinkDeadline(std::chrono::nanoseconds timeout) { restart(timeout); }
  void restart(std::chrono::nanoseconds timeout) {
    at_ = std::chrono::steady_clock::now() + timeout;
    looked_ = false;
  }
  std::chrono::steady_clock::time_point at() const { return at_; }
  // The next take's wait: the time left, then zero once (the last look); false once that is spent.
  bool next_wait(std::chrono::nanoseconds& wait) {
    wait = std::chrono::duration_cast<std::chrono::nanoseconds>(at_ - std::chrono::steady_clock::now());
    if (wait > std::chrono::nanoseconds(0)) return true;
    wait = std::chrono::nanoseconds(0);
    if (looked_) return false;
    looked_ = true;
    return true;
  }

 private:
  std::chrono::steady_clock::time_point at_;
  bool looked_ = false;
};

class DdsLink {
 public:
  // Throws std::runtime_error when Fast DDS cannot create the participant or an entity.
  DdsLink(const DdsSettings& settings, Side side);
  ~DdsLink();
  DdsLink(const DdsLink&) = delete;
  DdsLink& operator=(const DdsLink&) = delete;

  // The simulator writes state and control and reads command, status and control (a tool's
  // pause / resume); the controller writes command and status and reads state and control; a
  // tool writes control only. False when not written: a best-effort stream with no reader matched
  // yet writes nothing.
  bool write(msg::RobotState& m);
  bool write(msg::JointCommand& m);
  bool write(msg::ControllerStatus& m);
  bool write(msg::SimControl& m);
  bool write(msg::WalkCommand& m);  // a tool
  // The controller's run summary (ControllerStatus with its summary keys), always reliable.
  bool write_summary(msg::ControllerStatus& m);

  // Takes the next unread sample, waiting up to `timeout` for one. False on timeout.
  bool take(msg::RobotState& m, std::chrono::nanoseconds timeout);
  bool take(msg::JointCommand& m, std::chrono::nanoseconds timeout);
  bool take(msg::ControllerStatus& m, std::chrono::nanoseconds timeout);
  bool take(msg::SimControl& m, std::chrono::nanoseconds timeout);
  bool take(msg::WalkCommand& m, std::chrono::nanoseconds timeout);  // the controller
  bool take_summary(msg::ControllerStatus& m, std::chrono::nanoseconds timeout);

  // With settings.wait == Spin, takes poll while on (the lockstep is running) and block while off
  // (joining, paused, holding): a peer that is not there should not cost a busy CPU.
  void spinning(bool on);

  // Readers currently matched with this side's main writer (state, command; a tool's control).
  int matched_peers() const;
  // A tool: controllers reading its walk commands.
  int matched_walk_readers() const;
  // Waits until at least `n` are matched (true) or `timeout` passes (false). Best-effort samples
  // written before are lost to a reader that is not matched yet: the first write waits for it.
  // give_up, polled every 200 µs, ends the wait early (false), e.g. on an interrupt.
  bool wait_for_peers(int n, std::chrono::nanoseconds timeout, const std::function<bool()>& give_up = {}) const;
  // Waits until every sample written so far is acknowledged (reliable) or `timeout` passes.
  void flush(std::chrono::nanoseconds timeout);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace wbc::dds
