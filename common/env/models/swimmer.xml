<!-- lcerl Swimmer: three capsule links in a viscous fluid (no contacts at all) for Swimmer-v4.
     Written for lcerl to the physical figures of Gymnasium's v4 swimmer; checked with `lcerl-env check-model`
     (docs/envs.md). The fluid (density 4000, viscosity 0.1) is what produces thrust. -->
<mujoco model="lcerl_swimmer">
  <compiler angle="degree" coordinate="local" inertiafromgeom="true"/>
  <option timestep="0.01" integrator="RK4" density="4000" viscosity="0.1"/>

  <default>
    <joint armature="0.1"/>
    <!-- contype/conaffinity 0 everywhere, the floor included: the swimmer never collides. -->
    <geom contype="0" conaffinity="0" condim="1"/>
    <motor ctrllimited="true" ctrlrange="-1 1" gear="150"/>
    <default class="link">
      <geom type="capsule" size="0.1" density="1000"/>
    </default>
    <default class="rotor">
      <joint type="hinge" axis="0 0 1" limited="true" range="-100 100"/>
    </default>
  </default>

  <worldbody>
    <light directional="true" pos="0 0 1.3" dir="0 0 -1.3" diffuse="1 1 1" specular=".1 .1 .1"/>
    <geom name="floor" type="plane" pos="0 0 -0.1" size="40 40 0.1" condim="3"/>
    <body name="torso">
      <geom class="link" fromto="1.5 0 0 0.5 0 0"/>
      <!-- Planar root: two slides and a free rotation about z. -->
      <joint name="slider1" type="slide" axis="1 0 0"/>
      <joint name="slider2" type="slide" axis="0 1 0"/>
      <joint name="free_body_rot" type="hinge" axis="0 0 1"/>
      <body name="mid" pos="0.5 0 0">
        <geom class="link" fromto="0 0 0 -1 0 0"/>
        <joint name="motor1_rot" class="rotor"/>
        <body name="back" pos="-1 0 0">
          <geom class="link" fromto="0 0 0 -1 0 0"/>
          <joint name="motor2_rot" class="rotor"/>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="motor1" joint="motor1_rot"/>
    <motor name="motor2" joint="motor2_rot"/>
  </actuator>
</mujoco>
