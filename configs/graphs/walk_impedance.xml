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
  <!-- The planner reads the contact for one thing here (beyond the paper): a foot that lands so
       far off its footstep that the footstep is not on its sole (an edge caught it early) takes
       its support's ZMP reference onto the sole (`planner.reanchor`). Seeking a late contact is
       walk_touchdown.xml's. -->
  <connect from="contact.contact" to="planner.contact"/>
  <set name="planner.late_contact" value="false"/>
</graph>
