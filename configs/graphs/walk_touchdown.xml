<!-- walk_impedance.xml plus late-contact handling (beyond the paper): the planner, which reads the
     feet's contact there, also seeks the ground with a swing foot that has no contact at its
     planned touchdown, the plan waiting for it (plugins/lipm_planner, `planner.late_contact`,
     `descent_speed`, `max_wait`, `max_extension`). For landings lower than planned, e.g.
     configs/scenes/step_down.xml. -->
<graph>
  <include file="walk_impedance.xml"/>
  <set name="planner.late_contact" value="true"/>
</graph>
