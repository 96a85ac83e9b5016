<?xml version="1.0"?>
<!-- Turn in place 90 degrees to the left about the feet's mid-point, 22.5 degrees per pair of steps.
     World frame, sole centres; the robot starts with its soles at (0.03, +-0.09), facing +x.
     Times: the planner's (planner.step_time, planner.double_support_time) unless given. -->
<footsteps>
  <step foot="left" x="-0.0044" y="0.0831" yaw_deg="22.5"/>
  <step foot="right" x="0.0644" y="-0.0831" yaw_deg="22.5"/>
  <step foot="left" x="-0.0336" y="0.0636" yaw_deg="45.0"/>
  <step foot="right" x="0.0936" y="-0.0636" yaw_deg="45.0"/>
  <step foot="left" x="-0.0531" y="0.0344" yaw_deg="67.5"/>
  <step foot="right" x="0.1131" y="-0.0344" yaw_deg="67.5"/>
  <step foot="left" x="-0.0600" y="0.0000" yaw_deg="90.0"/>
  <step foot="right" x="0.1200" y="-0.0000" yaw_deg="90.0"/>
</footsteps>
