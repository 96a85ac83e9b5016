#include "contact_spring.hpp"

#include <string>

#include "wbc/error.hpp"

namespace wbc {

ContactSpring bullet_contact_spring(const RobotDescription& robot) {
  double timeconst = 0.005, dampratio = 1.0;
  if (const NumericDesc* n = robot.numeric("bullet_contact")) {
    auto fail = [&](const std::string& what) {
      throw ConfigError("robot file '" + robot.file + "': numeric 'bullet_contact' " + what);
    };
    if (n->data.empty() || n->data.size() > 2) fail("needs data=\"TIMECONST [DAMPRATIO]\"");
    timeconst = n->data[0];
    if (n->data.size() > 1) dampratio = n->data[1];
    if (!(timeconst > 0)) fail("needs a time constant above 0 (got " + std::to_string(timeconst) + ")");
    if (!(dampratio > 0)) fail("needs a damping ratio above 0 (got " + std::to_string(dampratio) + ")");
  }
  const double m = 0.125 * robot.total_mass;
  return {m / (timeconst * timeconst), 2 * dampratio * m / timeconst};
}

}  // namespace wbc
