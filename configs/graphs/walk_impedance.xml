<!-- The paper's controller: walk_qp_only.xml plus the impedance compensator between the planner's
     swing-foot reference and the task set (eq. 1-3). -->
<graph>
  <include file="walk_qp_only.xml"/>
  <component name="impedance" type="ImpedanceCompensator"/>
  <disconnect to="tasks.swing_ref"/>
  <connect from="contact.contact" to="impedance.contact"/>
  <connect from="planner.support" to="impedance.support"/>
  <connect from="planner.swing_ref" to="impedance.plan"/>
  <connect from="impedance.swing_ref" to="tasks.swing_ref"/>
  <disconnect to="tasks.support"/>
  <connect from="impedance.task_support" to="tasks.support"/>
</graph>
