#pragma once
// Bullet's robot contacts are compliant: per contact point a spring and damper
// (btCollisionObject::setContactStiffnessAndDamping) of a critically damped oscillator that gives
// an eighth of the robot's mass the time constant TIMECONST. A robot file declares it as
//   <custom><numeric name="bullet_contact" data="TIMECONST [DAMPRATIO]"/></custom>
// (MuJoCo ignores it; MuJoCo's soles have their own solref). Without it: 5 ms, critically damped.
// Why it is the robot's: the give of the soles is what a heel impact loads the foot through; at
// 5 ms Bullet's heel met a box with 410–690 N within 2 ms, which the QP had not planned, and the
// foot rebounded (README "The Bullet backend").

#include "wbc/model/robot_description.hpp"

namespace wbc {

struct ContactSpring {
  double stiffness = 0;  // N/m, per contact point
  double damping = 0;    // N s/m
};

// The robot file's Bullet contact, or the 5 ms default. Throws ConfigError naming the robot file
// for a malformed declaration (no data, more than two numbers, a time constant or damping ratio
// not above 0).
ContactSpring bullet_contact_spring(const RobotDescription& robot);

}  // namespace wbc
