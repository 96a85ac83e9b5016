#pragma once
// The controller process's end of the lockstep link (named `dds` in dist_controller.xml).
// configure: waits (dds.wait_s) for the simulator's state, so every controller component configures
// and starts on it as in-process. Tick k > 0: publish the command of tick k-1 (the graph feeds
// torque.command here with delay 1) and a ControllerStatus, then wait for the next state and
// output it. States of the wrong size, with NaN, or not newer than the last are rejected and
// counted. No state within dds.timeout_ms: the simulator is lost, commanding stops and the run
// fails with that message. The simulator's end-of-run message ends this run too ("simulator
// ended"). When this process ends its run first, its last command is marked final, and its summary
// goes to the simulator process. While the simulator is paused (wbc_simctl, its viewer) there is no
// timeout, but a simulator whose process is gone (its DDS participant's lease ran out) is lost.
// A state that comes again, the same sample (the simulator re-sends it when its answer was lost),
// is answered with the last command again. A tool's walking commands (wbc_walkctl) come out on
// walk_command, taken at every tick and once the link has joined.

#include <chrono>
#include <memory>

#include "dds_link.hpp"
#include "link_params.hpp"
#include "wbc/component.hpp"
#include "wbc/types/qp.hpp"
#include "wbc/types/references.hpp"
#include "wbc/types/robot_state.hpp"

namespace wbc::dds {

class DdsControllerLink : public Component {
 public:
  void declare(Interface& io) override;
  void configure() override;
  void update(const Tick& tick) override;
  void stop() override;
  void finish(const Summary& s) override;
  void summarize(Summary& s) const override;

 private:
  enum class Got { State, Ended, Nothing, Interrupted };
  Got receive(std::chrono::nanoseconds timeout);
  // dds.wait_s is one budget for joining: the first state, the reader's match, the first exchange.
  std::chrono::nanoseconds join_left() const;
  std::chrono::steady_clock::time_point join_deadline_{};

  Output<RobotState> state_;
  Input<JointCommand> command_;
  Input<Support> support_;
  Input<QpSolution> qp_;
  Output<WalkCommand> walk_;
  void take_walk_commands();  // the last one sent wins; non-blocking
  LinkParams params_;

  std::unique_ptr<DdsLink> link_;
  msg::RobotState state_msg_, accepted_msg_;
  msg::JointCommand command_msg_;
  msg::ControllerStatus status_msg_;
  msg::SimControl control_msg_;
  msg::WalkCommand walk_msg_;
  long long walk_commands_ = 0;
  RobotState incoming_;
  std::uint64_t last_step_ = 0;
  std::chrono::steady_clock::time_point received_at_{};
  bool sim_ended_ = false, sim_lost_ = false, paused_ = false, joined_ = false, commanded_ = false;
  bool lost_while_paused_ = false;  // the simulator's participant left during a pause
  int nj_ = -1;  // joints of the first state; -1 before it
  long long wrong_size_ = 0, not_finite_ = 0, stale_ = 0, skipped_ = 0, repeated_ = 0, resent_ = 0;
};

}  // namespace wbc::dds
