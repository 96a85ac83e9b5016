<!-- A unit step through the template's Scaler. -->
<graph rate="1000" duration="0.2">
  <component name="step" type="SignalSource">
    <param name="waveform" value="step"/>
    <param name="start" value="0.1"/>
  </component>
  <component name="scaler" type="Scaler"/>
  <connect from="step.out" to="scaler.in"/>
</graph>
