<!-- Walking by velocity commands: walk_impedance.xml (the paper's controller) with the planner
     making its footsteps online from a command timeline (commands.file, configs/commands/tour.xml
     by default); a walk after a stop starts again from standing; the run ends after the
     timeline's last stop, once the feet have closed and the robot
     has stood for planner.settle_time. -->
<graph>
  <include file="walk_impedance.xml"/>
  <component name="commands" type="CommandTimeline"/>
  <connect from="commands.command" to="planner.walk_command"/>
</graph>
