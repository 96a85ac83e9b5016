<?xml version="1.0"?>
<!-- Three side steps of 0.15 m to the left, one step in place (the right foot then leads),
     and three back to the start. World frame, sole centres; the robot starts with its soles at
     (0.03, +-0.09), facing +x. -->
<footsteps>
  <step foot="left" x="0.0300" y="0.2400"/>
  <step foot="right" x="0.0300" y="0.0600"/>
  <step foot="left" x="0.0300" y="0.3900"/>
  <step foot="right" x="0.0300" y="0.2100"/>
  <step foot="left" x="0.0300" y="0.5400"/>
  <step foot="right" x="0.0300" y="0.3600"/>
  <step foot="left" x="0.0300" y="0.5400"/>
  <step foot="right" x="0.0300" y="0.2100"/>
  <step foot="left" x="0.0300" y="0.3900"/>
  <step foot="right" x="0.0300" y="0.0600"/>
  <step foot="left" x="0.0300" y="0.2400"/>
  <step foot="right" x="0.0300" y="-0.0900"/>
  <step foot="left" x="0.0300" y="0.0900"/>
</footsteps>
