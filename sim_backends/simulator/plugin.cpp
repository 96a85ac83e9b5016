#include "simulator.hpp"
#include "wbc/plugin.hpp"

WBC_PLUGIN("simulator", WBC_COMPONENT("Simulator", wbc::sim::Simulator,
                                      "Robot physics in a scene; backend mujoco or bullet"))
