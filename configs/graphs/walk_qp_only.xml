<!-- The paper's baseline: LIPM preview-control walking tracked by the whole-body QP, no impedance
     compensator. Runs until the plan ends plus planner.settle_time (2 s) of standing. `reach`
     (beyond the paper) lowers the CoM reference while a double-support knee nears straight (long
     strides); the paper's walks never come that close, and pass through it unchanged. -->
<graph rate="1000">
  <component name="sim" type="Simulator"/>
  <component name="planner" type="LipmPlanner"/>
  <component name="contact" type="ContactEstimator"/>
  <component name="landings" type="LandingMonitor"/>
  <component name="reach" type="ReachRegulator"/>
  <component name="tasks" type="TaskSet"/>
  <component name="qp" type="QpSolver"/>
  <component name="torque" type="TaskTorque"/>
  <connect from="sim.state" to="planner.state"/>
  <connect from="sim.state" to="contact.state"/>
  <connect from="sim.state" to="landings.state"/>
  <connect from="planner.support" to="landings.support"/>
  <connect from="sim.state" to="tasks.state"/>
  <connect from="contact.contact" to="tasks.contact"/>
  <connect from="planner.com_ref" to="reach.plan_com"/>
  <connect from="sim.state" to="reach.state"/>
  <connect from="planner.support" to="reach.support"/>
  <connect from="reach.com_ref" to="tasks.com_ref"/>
  <connect from="planner.support" to="tasks.support"/>
  <connect from="planner.swing_ref" to="tasks.swing_ref"/>
  <connect from="tasks.problem" to="qp.problem"/>
  <connect from="tasks.problem" to="torque.problem"/>
  <connect from="qp.solution" to="torque.solution"/>
  <connect from="sim.state" to="torque.state"/>
  <connect from="torque.command" to="sim.command" delay="1"/>
</graph>
