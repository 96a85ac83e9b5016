#include "dds_sim_link.hpp"

#include <algorithm>
#include <cstdio>
#include <set>

#include "message_convert.hpp"
#include "wbc/error.hpp"

namespace wbc::dds {

using namespace std::chrono;

void DdsSimLink::declare(Interface& io) {
  io.doc("Simulator end of the lockstep DDS link: state out, command back, safe mode on controller loss");
  io.input("state", state_).doc("the simulator's state, published each tick");
  io.output("command", command_).doc("the controller's answer to this tick's state (to sim.command, delay 1)");
  params_.declare(io);
  io.param("on_loss", on_loss_, "end").choices({"end", "hold"})
      .doc("controller lost: end the run, or hold in safe mode at real time until a controller answers");
  io.param("safe_kp", safe_kp_, 800.0).unit("N m/rad").min(0).doc("safe mode: PD hold stiffness");
  io.param("safe_kd", safe_kd_, 20.0).unit("N m s/rad").min(0).doc("safe mode: PD hold damping");
  io.param("resend_ms", resend_ms_, 5.0).unit("ms").min(0)
      .doc("write the state again after this long without its answer (a lost sample); 0: never");
  io.plant();  // part of the simulator process: waiting for the controller is not control time
}

void DdsSimLink::configure() {
  if (resend_ms_ > 0 && resend_ms_ >= params_.timeout_ms)
    throw ParamError("resend_ms", "must be shorter than dds.timeout_ms (" + Summary::number(params_.timeout_ms) +
                                      " ms), or 0 for never");
  link_ = params_.open(Side::Simulator);
  command_->nj = state_->nj;
  accepted_msg_.tau().reserve(kMaxJoints);
}

void DdsSimLink::set_peer(Peer p) {
  peer_ = p;
  link_->spinning(p == Peer::Joined);  // dds.wait=spin: only while the lockstep runs
}

void DdsSimLink::take_controller_summary(const msg::ControllerStatus& st) {
  if (!controller_summary_.empty() || st.summary_keys().size() != st.summary_values().size()) return;
  for (size_t i = 0; i < st.summary_keys().size(); ++i)
    controller_summary_.emplace_back(st.summary_keys()[i], st.summary_values()[i]);
}

// Takes commands until one answers `step` or the time is up; every dds.resend_ms without it the
// state (still in state_msg_) goes out again.
DdsSimLink::Answer DdsSimLink::receive(std::uint64_t step, int nj, nanoseconds timeout) {
  LinkDeadline deadline(timeout);
  const auto resend = duration_cast<nanoseconds>(duration<double, std::milli>(resend_ms_));
  auto next_resend = resend_ms_ > 0 ? steady_clock::now() + resend : deadline.at();
  for (;;) {
    nanoseconds left;
    if (!deadline.next_wait(left)) break;
    const auto now = steady_clock::now();
    if (interrupted()) return Answer::Interrupted;
    if (left > nanoseconds(0) && now >= next_resend) {
      link_->write(state_msg_);
      ++resent_;
      next_resend = now + resend;
      // The controller may have ended with its final command lost: its summary says so.
      if (link_->take_summary(summary_msg_, nanoseconds(0))) {
        take_controller_summary(summary_msg_);
        return Answer::ControllerEnded;
      }
    }
    // At most 20 ms at a time: an interrupt is noticed within that.
    const nanoseconds to_resend = std::max(nanoseconds(0), duration_cast<nanoseconds>(next_resend - now));
    if (!link_->take(command_msg_, std::min({left, to_resend, nanoseconds(milliseconds(20))}))) continue;
    switch (from_message(command_msg_, nj, received_)) {
      case SampleCheck::WrongJointCount: ++wrong_size_; continue;
      case SampleCheck::NotFinite: ++not_finite_; continue;
      case SampleCheck::Ok: break;
    }
    if (received_.step < step) {
      // The controller's answer to a state written twice comes twice: the same sample again.
      if (command_msg_ == accepted_msg_) ++repeated_;
      else ++stale_;
      continue;
    }
    if (received_.step > step) { ++future_; continue; }
    accepted_msg_ = command_msg_;
    return Answer::Command;
  }
  return Answer::Nothing;
}

void DdsSimLink::safe_command() {
  const RobotState& s = *state_;
  JointCommand& c = *command_;
  c.step = s.step;
  c.nj = s.nj;
  for (int j = 0; j < s.nj; ++j) c.tau[j] = safe_kp_ * (q_hold_[j] - s.q[j]) - safe_kd_ * s.qd[j];
  ++safe_ticks_;
}

// A tool's SimControl: pause holds this process (no physics, no timeouts) until resume, or until
// the run is interrupted (Ctrl-C, SIGTERM): a paused run still ends when asked to.
void DdsSimLink::poll_control(double time) {
  while (link_->take(control_msg_, std::chrono::nanoseconds(0))) {
    switch (control_msg_.command()) {
      case msg::SIM_PAUSE:
        ++pauses_;
        std::fprintf(stderr, "[dds] paused at t=%.3f s\n", time);
        // The tool's message reaches the controller on its own, and may come late: its writer is
        // new, and the controller's reader accepts its samples only once it has discovered it
        // (under load that took longer than dds.timeout_ms, and the controller declared this
        // simulator lost). The controller hears it from here too, over a link matched long ago.
        announce(true, "paused by a tool");
        for (;;) {
          if (interrupted()) {
            std::fprintf(stderr, "[dds] interrupted while paused at t=%.3f s\n", time);
            return;  // update() sees the interrupt; the executor ends the run
          }
          if (!link_->take(control_msg_, milliseconds(20))) continue;
          if (control_msg_.command() == msg::SIM_RESUME) break;
        }
        announce(false, "");
        std::fprintf(stderr, "[dds] resumed at t=%.3f s\n", time);
        break;
      case msg::SIM_RESET:
        ++unsupported_;
        std::fprintf(stderr, "[dds] SimControl reset is not supported; ignored\n");
        break;
      default:  // a resume without a pause (the link does not read its own writes)
        break;
    }
  }
}

void DdsSimLink::update(const Tick& tick) {
  const auto tick_start = steady_clock::now();
  const RobotState& s = *state_;
  poll_control(s.time);
  // Write the first state once a controller's reader has matched, so that it cannot miss it
  // (no reader within dds.wait_s: the wait for its answer below fails with the message).
  // dds.wait_s is the budget of the whole join: a reader's match, then the first answer.
  if (peer_ == Peer::Waiting) link_->wait_for_peers(1, params_.wait(), [this] { return interrupted(); });
  const auto join_left = std::max(nanoseconds(0), params_.wait() - duration_cast<nanoseconds>(steady_clock::now() - tick_start));
  if (interrupted()) return;  // the executor ends the run ("interrupted") before the next tick
  to_message(s, state_msg_);
  link_->write(state_msg_);
  tick.about_to_wait();  // the simulator prepares its next step while the controller computes
  switch (peer_) {
    case Peer::Waiting:
    case Peer::Joined: {
      const Answer a = receive(s.step, s.nj, peer_ == Peer::Waiting ? join_left : params_.timeout());
      if (peer_ == Peer::Waiting) join_wait_s_ = duration<double>(steady_clock::now() - tick_start).count();
      if (a == Answer::Command) {
        set_peer(Peer::Joined);
        *command_ = received_;
        if (command_msg_.final_command()) {
          set_peer(Peer::Ended);
          tick.request_stop("controller ended");
        }
        return;
      }
      if (a == Answer::Interrupted) return;
      if (a == Answer::ControllerEnded) {
        std::fprintf(stderr, "[dds] the controller ended (its summary came instead of its final command)\n");
        set_peer(Peer::Ended);
        tick.request_stop("controller ended");
        return;
      }
      if (peer_ == Peer::Waiting)
        throw RunError("no controller answered within dds.wait_s = " + Summary::number(params_.wait_s) +
                       " s (domain " + std::to_string(params_.domain) + ", transport " + params_.transport + ")");
      set_peer(Peer::Lost);
      ++losses_;
      if (first_loss_s_ < 0) first_loss_s_ = s.time;
      q_hold_ = s.q;
      std::fprintf(stderr,
                   "[dds] controller lost at t=%.3f s: no command for step %llu within %g ms; safe mode "
                   "(joint PD hold, kp %g, kd %g)%s\n",
                   s.time, static_cast<unsigned long long>(s.step), params_.timeout_ms, safe_kp_, safe_kd_,
                   on_loss_ == "end" ? ", ending the run" : ", waiting for a controller");
      if (on_loss_ == "end") tick.request_stop("controller lost");
      safe_command();
      return;
    }
    case Peer::Lost:
      // Real time while holding: wait one period for a controller that answers this state.
      if (receive(s.step, s.nj, duration_cast<nanoseconds>(duration<double>(period()))) == Answer::Command) {
        set_peer(Peer::Joined);
        ++rejoins_;
        std::fprintf(stderr, "[dds] controller re-joined at t=%.3f s (step %llu)\n", s.time,
                     static_cast<unsigned long long>(s.step));
        *command_ = received_;
        return;
      }
      safe_command();
      return;
    case Peer::Ended:
      return;
  }
}

void DdsSimLink::announce(bool paused, const char* reason) {
  msg::SimControl c;
  c.command(paused ? msg::SIM_PAUSE : msg::SIM_RESUME);
  c.step(state_->step);
  c.reason(reason);
  link_->write(c);
}

void DdsSimLink::held(bool on) {
  if (!link_ || peer_ == Peer::Ended) return;
  announce(on, on ? "held by the simulator process" : "");
  if (on) ++holds_;
  std::fprintf(stderr, on ? "[dds] held at t=%.3f s (the controller waits)\n" : "[dds] going on at t=%.3f s\n",
               state_->time);
}

void DdsSimLink::stop() {
  if (!link_) return;
  if (peer_ != Peer::Ended) {
    msg::SimControl end;
    end.command(msg::SIM_END);
    end.step(state_->step);
    end.reason("simulator run ended");
    link_->write(end);
  }
  if (peer_ == Peer::Waiting || peer_ == Peer::Lost) return;
  link_->spinning(false);
  // The controller answers the end (or its own final command) with its run summary.
  if (controller_summary_.empty() && link_->take_summary(summary_msg_, seconds(5)))
    take_controller_summary(summary_msg_);
  if (controller_summary_.empty()) std::fprintf(stderr, "[dds] the controller sent no summary within 5 s\n");
}

void DdsSimLink::summarize(Summary& s) const {
  auto n = [](long long v) { return std::to_string(v); };
  s.set_json("dds", "{\"side\": \"simulator\", \"domain\": " + n(params_.domain) + ", \"transport\": " +
                        Summary::quote(params_.transport) + ", \"commands_rejected\": {\"wrong_joint_count\": " +
                        n(wrong_size_) + ", \"not_finite\": " + n(not_finite_) + ", \"stale\": " + n(stale_) +
                        ", \"future\": " + n(future_) + "}, \"states_resent\": " + n(resent_) +
                        ", \"commands_repeated\": " + n(repeated_) + ", \"peer_losses\": " + n(losses_) +
                        ", \"first_loss_s\": " + (first_loss_s_ < 0 ? "null" : Summary::number(first_loss_s_)) +
                        ", \"rejoins\": " + n(rejoins_) + ", \"join_wait_s\": " + Summary::number(join_wait_s_) +
                        ", \"safe_mode_ticks\": " + n(safe_ticks_) +
                        ", \"pauses\": " + n(pauses_) + ", \"holds\": " + n(holds_) +
                        ", \"unsupported_controls\": " + n(unsupported_) + "}");
  // The controller's keys, as an in-process run would have them. The host's own keys stay this
  // process's, but control_tick_us is the controller's (this process has no control tick).
  static const std::set<std::string> host_keys = {"graph", "sim_time_s", "wall_time_s", "realtime_factor",
                                                  "ticks", "rate_hz", "stop_reason", "error", "startup_ms",
                                                  "success", "tick_us", "control_tick_us", "component_update_us"};
  for (const auto& [key, value] : controller_summary_) {
    if (key == "control_tick_us")
      s.set_json(key, value);  // the controller's tick, measured in its process (CONTRACTS)
    else if (key == "component_update_us" || key == "graph" || key == "error")
      s.set_json("controller_" + key, value);
    else if (key == "stop_reason" && peer_ == Peer::Ended)
      s.set_json("stop_reason", value);  // why the controller ended the run ("plan done")
    else if (!host_keys.count(key) && !s.has(key))
      s.set_json(key, value);
  }
}

}  // namespace wbc::dds
