<!--
  humanoid28: the paper's robot. 57 kg = body 20 kg (pelvis 8, trunk-yaw link 1, torso 11)
  + head 5 kg + 2 legs x 10 kg + 2 arms x 6 kg. 28 DoF: floating base + 22 torque-controlled
  joints (per leg hip yaw/roll/pitch, knee, ankle pitch/roll; trunk yaw/pitch; per arm shoulder
  pitch/roll/yaw, elbow). Inertias follow from the geoms' shapes and masses.

  Conventions the framework relies on (checked when the file is loaded):
    - bodies left_foot / right_foot, welded below the ankle-roll links; the 6-axis F/T sensor sits
      at their sites left_ft / right_ft (force + torque sensors named left_ft_force, ...);
    - each foot has 4 sphere geoms at the sole corners (the contact points, classes "sole"), and
      a sole plate between them (class "sole_plate", not a contact point of the controller's);
    - keyframe "stand": bent knees, soles on the ground.
  x forward, y left, z up. Hinge angles: hip/knee/ankle pitch positive = foot moves backward.
-->
<mujoco model="humanoid28">
  <compiler angle="radian" inertiafromgeom="true" autolimits="true"/>
  <option timestep="0.0005" gravity="0 0 -9.81" integrator="Euler" cone="elliptic" impratio="10"/>
  <!-- The contacts' friction dimensions settle with their own time constant (the MuJoCo backend
       applies it, sim_backends/mujoco/friction_reference.hpp; MuJoCo 2.2.2 has one solref per
       contact): TIMECONST s, DAMPRATIO. Half the soles' 12.5 ms: the normal stays soft (a low
       impact peak), the tangential give of a heel meeting a box at ~1 m/s is halved. -->
  <!-- The Bullet backend's contact on the robot (MuJoCo ignores it): per contact point the spring
       and damper that give an eighth of the robot's mass this time constant, critically damped
       (sim_backends/bullet/contact_spring.hpp). 7.5 ms: at 5 ms a heel meeting a box struck with
       several times the force the QP planned and rebounded; 6.25-8.75 ms all land softly. -->
  <custom>
    <numeric name="solreffriction" data="0.00625 1"/>
    <numeric name="bullet_contact" data="0.0075 1"/>
  </custom>

  <default>
    <joint type="hinge" damping="1.0" armature="0.2" limited="true"/>
    <!-- Robot geoms collide with the world (contype 1 of world & conaffinity 2 ...) but not with
         each other: robot contype=2 conaffinity=1, world contype=1 conaffinity=2. -->
    <geom contype="2" conaffinity="1" condim="3" friction="1.0 0.005 0.0001" rgba="0.7 0.7 0.75 1"/>
    <motor ctrllimited="true"/>
    <default class="arm">
      <joint damping="0.5" armature="0.02"/>
    </default>
    <default class="ankle">
      <joint damping="1.0" armature="0.1"/>
    </default>
    <!-- Sole corners: small spheres whose bottoms are the sole plane. solref: 12.5 ms time
         constant (25 x the 0.5 ms step, well above MuJoCo's 2 x dt stability floor), critically
         damped: a non-bouncing contact whose force settles within ~10 ms, so the F/T readings are
         clean; solimp keeps the default impedance ramp over 1 mm. The world's geoms have solmix 0
         (sim_backends/mujoco), so this is the time constant of every sole contact. It trades
         impact peak for tangential give: the heel meeting a box at ~1 m/s forward creeps
         tau * v before it stops (README, "The paper's table"). -->
    <default class="sole">
      <geom type="sphere" size="0.01" density="0" solref="0.0125 1" solimp="0.9 0.95 0.001"
            rgba="0.2 0.2 0.2 1"/>
    </default>
    <!-- Sole plate: the rigid sole between the corner spheres, its bottom 6 mm above theirs. On
         any plane only the spheres touch (0.4 mm deep at the robot's weight in MuJoCo, 1.0-1.4 in
         Bullet, whose contact-breaking distance is ~3 mm); its corners lie inside the spheres, so
         a foot rolled onto an edge of its sole still rests on two spheres. It touches only what a
         plane cannot be: a box edge or corner under the sole, which would otherwise pass between
         the spheres and let the sole sink through it (README "The robot and its dynamics"). -->
    <default class="sole_plate">
      <geom type="box" pos="0.03 0 -0.039" size="0.10 0.05 0.005" density="0" solref="0.0125 1"
            solimp="0.9 0.95 0.001" rgba="0.2 0.2 0.2 1"/>
    </default>
    <default class="visual_mass">
      <geom contype="0" conaffinity="0"/>
    </default>
  </default>

  <worldbody>
    <body name="pelvis" pos="0 0 0.8576">
      <freejoint name="base"/>
      <geom name="pelvis" type="box" size="0.06 0.12 0.06" mass="8"/>

      <!-- Trunk: yaw then pitch; the head is fixed to the torso. -->
      <body name="trunk_yaw_link" pos="0 0 0.08">
        <joint name="trunk_yaw" axis="0 0 1" range="-0.8 0.8" armature="0.1"/>
        <geom type="cylinder" size="0.05 0.025" mass="1"/>
        <body name="torso" pos="0 0 0.05">
          <joint name="trunk_pitch" axis="0 1 0" range="-0.5 0.8" armature="0.1"/>
          <geom name="torso" type="box" pos="0 0 0.17" size="0.07 0.15 0.19" mass="11"/>
          <geom name="head" type="sphere" pos="0 0 0.5" size="0.1" mass="5"/>
          <site name="torso_imu" pos="0 0 0.2"/>

          <body name="left_shoulder_pitch_link" pos="0 0.19 0.32">
            <joint name="left_shoulder_pitch" class="arm" axis="0 1 0" range="-2.5 1.5"/>
            <geom type="sphere" size="0.04" mass="0.5"/>
            <body name="left_shoulder_roll_link">
              <joint name="left_shoulder_roll" class="arm" axis="1 0 0" range="-0.3 2.0"/>
              <geom type="sphere" size="0.035" mass="0.5" class="visual_mass"/>
              <body name="left_upper_arm">
                <joint name="left_shoulder_yaw" class="arm" axis="0 0 1" range="-1.5 1.5"/>
                <geom type="capsule" fromto="0 0 -0.02 0 0 -0.26" size="0.04" mass="2.5"/>
                <body name="left_forearm" pos="0 0 -0.28">
                  <joint name="left_elbow" class="arm" axis="0 1 0" range="-2.4 0"/>
                  <geom type="capsule" fromto="0 0 -0.02 0 0 -0.26" size="0.035" mass="2.5"/>
                </body>
              </body>
            </body>
          </body>

          <body name="right_shoulder_pitch_link" pos="0 -0.19 0.32">
            <joint name="right_shoulder_pitch" class="arm" axis="0 1 0" range="-2.5 1.5"/>
            <geom type="sphere" size="0.04" mass="0.5"/>
            <body name="right_shoulder_roll_link">
              <joint name="right_shoulder_roll" class="arm" axis="1 0 0" range="-2.0 0.3"/>
              <geom type="sphere" size="0.035" mass="0.5" class="visual_mass"/>
              <body name="right_upper_arm">
                <joint name="right_shoulder_yaw" class="arm" axis="0 0 1" range="-1.5 1.5"/>
                <geom type="capsule" fromto="0 0 -0.02 0 0 -0.26" size="0.04" mass="2.5"/>
                <body name="right_forearm" pos="0 0 -0.28">
                  <joint name="right_elbow" class="arm" axis="0 1 0" range="-2.4 0"/>
                  <geom type="capsule" fromto="0 0 -0.02 0 0 -0.26" size="0.035" mass="2.5"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>

      <!-- Legs: hip 0.09 m to the side and 0.08 m below the pelvis origin; thigh 0.36 m,
           shank 0.36 m, ankle to sole 0.08 m. -->
      <body name="left_hip_yaw_link" pos="0 0.09 -0.08">
        <joint name="left_hip_yaw" axis="0 0 1" range="-0.8 0.8"/>
        <geom type="sphere" size="0.04" mass="0.5" class="visual_mass"/>
        <body name="left_hip_roll_link">
          <joint name="left_hip_roll" axis="1 0 0" range="-0.5 0.6"/>
          <geom type="sphere" size="0.04" mass="0.5" class="visual_mass"/>
          <body name="left_thigh">
            <joint name="left_hip_pitch" axis="0 1 0" range="-2.0 0.8"/>
            <geom type="capsule" fromto="0 0 -0.05 0 0 -0.31" size="0.055" mass="4.5"/>
            <body name="left_shank" pos="0 0 -0.36">
              <joint name="left_knee" axis="0 1 0" range="0 2.4"/>
              <geom type="capsule" fromto="0 0 -0.05 0 0 -0.31" size="0.045" mass="3.0"/>
              <body name="left_ankle_pitch_link" pos="0 0 -0.36">
                <joint name="left_ankle_pitch" class="ankle" axis="0 1 0" range="-1.0 0.8"/>
                <geom type="sphere" size="0.03" mass="0.3" class="visual_mass"/>
                <body name="left_ankle_roll_link">
                  <joint name="left_ankle_roll" class="ankle" axis="1 0 0" range="-0.6 0.6"/>
                  <geom type="sphere" size="0.025" mass="0.3" class="visual_mass"/>
                  <!-- F/T sensor between ankle and foot: the foot is welded below it. -->
                  <body name="left_foot" pos="0 0 -0.03">
                    <site name="left_ft"/>
                    <geom name="left_foot" type="box" pos="0.03 0 -0.03" size="0.11 0.06 0.02" mass="0.9" class="visual_mass"/>
                    <geom name="left_sole_fl" class="sole" pos="0.13 0.05 -0.04"/>
                    <geom name="left_sole_fr" class="sole" pos="0.13 -0.05 -0.04"/>
                    <geom name="left_sole_bl" class="sole" pos="-0.07 0.05 -0.04"/>
                    <geom name="left_sole_br" class="sole" pos="-0.07 -0.05 -0.04"/>
                    <geom name="left_sole_plate" class="sole_plate"/>
                    <site name="left_sole" pos="0.03 0 -0.05"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>

      <body name="right_hip_yaw_link" pos="0 -0.09 -0.08">
        <joint name="right_hip_yaw" axis="0 0 1" range="-0.8 0.8"/>
        <geom type="sphere" size="0.04" mass="0.5" class="visual_mass"/>
        <body name="right_hip_roll_link">
          <joint name="right_hip_roll" axis="1 0 0" range="-0.6 0.5"/>
          <geom type="sphere" size="0.04" mass="0.5" class="visual_mass"/>
          <body name="right_thigh">
            <joint name="right_hip_pitch" axis="0 1 0" range="-2.0 0.8"/>
            <geom type="capsule" fromto="0 0 -0.05 0 0 -0.31" size="0.055" mass="4.5"/>
            <body name="right_shank" pos="0 0 -0.36">
              <joint name="right_knee" axis="0 1 0" range="0 2.4"/>
              <geom type="capsule" fromto="0 0 -0.05 0 0 -0.31" size="0.045" mass="3.0"/>
              <body name="right_ankle_pitch_link" pos="0 0 -0.36">
                <joint name="right_ankle_pitch" class="ankle" axis="0 1 0" range="-1.0 0.8"/>
                <geom type="sphere" size="0.03" mass="0.3" class="visual_mass"/>
                <body name="right_ankle_roll_link">
                  <joint name="right_ankle_roll" class="ankle" axis="1 0 0" range="-0.6 0.6"/>
                  <geom type="sphere" size="0.025" mass="0.3" class="visual_mass"/>
                  <body name="right_foot" pos="0 0 -0.03">
                    <site name="right_ft"/>
                    <geom name="right_foot" type="box" pos="0.03 0 -0.03" size="0.11 0.06 0.02" mass="0.9" class="visual_mass"/>
                    <geom name="right_sole_fl" class="sole" pos="0.13 0.05 -0.04"/>
                    <geom name="right_sole_fr" class="sole" pos="0.13 -0.05 -0.04"/>
                    <geom name="right_sole_bl" class="sole" pos="-0.07 0.05 -0.04"/>
                    <geom name="right_sole_br" class="sole" pos="-0.07 -0.05 -0.04"/>
                    <geom name="right_sole_plate" class="sole_plate"/>
                    <site name="right_sole" pos="0.03 0 -0.05"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <!-- Torque limits of an electric humanoid: hips and knees 300 N m, ankles 150, trunk 200,
         arms 60. -->
    <motor name="left_hip_yaw" joint="left_hip_yaw" ctrlrange="-300 300"/>
    <motor name="left_hip_roll" joint="left_hip_roll" ctrlrange="-300 300"/>
    <motor name="left_hip_pitch" joint="left_hip_pitch" ctrlrange="-300 300"/>
    <motor name="left_knee" joint="left_knee" ctrlrange="-300 300"/>
    <motor name="left_ankle_pitch" joint="left_ankle_pitch" ctrlrange="-150 150"/>
    <motor name="left_ankle_roll" joint="left_ankle_roll" ctrlrange="-150 150"/>
    <motor name="right_hip_yaw" joint="right_hip_yaw" ctrlrange="-300 300"/>
    <motor name="right_hip_roll" joint="right_hip_roll" ctrlrange="-300 300"/>
    <motor name="right_hip_pitch" joint="right_hip_pitch" ctrlrange="-300 300"/>
    <motor name="right_knee" joint="right_knee" ctrlrange="-300 300"/>
    <motor name="right_ankle_pitch" joint="right_ankle_pitch" ctrlrange="-150 150"/>
    <motor name="right_ankle_roll" joint="right_ankle_roll" ctrlrange="-150 150"/>
    <motor name="trunk_yaw" joint="trunk_yaw" ctrlrange="-200 200"/>
    <motor name="trunk_pitch" joint="trunk_pitch" ctrlrange="-200 200"/>
    <motor name="left_shoulder_pitch" joint="left_shoulder_pitch" ctrlrange="-60 60"/>
    <motor name="left_shoulder_roll" joint="left_shoulder_roll" ctrlrange="-60 60"/>
    <motor name="left_shoulder_yaw" joint="left_shoulder_yaw" ctrlrange="-60 60"/>
    <motor name="left_elbow" joint="left_elbow" ctrlrange="-60 60"/>
    <motor name="right_shoulder_pitch" joint="right_shoulder_pitch" ctrlrange="-60 60"/>
    <motor name="right_shoulder_roll" joint="right_shoulder_roll" ctrlrange="-60 60"/>
    <motor name="right_shoulder_yaw" joint="right_shoulder_yaw" ctrlrange="-60 60"/>
    <motor name="right_elbow" joint="right_elbow" ctrlrange="-60 60"/>
  </actuator>

  <sensor>
    <force name="left_ft_force" site="left_ft"/>
    <torque name="left_ft_torque" site="left_ft"/>
    <force name="right_ft_force" site="right_ft"/>
    <torque name="right_ft_torque" site="right_ft"/>
  </sensor>

  <keyframe>
    <!-- Bent knees (0.5 rad), hips and ankles pitched -0.25 rad so the soles are flat, arms
         slightly abducted and bent. qpos: base xyz, base quat wxyz, then the joints in tree order
         (trunk yaw, trunk pitch, left arm 4, right arm 4, left leg 6, right leg 6). -->
    <key name="stand" qpos="0 0 0.8576 1 0 0 0
                            0 0
                            0.1 0.15 0 -0.3
                            0.1 -0.15 0 -0.3
                            0 0 -0.25 0.5 -0.25 0
                            0 0 -0.25 0.5 -0.25 0"/>
  </keyframe>
</mujoco>
