<!-- A pit where the first right step lands (x = 0.70, y = -0.09): the ground is lowered to ground_z
     and four platforms with their tops at z = 0 surround a 0.30 x 0.25 m hole, so the right foot
     lands lower than planned and the next right step climbs out of it. The depth is -ground_z
     (override with sim.scene.ground_z). -->
<scene ground_z="-0.02">
  <box name="start" x="-0.725" y="0" height="0" size_x="2.55" size_y="2"/>
  <box name="far" x="2.425" y="0" height="0" size_x="3.15" size_y="2"/>
  <box name="left_lane" x="0.70" y="0.5" height="0" size_x="0.30" size_y="1.0"/>
  <box name="right_lane" x="0.70" y="-0.625" height="0" size_x="0.30" size_y="0.75"/>
</scene>
