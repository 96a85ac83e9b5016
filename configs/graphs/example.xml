<!-- The framework's smallest end-to-end example: a 2 Hz sine through a low-pass filter whose
     output is fed back with a one-tick delay. Run:
       build/bin/wbc_host configs/graphs/example.xml --log /tmp/example_log --summary /tmp/s.json -->
<graph rate="1000" duration="2.0">
  <component name="source" type="SignalSource">
    <param name="waveform" value="sine"/>
    <param name="frequency" value="2.0"/>
    <param name="channels" value="2"/>
    <param name="phase_step" value="1.5707963267948966"/>
  </component>
  <component name="filter" type="GainFilter" rate="500">
    <param name="cutoff" value="5.0"/>
    <param name="gain" value="2.0"/>
  </component>
  <component name="loop" type="GainFilter">
    <param name="gain" value="0.5"/>
  </component>
  <connect from="source.out" to="filter.in"/>
  <connect from="filter.out" to="loop.in"/>
  <connect from="loop.out" to="filter.feedback" delay="1"/>
</graph>
