#pragma once
// A time constant for the friction dimensions of contacts apart from the normal's (MuJoCo 2.2.2
// has one solref per contact; later releases add solreffriction). A robot file declares it as
//   <custom><numeric name="solreffriction" data="TIMECONST DAMPRATIO"/></custom>
// and the backend rescales each elliptic contact's friction rows' reference acceleration, −B v,
// by B_friction / B_contact = timeconst_contact / TIMECONST between mj_step1 and mj_step2 (the
// friction rows have no stiffness term; MuJoCo's B = 2 / (dmax · timeconst) for any dampratio).
// Why: with one solref a soft normal (a low impact peak) is also a soft tangential give — a heel
// meeting the ground at 1 m/s forward creeps 5–8 mm at 12.5 ms (README "The paper's table").

#include <mujoco/mujoco.h>

#include <string>

namespace wbc {

// The robot file's friction time constant (s), or 0 when it declares none. Throws ConfigError
// naming `robot_file` for a malformed declaration or one this model cannot apply (pyramidal
// cones, RK4, a time constant not above 0).
double friction_time_constant(const mjModel* m, const std::string& robot_file);

// Rescales the friction rows' reference of every active contact (after mj_step1).
void apply_friction_time_constant(const mjModel* m, mjData* d, double timeconst);

}  // namespace wbc
