<!-- humanoid28 on a ground plane, for the MuJoCo step benchmark (the simulator component builds
     the same world from configs/scenes/flat.xml). -->
<mujoco model="humanoid28_flat">
  <include file="../configs/robots/humanoid28.xml"/>
  <worldbody>
    <geom name="ground" type="plane" size="0 0 1" contype="1" conaffinity="2" condim="3"/>
  </worldbody>
</mujoco>
