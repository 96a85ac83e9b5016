<!-- The paper's controller (walk_impedance.xml) with a DCM stabiliser between the planner and the
     rest (beyond the paper): the CoM reference gets DCM feedback within the support polygon, and
     the swing foot's footstep moves by what the polygon cannot take (plugins/dcm_stabilizer). -->
<graph>
  <include file="walk_impedance.xml"/>
  <component name="stabilizer" type="DcmStabilizer"/>
  <connect from="sim.state" to="stabilizer.state"/>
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
