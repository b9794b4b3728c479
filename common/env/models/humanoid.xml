<!-- lcerl Humanoid: a 3-D biped on a free joint (torso, abdomen in two bodies, legs, arms) for Humanoid-v4.
     Written for lcerl to the physical figures of Gymnasium's v4 humanoid; checked with `lcerl-env check-model`
     (docs/envs.md). Angles in degrees. PGS with 50 iterations, RK4 at 3 ms, as v4. -->
<mujoco model="lcerl_humanoid">
  <compiler angle="degree" inertiafromgeom="true"/>
  <option timestep="0.003" integrator="RK4" solver="PGS" iterations="50"/>

  <default>
    <joint limited="true" armature="1" damping="1"/>
    <geom contype="1" conaffinity="1" condim="1" margin="0.001"/>
    <motor ctrllimited="true" ctrlrange="-.4 .4"/>
    <!-- Trunk and leg joints: strongly damped springs; arm and knee joints keep the default damping. -->
    <default class="trunk">
      <joint type="hinge" damping="5"/>
    </default>
    <default class="arm">
      <joint type="hinge"/>
      <geom type="capsule"/>
    </default>
    <default class="knee">
      <joint type="hinge" axis="0 -1 0" pos="0 0 .02" range="-160 -2" armature="0.006"/>
    </default>
  </default>

  <worldbody>
    <light directional="true" pos="0 0 1.3" dir="0 0 -1.3" diffuse="1 1 1" specular=".1 .1 .1"/>
    <geom name="floor" type="plane" size="20 20 0.125" condim="3" friction="1 .1 .1"/>
    <body name="torso" pos="0 0 1.4">
      <joint name="root" type="free" limited="false" armature="0" damping="0" stiffness="0"/>
      <geom name="torso1" type="capsule" fromto="0 -.07 0 0 .07 0" size="0.07"/>
      <geom name="head" type="sphere" pos="0 0 .19" size=".09"/>
      <geom name="uwaist" type="capsule" fromto="-.01 -.06 -.12 -.01 .06 -.12" size="0.06"/>
      <!-- Abdomen: a slight forward tilt (quat) at both waist bodies. -->
      <body name="lwaist" pos="-.01 0 -0.26" quat="1 0 -0.002 0">
        <geom name="lwaist" type="capsule" fromto="0 -.06 0 0 .06 0" size="0.06"/>
        <joint name="abdomen_z" class="trunk" axis="0 0 1" pos="0 0 0.065" range="-45 45" stiffness="20" armature="0.02"/>
        <joint name="abdomen_y" class="trunk" axis="0 1 0" pos="0 0 0.065" range="-75 30" stiffness="10" armature="0.02"/>
        <body name="pelvis" pos="0 0 -0.165" quat="1 0 -0.002 0">
          <joint name="abdomen_x" class="trunk" axis="1 0 0" pos="0 0 0.1" range="-35 35" stiffness="10" armature="0.02"/>
          <geom name="butt" type="capsule" fromto="-.02 -.07 0 -.02 .07 0" size="0.09"/>
          <body name="right_thigh" pos="0 -0.1 -0.04">
            <joint name="right_hip_x" class="trunk" axis="1 0 0" range="-25 5" stiffness="10" armature="0.01"/>
            <joint name="right_hip_z" class="trunk" axis="0 0 1" range="-60 35" stiffness="10" armature="0.01"/>
            <joint name="right_hip_y" class="trunk" axis="0 1 0" range="-110 20" stiffness="20" armature="0.008"/>
            <geom name="right_thigh1" type="capsule" fromto="0 0 0 0 0.01 -.34" size="0.06"/>
            <body name="right_shin" pos="0 0.01 -0.403">
              <joint name="right_knee" class="knee"/>
              <geom name="right_shin1" type="capsule" fromto="0 0 0 0 0 -.3" size="0.049"/>
              <body name="right_foot" pos="0 0 -0.45">
                <geom name="right_foot" type="sphere" pos="0 0 0.1" size="0.075"/>
              </body>
            </body>
          </body>
          <!-- The left leg mirrors the right one in y, with mirrored hip axes; its knee has a weak spring. -->
          <body name="left_thigh" pos="0 0.1 -0.04">
            <joint name="left_hip_x" class="trunk" axis="-1 0 0" range="-25 5" stiffness="10" armature="0.01"/>
            <joint name="left_hip_z" class="trunk" axis="0 0 -1" range="-60 35" stiffness="10" armature="0.01"/>
            <joint name="left_hip_y" class="trunk" axis="0 1 0" range="-110 20" stiffness="20" armature="0.01"/>
            <geom name="left_thigh1" type="capsule" fromto="0 0 0 0 -0.01 -.34" size="0.06"/>
            <body name="left_shin" pos="0 -0.01 -0.403">
              <joint name="left_knee" class="knee" stiffness="1"/>
              <geom name="left_shin1" type="capsule" fromto="0 0 0 0 0 -.3" size="0.049"/>
              <body name="left_foot" pos="0 0 -0.45">
                <geom name="left_foot" type="sphere" pos="0 0 0.1" size="0.075"/>
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="right_upper_arm" pos="0 -0.17 0.06" childclass="arm">
        <joint name="right_shoulder1" axis="2 1 1" range="-85 60" stiffness="1" armature="0.0068"/>
        <joint name="right_shoulder2" axis="0 -1 1" range="-85 60" stiffness="1" armature="0.0051"/>
        <geom name="right_uarm1" fromto="0 0 0 .16 -.16 -.16" size="0.04 0.16"/>
        <body name="right_lower_arm" pos=".18 -.18 -.18">
          <joint name="right_elbow" axis="0 -1 1" range="-90 50" stiffness="0" armature="0.0028"/>
          <geom name="right_larm" fromto="0.01 0.01 0.01 .17 .17 .17" size="0.031"/>
          <geom name="right_hand" type="sphere" pos=".18 .18 .18" size="0.04"/>
        </body>
      </body>
      <body name="left_upper_arm" pos="0 0.17 0.06" childclass="arm">
        <joint name="left_shoulder1" axis="2 -1 1" range="-60 85" stiffness="1" armature="0.0068"/>
        <joint name="left_shoulder2" axis="0 1 1" range="-60 85" stiffness="1" armature="0.0051"/>
        <geom name="left_uarm1" fromto="0 0 0 .16 .16 -.16" size="0.04 0.16"/>
        <body name="left_lower_arm" pos=".18 .18 -.18">
          <joint name="left_elbow" axis="0 -1 -1" range="-90 50" stiffness="0" armature="0.0028"/>
          <geom name="left_larm" fromto="0.01 -0.01 0.01 .17 -.17 .17" size="0.031"/>
          <geom name="left_hand" type="sphere" pos=".18 -.18 .18" size="0.04"/>
        </body>
      </body>
    </body>
  </worldbody>

  <!-- Passive fixed tendons coupling hip pitch and knee (no stiffness or limits: they only exist as lengths). -->
  <tendon>
    <fixed name="left_hipknee">
      <joint joint="left_hip_y" coef="-1"/>
      <joint joint="left_knee" coef="1"/>
    </fixed>
    <fixed name="right_hipknee">
      <joint joint="right_hip_y" coef="-1"/>
      <joint joint="right_knee" coef="1"/>
    </fixed>
  </tendon>

  <!-- Action layout as v4: abdomen (y, z, x), right leg, left leg, right arm, left arm. -->
  <actuator>
    <motor name="abdomen_y" joint="abdomen_y" gear="100"/>
    <motor name="abdomen_z" joint="abdomen_z" gear="100"/>
    <motor name="abdomen_x" joint="abdomen_x" gear="100"/>
    <motor name="right_hip_x" joint="right_hip_x" gear="100"/>
    <motor name="right_hip_z" joint="right_hip_z" gear="100"/>
    <motor name="right_hip_y" joint="right_hip_y" gear="300"/>
    <motor name="right_knee" joint="right_knee" gear="200"/>
    <motor name="left_hip_x" joint="left_hip_x" gear="100"/>
    <motor name="left_hip_z" joint="left_hip_z" gear="100"/>
    <motor name="left_hip_y" joint="left_hip_y" gear="300"/>
    <motor name="left_knee" joint="left_knee" gear="200"/>
    <motor name="right_shoulder1" joint="right_shoulder1" gear="25"/>
    <motor name="right_shoulder2" joint="right_shoulder2" gear="25"/>
    <motor name="right_elbow" joint="right_elbow" gear="25"/>
    <motor name="left_shoulder1" joint="left_shoulder1" gear="25"/>
    <motor name="left_shoulder2" joint="left_shoulder2" gear="25"/>
    <motor name="left_elbow" joint="left_elbow" gear="25"/>
  </actuator>
</mujoco>
