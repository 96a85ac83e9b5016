<?xml version="1.0"?>
<!-- A quarter circle to the left, radius 1.2 m (the feet's mid-point), 11.25 degrees per pair of steps.
     World frame, sole centres; the robot starts with its soles at (0.03, +-0.09), facing +x.
     Times: the planner's (planner.step_time, planner.double_support_time) unless given. -->
<footsteps>
  <step foot="left" x="0.2466" y="0.1113" yaw_deg="11.2"/>
  <step foot="right" x="0.2817" y="-0.0652" yaw_deg="11.2"/>
  <step foot="left" x="0.4548" y="0.1745" yaw_deg="22.5"/>
  <step foot="right" x="0.5237" y="0.0082" yaw_deg="22.5"/>
  <step foot="left" x="0.6467" y="0.2771" yaw_deg="33.8"/>
  <step foot="right" x="0.7467" y="0.1274" yaw_deg="33.8"/>
  <step foot="left" x="0.8149" y="0.4151" yaw_deg="45.0"/>
  <step foot="right" x="0.9422" y="0.2878" yaw_deg="45.0"/>
  <step foot="left" x="0.9529" y="0.5833" yaw_deg="56.2"/>
  <step foot="right" x="1.1026" y="0.4833" yaw_deg="56.2"/>
  <step foot="left" x="1.0555" y="0.7752" yaw_deg="67.5"/>
  <step foot="right" x="1.2218" y="0.7063" yaw_deg="67.5"/>
  <step foot="left" x="1.1187" y="0.9834" yaw_deg="78.8"/>
  <step foot="right" x="1.2952" y="0.9483" yaw_deg="78.8"/>
  <step foot="left" x="1.1400" y="1.2000" yaw_deg="90.0"/>
  <step foot="right" x="1.3200" y="1.2000" yaw_deg="90.0"/>
</footsteps>
