#pragma once
// Plays a walking-command timeline from a file (configs/commands/*.xml) on its `command` output:
//   <commands>
//     <walk t="0" vx="0.2"/>                       from t = 0 s: 0.2 m/s forward
//     <walk t="4" vx="0.1" yaw_rate_deg="15"/>     vx, vy (m/s), yaw_rate_deg (deg/s), 0 if absent
//     <stop t="11"/>                               stop: close the feet and stand
//     <walk t="14" vy="0.1"/>                      a walk after a stop starts again from standing
//     <stop t="17"/>                               the last entry, a stop: the run ends once the
//   </commands>                                    robot stands (end="false": it stands on)
// Each entry holds from its time until the next (times strictly increasing); before the first,
// stop. A stop ends the run when its end attribute says so (default: true for the last entry,
// false before). Errors name file:line.

#include <string>
#include <vector>

#include "command_file.hpp"
#include "wbc/component.hpp"
#include "wbc/types/references.hpp"

namespace wbc::plugins {

class CommandTimeline : public Component {
 public:
  void declare(Interface& io) override;
  void configure() override;
  void start() override;
  void update(const Tick& tick) override;
  void summarize(Summary& s) const override;

 private:
  Output<WalkCommand> out_;
  std::string file_;
  std::vector<TimedCommand> entries_;
  size_t next_ = 0;  // the first entry not yet in force
};

}  // namespace wbc::plugins
