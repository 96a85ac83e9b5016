# Simulator backends (mujoco/, bullet/): each a plugin implementing the simulator component.
