#include "contact_estimator.hpp"
#include "wbc/plugin.hpp"

WBC_PLUGIN("contact_estimator",
           WBC_COMPONENT("ContactEstimator", wbc::plugins::ContactEstimator,
                         "Ground contact wrench of each foot from its ankle F/T sensor"))
