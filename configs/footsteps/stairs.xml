<?xml version="1.0"?>
<!-- Up and down configs/scenes/stairs.xml, one foot per tread (the swing foot climbs two treads,
     24 cm, the feet 12 cm apart in height), two steps on the landing, then the left foot closes
     beside the right on the ground. World frame, sole centres (each tread's middle); the robot
     starts with its soles at (0.03, +-0.09), facing +x. -->
<footsteps>
  <step foot="left" x="0.40" y="0.09" z="0.12"/>
  <step foot="right" x="0.70" y="-0.09" z="0.24"/>
  <step foot="left" x="1.00" y="0.09" z="0.36"/>
  <step foot="right" x="1.30" y="-0.09" z="0.48"/>
  <step foot="left" x="1.60" y="0.09" z="0.48"/>
  <step foot="right" x="1.90" y="-0.09" z="0.48"/>
  <step foot="left" x="2.20" y="0.09" z="0.36"/>
  <step foot="right" x="2.50" y="-0.09" z="0.24"/>
  <step foot="left" x="2.80" y="0.09" z="0.12"/>
  <step foot="right" x="3.10" y="-0.09"/>
  <step foot="left" x="3.10" y="0.09"/>
</footsteps>
