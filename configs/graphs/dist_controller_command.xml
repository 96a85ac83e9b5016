<!-- dist_controller.xml walking by velocity commands sent over DDS (PREFIX/walk_command), e.g.
     build/bin/wbc_walkctl --vx 0.2 --yaw-rate 0.3 --domain N; --stop closes the feet and stands
     (a later command walks again), --end stops and the run ends once the robot has stood for
     planner.settle_time. The robot stands until the first command to walk. Start dist_sim.xml
     with it, in any order. -->
<graph>
  <include file="dist_controller.xml"/>
  <connect from="dds.walk_command" to="planner.walk_command"/>
</graph>
