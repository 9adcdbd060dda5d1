<!--
  Swimmer for CLRVis: a three-link snake in a viscous fluid.
  Geometry, density, viscosity, joints, actuators and timestep (0.01, RK4) follow the published
  Gym Swimmer-v3 model; frame skip 4 lives in actors/env_spec.cc. The links never collide
  (Gym's collision="predefined" with no pairs). The "label" camera follows the centre of mass
  from straight above, so the curl of the body, which the reward depends on, is in view.
-->
<mujoco model="swimmer">
  <compiler angle="degree" inertiafromgeom="true"/>
  <option density="4000" integrator="RK4" timestep="0.01" viscosity="0.1"/>
  <default>
    <geom contype="0" conaffinity="0" condim="1" rgba="0.8 0.6 0.4 1"/>
    <joint armature="0.1"/>
  </default>
  <visual>
    <quality offsamples="0" shadowsize="0"/>
    <headlight ambient="0.4 0.4 0.4" diffuse="0.6 0.6 0.6"/>
  </visual>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.85 0.9 0.85" rgb2="0.7 0.78 0.7"
             width="64" height="64"/>
    <material name="floor" texture="grid" texrepeat="20 20"/>
  </asset>
  <worldbody>
    <!-- size[2] is only the render grid spacing: Gym's 0.1 draws 640k quads, 40 draws 4 -->
    <geom name="floor" type="plane" pos="0 0 -0.1" size="40 40 40" material="floor"/>
    <body name="torso" pos="0 0 0">
      <camera name="label" mode="trackcom" pos="0 0 4.5" xyaxes="1 0 0 0 1 0"/>
      <geom type="capsule" fromto="1.5 0 0 0.5 0 0" size="0.1" density="1000" rgba="0.85 0.35 0.3 1"/>
      <joint name="slider1" type="slide" axis="1 0 0" pos="0 0 0"/>
      <joint name="slider2" type="slide" axis="0 1 0" pos="0 0 0"/>
      <joint name="free_body_rot" type="hinge" axis="0 0 1" pos="0 0 0"/>
      <body name="mid" pos="0.5 0 0">
        <geom type="capsule" fromto="0 0 0 -1 0 0" size="0.1" density="1000"/>
        <joint name="motor1_rot" type="hinge" axis="0 0 1" pos="0 0 0" limited="true" range="-100 100"/>
        <body name="back" pos="-1 0 0">
          <geom type="capsule" fromto="0 0 0 -1 0 0" size="0.1" density="1000" rgba="0.3 0.45 0.8 1"/>
          <joint name="motor2_rot" type="hinge" axis="0 0 1" pos="0 0 0" limited="true" range="-100 100"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor joint="motor1_rot" ctrllimited="true" ctrlrange="-1 1" gear="150.0"/>
    <motor joint="motor2_rot" ctrllimited="true" ctrlrange="-1 1" gear="150.0"/>
  </actuator>
</mujoco>
