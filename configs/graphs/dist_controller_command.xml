<!-- dist_controller.xml walking by velocity commands sent over DDS (PREFIX/walk_command), e.g.
     build/bin/wbc_walkctl --vx 0.2 --yaw-rate 0.3 --domain N, then --stop: the robot stands until
     the first command to walk and the run ends after the stop, once the feet have closed and it
     has stood for planner.settle_time. Start dist_sim.xml with it, in any order. -->
<graph>
  <include file="dist_controller.xml"/>
  <connect from="dds.walk_command" to="planner.walk_command"/>
</graph>
