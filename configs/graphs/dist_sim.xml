<!-- The simulator half of walk_impedance.xml over Fast DDS (start dist_controller.xml too, in any
     order). Lockstep: tick k publishes state k and waits for the controller's command for step k,
     which the simulator applies over the next tick, exactly as in-process. Shared settings:
     dds.domain, dds.transport (shm | udp), dds.timeout_ms; the run ends when the controller's plan
     is done, and this process writes the summary, the controller's keys included. -->
<graph rate="1000">
  <component name="sim" type="Simulator"/>
  <component name="dds" type="DdsSimLink"/>
  <connect from="sim.state" to="dds.state"/>
  <connect from="dds.command" to="sim.command" delay="1"/>
</graph>
