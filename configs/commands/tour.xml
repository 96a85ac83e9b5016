<?xml version="1.0"?>
<!-- A tour by velocity commands (configs/graphs/walk_command.xml): forward, a walking turn to the
     left, side steps to the left, stop. vx, vy in m/s (forward, left), yaw_rate_deg in deg/s; each
     holds from its t (s) until the next. The planner samples the command at each footstep, within
     its limits (planner.max_speed, max_side_speed, max_yaw_rate, max_acceleration). -->
<commands>
  <walk t="0" vx="0.25"/>
  <walk t="4" vx="0.15" yaw_rate_deg="20"/>
  <walk t="8" vy="0.1"/>
  <stop t="11"/>
</commands>
