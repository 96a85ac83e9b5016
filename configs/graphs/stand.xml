<!-- Standing balance with the whole-body QP (eq. 8-10): the robot holds its CoM (or follows a
     sine: set ref.amplitude) on flat ground. Pushes: sim.push.force / start / duration. -->
<graph rate="1000" duration="20.0">
  <component name="sim" type="Simulator"/>
  <component name="ref" type="StandReference"/>
  <component name="tasks" type="TaskSet"/>
  <component name="qp" type="QpSolver"/>
  <component name="torque" type="TaskTorque"/>
  <connect from="sim.state" to="ref.state"/>
  <connect from="sim.state" to="tasks.state"/>
  <connect from="ref.com_ref" to="tasks.com_ref"/>
  <connect from="tasks.problem" to="qp.problem"/>
  <connect from="tasks.problem" to="torque.problem"/>
  <connect from="qp.solution" to="torque.solution"/>
  <connect from="sim.state" to="torque.state"/>
  <connect from="torque.command" to="sim.command" delay="1"/>
</graph>
