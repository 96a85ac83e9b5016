#include "dds_controller_link.hpp"

#include <cstdio>

#include "message_convert.hpp"
#include "wbc/error.hpp"

namespace wbc::dds {

using namespace std::chrono;

void DdsControllerLink::declare(Interface& io) {
  io.doc("Controller end of the lockstep DDS link: state in, command back, stops when the simulator is gone");
  io.output("state", state_).doc("the simulator's state of this tick");
  io.input("command", command_).doc("the command of the previous tick (from torque.command, delay 1)");
  io.input("support", support_).optional().doc("walking phase, for the controller status");
  io.input("qp", qp_).optional().doc("QP solution, for the controller status");
  io.output("walk_command", walk_).doc("the last walking command a tool sent (PREFIX/walk_command, wbc_walkctl); stop before any");
  params_.declare(io);
  io.plant();  // waiting for the simulator is not control time (summary key control_tick_us)
}

DdsControllerLink::Got DdsControllerLink::receive(nanoseconds timeout) {
  LinkDeadline deadline(timeout);
  for (;;) {
    while (link_->take(control_msg_, nanoseconds(0))) {
      if (control_msg_.command() == msg::SIM_END) return Got::Ended;
      // A paused simulator sends nothing: no timeout until it resumes.
      if (control_msg_.command() == msg::SIM_PAUSE) paused_ = true;
      if (control_msg_.command() == msg::SIM_RESUME) {
        paused_ = false;
        deadline.restart(timeout);
      }
      link_->spinning(joined_ && !paused_);  // dds.wait=spin: only while the lockstep runs
    }
    if (paused_) {
      // A paused simulator is not timed out; one whose process is gone is lost all the same: its
      // command reader unmatches when its participant's lease runs out.
      if (joined_ && link_->matched_peers() == 0) {
        lost_while_paused_ = true;
        return Got::Nothing;
      }
      deadline.restart(timeout);
    }
    if (interrupted()) return Got::Interrupted;  // checked every millisecond at most
    nanoseconds left;
    if (!deadline.next_wait(left)) return Got::Nothing;
    // Wake on a state at once; look at the control topic at least every millisecond.
    if (!link_->take(state_msg_, std::min<nanoseconds>(left, milliseconds(1)))) continue;
    switch (from_message(state_msg_, nj_, incoming_)) {
      case SampleCheck::WrongJointCount: ++wrong_size_; continue;
      case SampleCheck::NotFinite: ++not_finite_; continue;
      case SampleCheck::Ok: break;
    }
    if (nj_ >= 0 && incoming_.step <= last_step_) {
      if (incoming_.step == last_step_ && state_msg_ == accepted_msg_) {
        // The simulator wrote this state again: our answer to it was lost (or is late).
        ++repeated_;
        if (commanded_) {
          link_->write(command_msg_);
          ++resent_;
        }
      } else {
        ++stale_;
      }
      continue;
    }
    if (nj_ >= 0 && incoming_.step > last_step_ + 1) skipped_ += static_cast<long long>(incoming_.step - last_step_ - 1);
    received_at_ = steady_clock::now();
    accepted_msg_ = state_msg_;
    // A paused simulator sends no state: a new one means it runs, whatever pause notice is late
    // (a tool's pause that arrives after the simulator's own resume would leave no timeout at all).
    if (paused_) {
      paused_ = false;
      link_->spinning(joined_);
    }
    return Got::State;
  }
}

std::chrono::nanoseconds DdsControllerLink::join_left() const {
  return std::max(nanoseconds(0), duration_cast<nanoseconds>(join_deadline_ - steady_clock::now()));
}

void DdsControllerLink::configure() {
  link_ = params_.open(Side::Controller);
  // dds.wait_s is the budget of the whole join: the first state and the match of our writer.
  join_deadline_ = steady_clock::now() + params_.wait();
  // The first state: every controller component configures and starts on it.
  switch (receive(join_left())) {
    case Got::State: break;
    case Got::Ended: throw RunError("the simulator's run ended before this controller joined");
    case Got::Interrupted: throw RunError("interrupted while waiting for the simulator");
    case Got::Nothing:
      throw RunError("no simulator state within dds.wait_s = " + Summary::number(params_.wait_s) + " s (domain " +
                     std::to_string(params_.domain) + ", transport " + params_.transport + ")");
  }
  // The simulator's command reader may match our writer after its state reached us; a command
  // written before that match could be missed by it, so wait for the match.
  if (!link_->wait_for_peers(1, join_left(), [this] { return interrupted(); }))
    throw RunError(interrupted() ? "interrupted while waiting for the simulator"
                                 : "the simulator's command reader did not match within dds.wait_s = " +
                                       Summary::number(params_.wait_s) + " s");
  nj_ = incoming_.nj;
  last_step_ = incoming_.step;
  *state_ = incoming_;
  command_msg_.tau().reserve(kMaxJoints);
  take_walk_commands();  // one sent before this controller joined (kept for late joiners)
}

void DdsControllerLink::take_walk_commands() {
  while (link_->take(walk_msg_, nanoseconds(0))) {
    walk_->walk = walk_msg_.walk();
    walk_->vx = walk_msg_.vx();
    walk_->vy = walk_msg_.vy();
    walk_->yaw_rate = walk_msg_.yaw_rate();
    walk_->end_run = walk_msg_.end_run();
    ++walk_commands_;
  }
}

void DdsControllerLink::update(const Tick& tick) {
  if (sim_ended_) return;
  take_walk_commands();
  if (tick.index > 0) {
    to_message(*command_, command_msg_);
    command_msg_.final_command(false);
    link_->write(command_msg_);
    commanded_ = true;
    status_msg_.step(last_step_);
    status_msg_.phase(support_.connected() ? static_cast<int>(support_->phase) : -1);
    status_msg_.qp_status(qp_.connected() ? static_cast<int>(qp_->status) : -1);
    status_msg_.tick_us(duration<double, std::micro>(steady_clock::now() - received_at_).count());
    link_->write(status_msg_);
    // Until the first exchange has gone round, the peer may still be matching: the join wait.
    switch (receive(joined_ ? params_.timeout() : join_left())) {
      case Got::State:
        if (!joined_) link_->spinning(!paused_);
        joined_ = true;
        last_step_ = incoming_.step;
        *state_ = incoming_;
        return;
      case Got::Ended:
        sim_ended_ = true;
        tick.request_stop("simulator ended");
        return;
      case Got::Interrupted:  // the executor ends the run ("interrupted") before the next tick
        return;
      case Got::Nothing:
        sim_lost_ = true;
        if (lost_while_paused_) {
          const std::string why = "simulator lost while paused after step " + std::to_string(last_step_) +
                                  ": its DDS participant left; commands stopped";
          std::fprintf(stderr, "[dds] %s\n", why.c_str());
          throw RunError(why);
        }
        std::fprintf(stderr, "[dds] simulator lost: no state after step %llu within %g ms; commands stopped\n",
                     static_cast<unsigned long long>(last_step_), params_.timeout_ms);
        throw RunError("simulator lost: no state after step " + std::to_string(last_step_) + " within " +
                       Summary::number(params_.timeout_ms) + " ms (dds.timeout_ms); commands stopped");
    }
  }
}

void DdsControllerLink::stop() {
  // This process ends first (plan done, duration, an error): the last command, marked final.
  if (!link_ || sim_ended_ || sim_lost_) return;
  to_message(*command_, command_msg_);
  command_msg_.step(last_step_);
  command_msg_.final_command(true);
  link_->write(command_msg_);
}

void DdsControllerLink::finish(const Summary& s) {
  if (!link_ || sim_lost_) return;
  msg::ControllerStatus st;
  st.step(last_step_);
  st.phase(-1);
  st.qp_status(-1);
  for (const auto& [key, value] : s.entries()) {
    st.summary_keys().push_back(key);
    st.summary_values().push_back(value);
  }
  link_->spinning(false);
  link_->write_summary(st);
  link_->flush(seconds(2));
}

void DdsControllerLink::summarize(Summary& s) const {
  auto n = [](long long v) { return std::to_string(v); };
  s.set_json("dds", "{\"side\": \"controller\", \"domain\": " + n(params_.domain) + ", \"transport\": " +
                        Summary::quote(params_.transport) + ", \"states_rejected\": {\"wrong_joint_count\": " +
                        n(wrong_size_) + ", \"not_finite\": " + n(not_finite_) + ", \"stale\": " + n(stale_) +
                        "}, \"states_skipped\": " + n(skipped_) + ", \"states_repeated\": " + n(repeated_) +
                        ", \"commands_resent\": " + n(resent_) + ", \"walk_commands\": " + n(walk_commands_) +
                        ", \"simulator_lost\": " +
                        (sim_lost_ ? "true" : "false") + "}");
}

}  // namespace wbc::dds
