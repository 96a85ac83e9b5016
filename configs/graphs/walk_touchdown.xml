<!-- walk_impedance.xml plus late-contact handling (beyond the paper): the planner reads the feet's
     contact, and a swing foot without contact at its planned touchdown keeps seeking the ground
     while the plan waits for it (plugins/lipm_planner, `planner.descent_speed`, `max_wait`,
     `max_extension`). For landings lower than planned, e.g. configs/scenes/step_down.xml. -->
<graph>
  <include file="walk_impedance.xml"/>
  <connect from="contact.contact" to="planner.contact"/>
</graph>
