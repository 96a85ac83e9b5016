<!-- walk_impedance.xml plus late-contact handling (beyond the paper): a swing foot the plan puts
     down without contact keeps descending until it touches (plugins/touchdown_guard). For
     landings lower than planned, e.g. configs/scenes/step_down.xml. -->
<graph>
  <include file="walk_impedance.xml"/>
  <component name="touchdown" type="TouchdownGuard"/>
  <disconnect to="tasks.support"/>
  <disconnect to="tasks.swing_ref"/>
  <connect from="contact.contact" to="touchdown.contact"/>
  <connect from="impedance.task_support" to="touchdown.support_in"/>
  <connect from="impedance.swing_ref" to="touchdown.swing_in"/>
  <connect from="touchdown.support" to="tasks.support"/>
  <connect from="touchdown.swing_ref" to="tasks.swing_ref"/>
</graph>
