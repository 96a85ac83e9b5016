<!-- The robot on flat ground, its joints held at the "stand" keyframe by joint PD loops, the
     pelvis free. A check of the robot, the simulator and its F/T sensors, not a balance
     controller. -->
<graph rate="1000" duration="3.0">
  <component name="sim" type="Simulator"/>
  <component name="pd" type="JointPD"/>
  <connect from="sim.state" to="pd.state"/>
  <connect from="pd.command" to="sim.command" delay="1"/>
</graph>
