<!-- The controller half of walk_stabilized.xml over Fast DDS (with dist_sim.xml): dist_controller.xml
     plus the DCM stabiliser, wired as walk_stabilized.xml wires it, its state from the link. -->
<graph>
  <include file="dist_controller.xml"/>
  <component name="stabilizer" type="DcmStabilizer"/>
  <connect from="dds.state" to="stabilizer.state"/>
  <connect from="planner.com_ref" to="stabilizer.plan_com"/>
  <connect from="planner.support" to="stabilizer.support"/>
  <connect from="planner.swing_ref" to="stabilizer.plan_swing"/>
  <connect from="planner.footstep_plan" to="stabilizer.footstep_plan"/>
  <disconnect to="reach.plan_com"/>
  <connect from="stabilizer.com_ref" to="reach.plan_com"/>
  <disconnect to="impedance.plan"/>
  <connect from="stabilizer.swing_ref" to="impedance.plan"/>
  <connect from="stabilizer.step_adjustment" to="planner.step_adjustment" delay="1"/>
</graph>
