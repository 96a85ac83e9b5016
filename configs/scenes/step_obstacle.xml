<!-- One box in the middle of the right foot's path (y = -0.09): with the default plan one right
     step lands on it and the next right step steps down from it. height is its top above the
     ground; tilt_x_deg / tilt_y_deg tilt it about the world x / y axis (override all with
     sim.scene.obstacle.ATTRIBUTE). -->
<scene>
  <box name="obstacle" x="0.70" y="-0.09" height="0.04" size_x="0.30" size_y="0.24"
       tilt_x_deg="0" tilt_y_deg="0"/>
</scene>
