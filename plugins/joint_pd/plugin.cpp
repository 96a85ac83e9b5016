#include "joint_pd.hpp"
#include "wbc/plugin.hpp"

WBC_PLUGIN("joint_pd", WBC_COMPONENT("JointPD", wbc::plugins::JointPD,
                                     "Joint PD holding the stand keyframe"))
