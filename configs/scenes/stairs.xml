<!-- Stairs along x: 4 steps up of 12 cm rise and 0.30 m tread (the first riser at x = 0.25), a
     0.60 m landing at 48 cm, 4 steps down of the same size, ground again from x = 2.95. 1 m wide.
     Each box is a tread's top (boxes reach 0.3 m below their top). The matching plan is
     configs/footsteps/stairs.xml. -->
<scene>
  <box name="up1" x="0.40" y="0" height="0.12" size_x="0.30" size_y="1.0"/>
  <box name="up2" x="0.70" y="0" height="0.24" size_x="0.30" size_y="1.0"/>
  <box name="up3" x="1.00" y="0" height="0.36" size_x="0.30" size_y="1.0"/>
  <box name="up4" x="1.30" y="0" height="0.48" size_x="0.30" size_y="1.0"/>
  <box name="landing" x="1.75" y="0" height="0.48" size_x="0.60" size_y="1.0"/>
  <box name="down1" x="2.20" y="0" height="0.36" size_x="0.30" size_y="1.0"/>
  <box name="down2" x="2.50" y="0" height="0.24" size_x="0.30" size_y="1.0"/>
  <box name="down3" x="2.80" y="0" height="0.12" size_x="0.30" size_y="1.0"/>
</scene>
