<!-- lcerl Hopper: a planar one-legged hopper (torso, thigh, leg, foot) for Hopper-v4.
     Written for lcerl to the physical figures of Gymnasium's v4 hopper (same bodies, geoms, joints, motors,
     options); checked with `lcerl-env check-model` (docs/envs.md). Lengths in m, angles in degrees. -->
<mujoco model="lcerl_hopper">
  <compiler angle="degree" inertiafromgeom="true"/>
  <option timestep="0.002" integrator="RK4"/>

  <default>
    <joint limited="true" armature="1" damping="1"/>
    <geom contype="1" conaffinity="1" condim="1" margin="0.001" solref=".02 1" solimp=".8 .8 .01"/>
    <motor ctrllimited="true" ctrlrange="-1 1" gear="200"/>
    <!-- The three planar root degrees of freedom: unlimited and passive. -->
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
    <geom name="floor" type="plane" size="20 20 .125" condim="3"/>
    <body name="torso" pos="0 0 1.25">
      <!-- Root joints sit at ground level so that rootz measures height (ref makes qpos0 = 1.25). -->
      <joint name="rootx" class="root" type="slide" axis="1 0 0" pos="0 0 -1.25"/>
      <joint name="rootz" class="root" type="slide" axis="0 0 1" pos="0 0 -1.25" ref="1.25"/>
      <joint name="rooty" class="root" type="hinge" axis="0 1 0"/>
      <geom name="torso_geom" class="limb" size="0.05 0.2"/>
      <body name="thigh" pos="0 0 -0.2" childclass="limb">
        <joint name="thigh_joint" range="-150 0"/>
        <geom name="thigh_geom" pos="0 0 -0.225" size="0.05 0.225"/>
        <body name="leg" pos="0 0 -0.7">
          <joint name="leg_joint" pos="0 0 0.25" range="-150 0"/>
          <geom name="leg_geom" size="0.04 0.25"/>
          <body name="foot" pos="0.13 0 -0.35">
            <joint name="foot_joint" pos="-0.13 0 0.1" range="-45 45"/>
            <!-- Lying along x: the capsule's axis turned -90 degrees about y; a grippier sole. -->
            <geom name="foot_geom" pos="-0.065 0 0.1" quat="0.7071067811865476 0 -0.7071067811865475 0"
                  size="0.06 0.195" friction="2.0"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="thigh" joint="thigh_joint"/>
    <motor name="leg" joint="leg_joint"/>
    <motor name="foot" joint="foot_joint"/>
  </actuator>
</mujoco>
