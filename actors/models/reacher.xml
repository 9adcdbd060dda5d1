<!--
  Reacher for CLRVis: a two-link planar arm reaching for a target dot.
  Geometry, joints, actuators, timestep (0.01, RK4) follow the published Gym Reacher-v2 model;
  frame skip 2 lives in actors/env_spec.cc. The target is placed at a fixed point in the bottom
  left of the "label" camera's view (see env_spec.cc) instead of a random one, as the paper's
  task. The "label" camera looks straight down on the arena: image right is world +x, image
  up is world +y.
-->
<mujoco model="reacher">
  <compiler angle="radian" inertiafromgeom="true"/>
  <default>
    <joint armature="1" damping="1" limited="true"/>
    <geom contype="0" conaffinity="0" friction="1 0.1 0.1" rgba="0.7 0.7 0 1"/>
  </default>
  <option gravity="0 0 -9.81" integrator="RK4" timestep="0.01"/>
  <visual>
    <quality offsamples="0" shadowsize="0"/>
    <headlight ambient="0.5 0.5 0.5" diffuse="0.5 0.5 0.5"/>
  </visual>
  <worldbody>
    <camera name="label" pos="0 0 0.8" xyaxes="1 0 0 0 1 0" fovy="45"/>
    <!-- arena -->
    <geom name="ground" type="plane" pos="0 0 0" size="1 1 10" rgba="0.9 0.9 0.9 1"/>
    <geom name="sideS" type="capsule" fromto="-.3 -.3 .01 .3 -.3 .01" size=".02" rgba="0.9 0.4 0.6 1"/>
    <geom name="sideE" type="capsule" fromto=" .3 -.3 .01 .3  .3 .01" size=".02" rgba="0.9 0.4 0.6 1"/>
    <geom name="sideN" type="capsule" fromto="-.3  .3 .01 .3  .3 .01" size=".02" rgba="0.9 0.4 0.6 1"/>
    <geom name="sideW" type="capsule" fromto="-.3 -.3 .01 -.3 .3 .01" size=".02" rgba="0.9 0.4 0.6 1"/>
    <!-- arm -->
    <geom name="root" type="cylinder" fromto="0 0 0 0 0 0.02" size=".011" rgba="0.9 0.4 0.6 1"/>
    <body name="body0" pos="0 0 .01">
      <geom name="link0" type="capsule" fromto="0 0 0 0.1 0 0" size=".01" rgba="0.0 0.4 0.6 1"/>
      <joint name="joint0" type="hinge" axis="0 0 1" pos="0 0 0" limited="false"/>
      <body name="body1" pos="0.1 0 0">
        <joint name="joint1" type="hinge" axis="0 0 1" pos="0 0 0" range="-3.0 3.0"/>
        <geom name="link1" type="capsule" fromto="0 0 0 0.1 0 0" size=".01" rgba="0.0 0.4 0.6 1"/>
        <body name="fingertip" pos="0.11 0 0">
          <geom name="fingertip" type="sphere" pos="0 0 0" size=".01" rgba="0.0 0.8 0.6 1"/>
        </body>
      </body>
    </body>
    <!-- target: its slide joints hold its world x, y -->
    <body name="target" pos="0 0 .01">
      <joint name="target_x" type="slide" axis="1 0 0" pos="0 0 0" range="-.27 .27"
             armature="0" damping="0" stiffness="0"/>
      <joint name="target_y" type="slide" axis="0 1 0" pos="0 0 0" range="-.27 .27"
             armature="0" damping="0" stiffness="0"/>
      <geom name="target" type="sphere" pos="0 0 0" size=".009" rgba="0.9 0.2 0.2 1"/>
    </body>
  </worldbody>
  <actuator>
    <motor joint="joint0" ctrllimited="true" ctrlrange="-1.0 1.0" gear="200.0"/>
    <motor joint="joint1" ctrllimited="true" ctrlrange="-1.0 1.0" gear="200.0"/>
  </actuator>
</mujoco>
