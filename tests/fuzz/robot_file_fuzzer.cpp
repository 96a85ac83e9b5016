// libFuzzer target: arbitrary bytes as a robot file (MJCF, configs/robots/*.xml), compiled as a host
// does it (tinyxml2 pre-parse, MuJoCo's compiler, the description's checks), and when it is accepted,
// the controller's rigid-body model built from it and evaluated at the standing keyframe. A
// ConfigError is a correct answer; a crash, a sanitizer report, another exception or a non-finite
// model quantity of an accepted file is a bug.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz_input_file.hpp"
#include "wbc/error.hpp"
#include "wbc/model/model.hpp"
#include "wbc/model/robot_description.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // Its own directory, so that relative <include>s and mesh files resolve to nothing of ours.
  static const std::string dir = [] {
    char tmpl[] = "/tmp/wbc_robot_fuzz_XXXXXX";
    const char* d = ::mkdtemp(tmpl);
    return d ? std::string(d) : std::string("/tmp");
  }();
  static const std::string path = dir + "/robot.xml";
  if (!write_fuzz_input(path, data, size)) return 0;
  try {
    const wbc::RobotDescription robot = wbc::load_robot_description(path);
    const wbc::Model model = wbc::build_model(robot);
    wbc::Data d(model);
    const Eigen::VectorXd v = Eigen::VectorXd::Zero(robot.nv);
    wbc::compute_all(model, d, robot.q_stand, v);
    if (!std::isfinite(robot.total_mass) || !wbc::com_jdot_v(model, d).allFinite()) std::abort();
  } catch (const wbc::ConfigError&) {
  }
  return 0;
}
