<!-- lcerl Walker2d: a planar biped (torso and two legs of thigh, leg, foot) for Walker2d-v4.
     Written for lcerl to the physical figures of Gymnasium's v4 walker2d; checked with `lcerl-env check-model`
     (docs/envs.md). Lengths in m, angles in degrees, densities in kg/m^3. -->
<mujoco model="lcerl_walker2d">
  <compiler angle="degree" inertiafromgeom="true"/>
  <option timestep="0.002" integrator="RK4"/>

  <default>
    <joint limited="true" armature="0.01" damping=".1"/>
    <geom contype="1" conaffinity="0" condim="3" density="1000" friction=".7 .1 .1"/>
    <motor ctrllimited="true" ctrlrange="-1 1" gear="100"/>
    <default class="root">
      <joint limited="false" armature="0" damping="0" stiffness="0"/>
    </default>
    <default class="limb">
      <joint type="hinge" axis="0 -1 0"/>
      <geom type="capsule" friction="0.9"/>
    </default>
  </default>

  <worldbody>
    <light directional="true" pos="0 0 1.3" dir="0 0 -1.3" diffuse="1 1 1" specular=".1 .1 .1"/>
    <geom name="floor" type="plane" size="40 40 40" conaffinity="1"/>
    <body name="torso" pos="0 0 1.25">
      <joint name="rootx" class="root" type="slide" axis="1 0 0" pos="0 0 -1.25"/>
      <joint name="rootz" class="root" type="slide" axis="0 0 1" pos="0 0 -1.25" ref="1.25"/>
      <joint name="rooty" class="root" type="hinge" axis="0 1 0"/>
      <geom name="torso_geom" class="limb" size="0.05 0.2"/>
      <!-- Right leg. -->
      <body name="thigh" pos="0 0 -0.2" childclass="limb">
        <joint name="thigh_joint" range="-150 0"/>
        <geom name="thigh_geom" pos="0 0 -0.225" size="0.05 0.225"/>
        <body name="leg" pos="0 0 -0.7">
          <joint name="leg_joint" pos="0 0 0.25" range="-150 0"/>
          <geom name="leg_geom" size="0.04 0.25"/>
          <body name="foot" pos="0.2 0 -0.35">
            <joint name="foot_joint" pos="-0.2 0 0.1" range="-45 45"/>
            <geom name="foot_geom" pos="-0.1 0 0.1" quat="0.7071067811865476 0 -0.7071067811865475 0"
                  size="0.06 0.1"/>
          </body>
        </body>
      </body>
      <!-- Left leg: the same figure, but its foot grips harder (friction 1.9), as in v4. -->
      <body name="thigh_left" pos="0 0 -0.2" childclass="limb">
        <joint name="thigh_left_joint" range="-150 0"/>
        <geom name="thigh_left_geom" pos="0 0 -0.225" size="0.05 0.225"/>
        <body name="leg_left" pos="0 0 -0.7">
          <joint name="leg_left_joint" pos="0 0 0.25" range="-150 0"/>
          <geom name="leg_left_geom" size="0.04 0.25"/>
          <body name="foot_left" pos="0.2 0 -0.35">
            <joint name="foot_left_joint" pos="-0.2 0 0.1" range="-45 45"/>
            <geom name="foot_left_geom" pos="-0.1 0 0.1" quat="0.7071067811865476 0 -0.7071067811865475 0"
                  size="0.06 0.1" friction="1.9"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="thigh" joint="thigh_joint"/>
    <motor name="leg" joint="leg_joint"/>
    <motor name="foot" joint="foot_joint"/>
    <motor name="thigh_left" joint="thigh_left_joint"/>
    <motor name="leg_left" joint="leg_left_joint"/>
    <motor name="foot_left" joint="foot_left_joint"/>
  </actuator>
</mujoco>
