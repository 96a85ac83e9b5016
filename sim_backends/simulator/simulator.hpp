#pragma once
// The simulator component (named `sim` in graphs): loads the robot and the scene into the backend
// `backend` (wbc_simbackend_<backend>.so), runs `period / timestep` physics steps per tick with
// the previous tick's joint command (torques clamped to the robot's limits, NaN commands rejected),
// applies the configured push, publishes the RobotState, detects falls and writes the summary.
// Sensor realism: the F/T wrenches it publishes carry `ft_bias` (constant, every axis) and
// Gaussian `ft_noise` (σ per axis) from a generator seeded by `seed`, so a run is repeatable.
//
// Tick k: apply command k-1 over [t(k-1), t(k)], then publish state k (tick 0: the initial state).
// The F/T (and ground-truth) wrenches of state k are means over the tick's physics steps, as a
// sensor sampled at the control rate reports them.

#include <Eigen/Core>
#include <map>
#include <memory>
#include <random>
#include <string>

#include "wbc/component.hpp"
#include "wbc/sim/sim_backend.hpp"
#include "wbc/types/robot_state.hpp"

namespace wbc::sim {

class Simulator : public Component {
 public:
  ~Simulator() override;
  void declare(Interface& io) override;
  void configure() override;
  void update(const Tick& tick) override;
  // The command-independent half of the next tick's first physics step (SimBackend::prepare_step).
  void prepare_next_update() override;
  void summarize(Summary& s) const override;

 private:
  // averaged: the F/T and ground wrenches are the means over the tick's substeps
  void publish(std::uint64_t step, double time, bool averaged = false);

  Input<JointCommand> command_;
  Output<RobotState> state_;
  // parameters
  std::string backend_name_, robot_file_, scene_file_;
  static constexpr double kDivergedSpeed = 100;  // m/s of the base: beyond it the physics has diverged
  std::map<std::string, std::string> scene_overrides_;
  double timestep_ = 0.0005, friction_ = 1.0;
  std::vector<double> push_force_;
  double push_start_ = 1.0, push_duration_ = 0.0;
  double fall_height_ratio_ = 0.5, fall_tilt_deg_ = 45.0;
  bool stop_on_fall_ = true;
  std::vector<double> ft_noise_, ft_bias_;  // "force,torque": Gaussian σ, constant offset
  int seed_ = 0;
  // set up in configure
  RobotDescription robot_;
  Scene scene_;
  std::unique_ptr<SimBackend> backend_;
  int substeps_ = 1, nj_ = 0;
  Eigen::VectorXd q_, v_, tau_limit_;
  std::array<double, kMaxJoints> tau_{};
  std::array<Wrench, 2> ft_sub_{}, ft_mean_{}, ground_sub_{}, ground_mean_{};
  std::array<bool, 2> contact_sub_{};
  double initial_height_ = 0;
  std::mt19937_64 rng_;
  std::normal_distribution<double> gauss_{0.0, 1.0};
  // run statistics
  bool fell_ = false;
  double fall_time_ = 0, max_tilt_deg_ = 0;
  std::array<double, 2> peak_fz_{};
  long long rejected_commands_ = 0;
  const char* fall_cause_ = "";
  const char* fall_body_ = "";  // the backend's name of the body that touched, for that cause
};

}  // namespace wbc::sim
