#include "qp_solver_component.hpp"
#include "wbc/plugin.hpp"

WBC_PLUGIN("qp_solver", WBC_COMPONENT("QpSolver", wbc::plugins::QpSolver,
                                      "Dense QP solver (Goldfarb-Idnani), QpProblem -> QpSolution"))
