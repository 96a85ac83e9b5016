// The test components as a plugin, for tests that run the real wbc_host.
#include "test_components.hpp"
#include "wbc/plugin.hpp"

using namespace wbc::test;
WBC_PLUGIN("test_components",
           WBC_COMPONENT("TestCounter", Counter, "counts its updates"),
           WBC_COMPONENT("TestAdder", Adder, "in + offset"),
           WBC_COMPONENT("TestCountSink", CountSink, "stops the run at a count"),
           WBC_COMPONENT("TestThrower", Thrower, "throws on request"),
           WBC_COMPONENT("TestConstantTorque", ConstantTorque, "constant joint torques"))
