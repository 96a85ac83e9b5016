#pragma once
// The simulator process's end of the lockstep link (named `dds` in dist_sim.xml). Tick k: publish
// state k, wait for the command answering step k, output it (the graph feeds it to sim.command
// with delay 1, as in-process). Commands of the wrong size, with NaN, or for another step are
// rejected and counted. No answer within dds.timeout_ms: the controller is lost; the joints get
// the safe mode, a PD hold of the posture at the loss (dds.safe_kp, dds.safe_kd), and either the run
// ends (dds.on_loss=end) or it goes on at real time until a controller answers again (hold).
// A command marked final ends the run; the controller's summary keys join this process's summary.
// Lost samples (best-effort QoS): after dds.resend_ms without an answer the state is written
// again, and the controller answers a repeated state with its command again; a repeated command
// is counted and ignored. A controller summary arriving instead of a command also ends the run.
// A tool's SIM_PAUSE (apps/wbc_simctl) holds the run until SIM_RESUME; SIM_RESET is refused. A hold
// by a component of this process (the viewer paused) is sent to the controller the same way.

#include <array>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "dds_link.hpp"
#include "link_params.hpp"
#include "wbc/component.hpp"
#include "wbc/types/robot_state.hpp"

namespace wbc::dds {

class DdsSimLink : public Component {
 public:
  void declare(Interface& io) override;
  void configure() override;
  void update(const Tick& tick) override;
  // Held by a component of this process (the viewer paused): the controller is told (SIM_PAUSE,
  // SIM_RESUME on the control topic, as wbc_simctl does), so it waits without a timeout.
  void held(bool on) override;
  void stop() override;
  void summarize(Summary& s) const override;

 private:
  void announce(bool paused, const char* reason);  // SIM_PAUSE / SIM_RESUME to the controller
  enum class Peer { Waiting, Joined, Lost, Ended };
  enum class Answer { Command, ControllerEnded, Nothing, Interrupted };
  Answer receive(std::uint64_t step, int nj, std::chrono::nanoseconds timeout);
  void take_controller_summary(const msg::ControllerStatus& st);
  void set_peer(Peer p);
  void poll_control(double time);
  void safe_command();

  Input<RobotState> state_;
  Output<JointCommand> command_;
  LinkParams params_;
  std::string on_loss_ = "end";
  double safe_kp_ = 800, safe_kd_ = 20;
  double resend_ms_ = 5;

  std::unique_ptr<DdsLink> link_;
  msg::RobotState state_msg_;
  msg::JointCommand command_msg_, accepted_msg_;
  msg::ControllerStatus summary_msg_;
  msg::SimControl control_msg_;
  JointCommand received_;
  Peer peer_ = Peer::Waiting;
  std::array<double, kMaxJoints> q_hold_{};
  long long wrong_size_ = 0, not_finite_ = 0, stale_ = 0, future_ = 0, losses_ = 0, rejoins_ = 0,
            safe_ticks_ = 0, pauses_ = 0, holds_ = 0, unsupported_ = 0, resent_ = 0, repeated_ = 0;
  double first_loss_s_ = -1;
  double join_wait_s_ = 0;  // wall time from the first state written to the first command
  std::vector<std::pair<std::string, std::string>> controller_summary_;
};

}  // namespace wbc::dds
