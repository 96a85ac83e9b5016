<!-- The controller half of walk_impedance.xml over Fast DDS (see dist_sim.xml): the same
     components and wiring, with the simulator's state and command crossing the link `dds`. -->
<graph rate="1000">
  <component name="dds" type="DdsControllerLink"/>
  <component name="planner" type="LipmPlanner"/>
  <component name="contact" type="ContactEstimator"/>
  <component name="landings" type="LandingMonitor"/>
  <component name="impedance" type="ImpedanceCompensator"/>
  <component name="reach" type="ReachRegulator"/>
  <component name="tasks" type="TaskSet"/>
  <component name="qp" type="QpSolver"/>
  <component name="torque" type="TaskTorque"/>
  <connect from="dds.state" to="planner.state"/>
  <connect from="dds.state" to="contact.state"/>
  <connect from="dds.state" to="landings.state"/>
  <connect from="planner.support" to="landings.support"/>
  <connect from="contact.contact" to="impedance.contact"/>
  <connect from="contact.contact" to="tasks.contact"/>
  <connect from="dds.state" to="tasks.state"/>
  <connect from="dds.state" to="torque.state"/>
  <connect from="planner.com_ref" to="reach.plan_com"/>
  <connect from="dds.state" to="reach.state"/>
  <connect from="planner.support" to="reach.support"/>
  <connect from="reach.com_ref" to="tasks.com_ref"/>
  <connect from="impedance.task_support" to="tasks.support"/>
  <connect from="planner.support" to="impedance.support"/>
  <connect from="planner.swing_ref" to="impedance.plan"/>
  <connect from="impedance.swing_ref" to="tasks.swing_ref"/>
  <connect from="tasks.problem" to="qp.problem"/>
  <connect from="tasks.problem" to="torque.problem"/>
  <connect from="qp.solution" to="torque.solution"/>
  <connect from="torque.command" to="dds.command" delay="1"/>
  <connect from="planner.support" to="dds.support" delay="1"/>
  <connect from="qp.solution" to="dds.qp" delay="1"/>
  <!-- As walk_impedance.xml: the planner reads the contact for planner.reanchor only. -->
  <connect from="contact.contact" to="planner.contact"/>
  <set name="planner.late_contact" value="false"/>
</graph>
