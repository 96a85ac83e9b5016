#include "friction_reference.hpp"

#include <algorithm>

#include "wbc/error.hpp"

namespace wbc {

double friction_time_constant(const mjModel* m, const std::string& robot_file) {
  const int id = mj_name2id(m, mjOBJ_NUMERIC, "solreffriction");
  if (id < 0) return 0.0;
  auto fail = [&](const std::string& what) { throw ConfigError("robot file '" + robot_file + "': numeric 'solreffriction' " + what); };
  if (m->numeric_size[id] < 1) fail("has no data (timeconst [dampratio])");
  const double tc = m->numeric_data[m->numeric_adr[id]];
  if (!(tc > 0)) fail("needs a time constant above 0 (got " + std::to_string(tc) + ")");
  if (m->opt.cone != mjCONE_ELLIPTIC) fail("needs cone=\"elliptic\" (pyramidal rows mix normal and friction)");
  if (m->opt.integrator == mjINT_RK4) fail("needs the Euler integrator (RK4 steps whole)");
  return tc;
}

void apply_friction_time_constant(const mjModel* m, mjData* d, double timeconst) {
  const bool safe = !(m->opt.disableflags & mjDSBL_REFSAFE);
  const double tf = safe ? std::max(timeconst, 2 * m->opt.timestep) : timeconst;
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    if (con.efc_address < 0 || con.dim < 3 || !(con.solref[0] > 0)) continue;  // direct-form solref: left as it is
    const double tn = safe ? std::max(con.solref[0], 2 * m->opt.timestep) : con.solref[0];
    const double scale = tn / tf;
    for (int j = 1; j < con.dim; ++j) d->efc_aref[con.efc_address + j] *= scale;
  }
}

}  // namespace wbc
