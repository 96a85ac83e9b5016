<!-- A kerb across the left foot's path (y = 0.09), unknown to the controller: 4 cm deep (x), 8 cm
     high by default, its near face at x = 0.54. The left foot's second swing (from x = 0.38 to 1.08)
     rises into that face with its toe at about a fifth of the swing, 4 cm up: the trip the
     compensator's trip reflex lifts the foot over (impedance.trip_lift). Override the height with
     sim.scene.obstacle.height. -->
<scene>
  <box name="obstacle" x="0.56" y="0.09" height="0.08" size_x="0.04" size_y="0.20"/>
</scene>
