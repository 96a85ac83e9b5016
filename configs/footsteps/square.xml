<?xml version="1.0"?>
<!-- A 1 m square to the left: each side 0.2 m steps (the right foot closes at the corner),
     each corner a 90 degree turn in place (22.5 degrees per pair of steps); it ends where it
     started, turned 360 degrees. World frame, sole centres; the robot starts with its soles at
     (0.03, +-0.09), facing +x. -->
<footsteps>
  <step foot="left" x="0.2300" y="0.0900" yaw_deg="0.0"/>
  <step foot="right" x="0.4300" y="-0.0900" yaw_deg="0.0"/>
  <step foot="left" x="0.6300" y="0.0900" yaw_deg="0.0"/>
  <step foot="right" x="0.8300" y="-0.0900" yaw_deg="0.0"/>
  <step foot="left" x="1.0300" y="0.0900" yaw_deg="0.0"/>
  <step foot="right" x="1.0300" y="-0.0900" yaw_deg="0.0"/>
  <step foot="left" x="0.9956" y="0.0831" yaw_deg="22.5"/>
  <step foot="right" x="1.0644" y="-0.0831" yaw_deg="22.5"/>
  <step foot="left" x="0.9664" y="0.0636" yaw_deg="45.0"/>
  <step foot="right" x="1.0936" y="-0.0636" yaw_deg="45.0"/>
  <step foot="left" x="0.9469" y="0.0344" yaw_deg="67.5"/>
  <step foot="right" x="1.1131" y="-0.0344" yaw_deg="67.5"/>
  <step foot="left" x="0.9400" y="0.0000" yaw_deg="90.0"/>
  <step foot="right" x="1.1200" y="-0.0000" yaw_deg="90.0"/>
  <step foot="left" x="0.9400" y="0.2000" yaw_deg="90.0"/>
  <step foot="right" x="1.1200" y="0.4000" yaw_deg="90.0"/>
  <step foot="left" x="0.9400" y="0.6000" yaw_deg="90.0"/>
  <step foot="right" x="1.1200" y="0.8000" yaw_deg="90.0"/>
  <step foot="left" x="0.9400" y="1.0000" yaw_deg="90.0"/>
  <step foot="right" x="1.1200" y="1.0000" yaw_deg="90.0"/>
  <step foot="left" x="0.9469" y="0.9656" yaw_deg="112.5"/>
  <step foot="right" x="1.1131" y="1.0344" yaw_deg="112.5"/>
  <step foot="left" x="0.9664" y="0.9364" yaw_deg="135.0"/>
  <step foot="right" x="1.0936" y="1.0636" yaw_deg="135.0"/>
  <step foot="left" x="0.9956" y="0.9169" yaw_deg="157.5"/>
  <step foot="right" x="1.0644" y="1.0831" yaw_deg="157.5"/>
  <step foot="left" x="1.0300" y="0.9100" yaw_deg="180.0"/>
  <step foot="right" x="1.0300" y="1.0900" yaw_deg="180.0"/>
  <step foot="left" x="0.8300" y="0.9100" yaw_deg="180.0"/>
  <step foot="right" x="0.6300" y="1.0900" yaw_deg="180.0"/>
  <step foot="left" x="0.4300" y="0.9100" yaw_deg="180.0"/>
  <step foot="right" x="0.2300" y="1.0900" yaw_deg="180.0"/>
  <step foot="left" x="0.0300" y="0.9100" yaw_deg="180.0"/>
  <step foot="right" x="0.0300" y="1.0900" yaw_deg="180.0"/>
  <step foot="left" x="0.0644" y="0.9169" yaw_deg="202.5"/>
  <step foot="right" x="-0.0044" y="1.0831" yaw_deg="202.5"/>
  <step foot="left" x="0.0936" y="0.9364" yaw_deg="225.0"/>
  <step foot="right" x="-0.0336" y="1.0636" yaw_deg="225.0"/>
  <step foot="left" x="0.1131" y="0.9656" yaw_deg="247.5"/>
  <step foot="right" x="-0.0531" y="1.0344" yaw_deg="247.5"/>
  <step foot="left" x="0.1200" y="1.0000" yaw_deg="270.0"/>
  <step foot="right" x="-0.0600" y="1.0000" yaw_deg="270.0"/>
  <step foot="left" x="0.1200" y="0.8000" yaw_deg="270.0"/>
  <step foot="right" x="-0.0600" y="0.6000" yaw_deg="270.0"/>
  <step foot="left" x="0.1200" y="0.4000" yaw_deg="270.0"/>
  <step foot="right" x="-0.0600" y="0.2000" yaw_deg="270.0"/>
  <step foot="left" x="0.1200" y="0.0000" yaw_deg="270.0"/>
  <step foot="right" x="-0.0600" y="0.0000" yaw_deg="270.0"/>
  <step foot="left" x="0.1131" y="0.0344" yaw_deg="292.5"/>
  <step foot="right" x="-0.0531" y="-0.0344" yaw_deg="292.5"/>
  <step foot="left" x="0.0936" y="0.0636" yaw_deg="315.0"/>
  <step foot="right" x="-0.0336" y="-0.0636" yaw_deg="315.0"/>
  <step foot="left" x="0.0644" y="0.0831" yaw_deg="337.5"/>
  <step foot="right" x="-0.0044" y="-0.0831" yaw_deg="337.5"/>
  <step foot="left" x="0.0300" y="0.0900" yaw_deg="360.0"/>
  <step foot="right" x="0.0300" y="-0.0900" yaw_deg="360.0"/>
</footsteps>
