<?xml version="1.0"?>
<!-- Four steps backwards of 0.2 m, then the left foot closes beside the right.
     World frame, sole centres; the robot starts with its soles at (0.03, +-0.09), facing +x.
     Times: the planner's (planner.step_time, planner.double_support_time) unless given. -->
<footsteps>
  <step foot="left" x="-0.1700" y="0.0900" yaw_deg="0.0"/>
  <step foot="right" x="-0.3700" y="-0.0900" yaw_deg="0.0"/>
  <step foot="left" x="-0.5700" y="0.0900" yaw_deg="0.0"/>
  <step foot="right" x="-0.7700" y="-0.0900" yaw_deg="0.0"/>
  <step foot="left" x="-0.7700" y="0.0900" yaw_deg="0.0"/>
</footsteps>
