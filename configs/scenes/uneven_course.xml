<!-- The paper's "uneven terrain with multiple obstacles consecutively" for configs/graphs/walk_uneven.xml:
     10 boxes of 1-5 cm tilted up to 15 degrees about x and y, under both feet, three spanning two
     footprints (a left and the next right). Made by
     tools/uneven_course.py --seed 10 --steps 16 --stride 0.35 --boxes 10 --min-height 0.01 --max-height 0.05 --max-tilt 15.0 --span 0.3 (of seeds 1-12 of these
     options, one of the six that walk_impedance walks in both backends and one of the three with three
     spanning boxes; the QP-only baseline falls on all twelve; README "Uneven terrain"). -->
<scene>
  <box name="box0_step5" x="2.1" y="-0.09" height="0.02" size_x="0.26" size_y="0.2" tilt_x_deg="13.58" tilt_y_deg="14.9"/>
  <box name="box1_step6_7" x="2.625" y="0.0" height="0.0444" size_x="0.61" size_y="0.4" tilt_x_deg="3.1" tilt_y_deg="-3.55"/>
  <box name="box2_step9_10" x="3.675" y="0.0" height="0.037" size_x="0.61" size_y="0.4" tilt_x_deg="-1.3" tilt_y_deg="5.58"/>
  <box name="box3_step2" x="1.05" y="0.09" height="0.0153" size_x="0.26" size_y="0.2" tilt_x_deg="8.04" tilt_y_deg="14.47"/>
  <box name="box4_step3" x="1.4" y="-0.09" height="0.0345" size_x="0.26" size_y="0.2" tilt_x_deg="-13.67" tilt_y_deg="-14.88"/>
  <box name="box5_step11_12" x="4.375" y="0.0" height="0.0476" size_x="0.61" size_y="0.4" tilt_x_deg="-5.91" tilt_y_deg="-4.02"/>
  <box name="box6_step13" x="4.9" y="-0.09" height="0.0226" size_x="0.26" size_y="0.2" tilt_x_deg="1.47" tilt_y_deg="-1.92"/>
  <box name="box7_step4" x="1.75" y="0.09" height="0.0334" size_x="0.26" size_y="0.2" tilt_x_deg="10.32" tilt_y_deg="-10.31"/>
  <box name="box8_step8" x="3.15" y="0.09" height="0.0265" size_x="0.26" size_y="0.2" tilt_x_deg="-13.89" tilt_y_deg="-0.1"/>
  <box name="box9_step1" x="0.7" y="-0.09" height="0.0363" size_x="0.26" size_y="0.2" tilt_x_deg="1.0" tilt_y_deg="10.65"/>
</scene>
