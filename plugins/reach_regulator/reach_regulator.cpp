#include "reach_regulator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "wbc/model/robot_description.hpp"
#include "wbc/parameter.hpp"

namespace wbc::plugins {

void ReachRegulator::declare(Interface& io) {
  io.doc("Lowers the CoM reference while a support knee nears straight, and returns it once the knees bend again");
  io.input("state", state_).doc("measured joint angles (the knees)");
  io.input("support", support_).doc("which feet are in support: their knees are the ones watched");
  io.input("plan_com", plan_).doc("the CoM reference to follow (the planner's or the stabiliser's)");
  io.output("com_ref", out_).doc("the same, its height lowered by what the support knees ask");
  io.param("robot", robot_file_, "configs/robots/humanoid28.xml").doc("robot MJCF");
  io.param("knees", knees_, "left_knee,right_knee").doc("the left and the right knee joint (straight at their lower limit)");
  io.param("knee_min", knee_min_, 0.12).unit("rad").range(1e-3, 1.5)
      .doc("a support knee bent less than this from straight lowers the CoM");
  io.param("knee_release", knee_release_, 0.25).unit("rad").range(1e-3, 2)
      .doc("with every support knee bent more than this for release_time the CoM returns to the plan's height");
  io.param("release_time", release_time_, 1.5).unit("s").range(0, 100)
      .doc("how long the support knees stay bent more than knee_release before the CoM goes back up (longer than a step)");
  io.param("lower_rate", lower_rate_, 1.0).unit("m/s").range(0, 2)
      .doc("how fast the lowering grows with a straight support knee (in proportion below knee_min)");
  io.param("raise_rate", raise_rate_, 0.01).unit("m/s").range(0, 2).doc("how fast it goes back");
  io.param("ds_only", ds_only_, true).doc("watch the knees in double support only");
  io.param("max_lowering", max_lowering_, 0.06).unit("m").range(0, 0.3).doc("the most it lowers the CoM");
  io.param("bandwidth", bandwidth_, 10.0).unit("rad/s").range(0.1, 1000)
      .doc("natural frequency of the critically damped filter the CoM height follows the lowering through");
}

void ReachRegulator::configure() {
  if (knee_release_ <= knee_min_)
    throw ParamError("knee_release", "must be larger than knee_min (" + Summary::number(knee_min_) + " rad)");
  const RobotDescription robot = load_robot_parameter(robot_file_);
  check_state_joints(robot, *state_);
  knee_ = limited_joint_pair(robot, knees_, "knees");
  for (int k = 0; k < 2; ++k) straight_[k] = robot.joints[knee_[k]].lower;
}

void ReachRegulator::start() {
  target_ = lowering_ = lowering_rate_ = lowering_max_ = 0;
  bent_since_ = 0;
  engaged_ticks_ = 0;
}

void ReachRegulator::update(const Tick& tick) {
  const CentroidalReference& plan = *plan_;
  CentroidalReference& out = *out_;
  out = plan;
  if (!plan.valid) return;
  const RobotState& s = *state_;
  const Support& sup = *support_;
  double bend = std::numeric_limits<double>::infinity();  // the least bent support knee
  const bool double_support = !sup.valid || (sup.in_support[0] && sup.in_support[1]);
  if (double_support || !ds_only_)
    for (int k = 0; k < 2; ++k)
      if (!sup.valid || sup.in_support[k]) bend = std::min(bend, s.q[knee_[k]] - straight_[k]);
  if (bend < knee_min_) {
    target_ += lower_rate_ * std::min(1.0, (knee_min_ - bend) / knee_min_) * tick.dt;
    ++engaged_ticks_;
  }
  if (bend <= knee_release_) bent_since_ = tick.time;
  else if (tick.time - bent_since_ >= release_time_) target_ -= raise_rate_ * tick.dt;
  target_ = std::clamp(target_, 0.0, max_lowering_);
  // x'' = w² (target − x) − 2 w x', semi-implicit Euler: at rest at 0 it stays exactly 0.
  const double w = bandwidth_;
  const double acc = w * w * (target_ - lowering_) - 2 * w * lowering_rate_;
  lowering_rate_ += acc * tick.dt;
  lowering_ += lowering_rate_ * tick.dt;
  lowering_max_ = std::max(lowering_max_, lowering_);
  out.com[2] -= lowering_;
  out.com_vel[2] -= lowering_rate_;
  out.com_acc[2] -= acc;
}

void ReachRegulator::summarize(Summary& s) const {
  s.set("reach", std::vector<std::pair<std::string, double>>{{"lowering_max_m", lowering_max_},
                                                              {"engaged_ticks", static_cast<double>(engaged_ticks_)}});
}

}  // namespace wbc::plugins
