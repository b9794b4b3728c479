<!-- lcerl HalfCheetah: a planar runner (torso with head, back and front legs of thigh, shin, foot) for
     HalfCheetah-v4. Written for lcerl to the physical figures of Gymnasium's v4 half_cheetah; checked with
     `lcerl-env check-model` (docs/envs.md). Angles in radians here; the total mass is scaled to 14 kg.
     Semi-implicit Euler (MuJoCo's default integrator) at 10 ms. -->
<mujoco model="lcerl_half_cheetah">
  <compiler angle="radian" coordinate="local" inertiafromgeom="true" settotalmass="14"/>
  <option timestep="0.01" gravity="0 0 -9.81"/>
  <!-- A smaller constraint stack than MuJoCo's default: 2.4 MB of mjData per instance instead of ~10 MB. -->
  <size nstack="300000"/>

  <default>
    <!-- Limbs are springs (stiffness per joint below) with soft limits. -->
    <joint limited="true" armature=".1" damping=".01" stiffness="8" solreflimit=".02 1" solimplimit="0 .8 .03"/>
    <geom type="capsule" size="0.046" contype="1" conaffinity="0" condim="3" friction=".4 .1 .1"
          solref="0.02 1" solimp="0.0 0.8 0.01"/>
    <motor ctrllimited="true" ctrlrange="-1 1"/>
    <default class="root">
      <joint limited="false" armature="0" damping="0" stiffness="0"/>
    </default>
    <default class="limb">
      <joint type="hinge" axis="0 1 0"/>
    </default>
  </default>

  <worldbody>
    <light directional="true" pos="0 0 1.3" dir="0 0 -1.3" diffuse="1 1 1" specular=".1 .1 .1"/>
    <geom name="floor" type="plane" size="40 40 40" conaffinity="1"/>
    <body name="torso" pos="0 0 .7">
      <joint name="rootx" class="root" type="slide" axis="1 0 0"/>
      <joint name="rootz" class="root" type="slide" axis="0 0 1"/>
      <joint name="rooty" class="root" type="hinge" axis="0 1 0"/>
      <geom name="torso" fromto="-.5 0 0 .5 0 0"/>
      <geom name="head" pos=".6 0 .1" axisangle="0 1 0 .87" size="0.046 .15"/>
      <body name="bthigh" pos="-.5 0 0" childclass="limb">
        <joint name="bthigh" range="-.52 1.05" stiffness="240" damping="6"/>
        <geom name="bthigh" pos=".1 0 -.13" axisangle="0 1 0 -3.8" size="0.046 .145"/>
        <body name="bshin" pos=".16 0 -.25">
          <joint name="bshin" range="-.785 .785" stiffness="180" damping="4.5"/>
          <geom name="bshin" pos="-.14 0 -.07" axisangle="0 1 0 -2.03" size="0.046 .15"/>
          <body name="bfoot" pos="-.28 0 -.14">
            <joint name="bfoot" range="-.4 .785" stiffness="120" damping="3"/>
            <geom name="bfoot" pos=".03 0 -.097" axisangle="0 1 0 -.27" size="0.046 .094"/>
          </body>
        </body>
      </body>
      <body name="fthigh" pos=".5 0 0" childclass="limb">
        <joint name="fthigh" range="-1 .7" stiffness="180" damping="4.5"/>
        <geom name="fthigh" pos="-.07 0 -.12" axisangle="0 1 0 .52" size="0.046 .133"/>
        <body name="fshin" pos="-.14 0 -.24">
          <joint name="fshin" range="-1.2 .87" stiffness="120" damping="3"/>
          <geom name="fshin" pos=".065 0 -.09" axisangle="0 1 0 -.6" size="0.046 .106"/>
          <body name="ffoot" pos=".13 0 -.18">
            <joint name="ffoot" range="-.5 .5" stiffness="60" damping="1.5"/>
            <geom name="ffoot" pos=".045 0 -.07" axisangle="0 1 0 -.6" size="0.046 .07"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="bthigh" joint="bthigh" gear="120"/>
    <motor name="bshin" joint="bshin" gear="90"/>
    <motor name="bfoot" joint="bfoot" gear="60"/>
    <motor name="fthigh" joint="fthigh" gear="120"/>
    <motor name="fshin" joint="fshin" gear="60"/>
    <motor name="ffoot" joint="ffoot" gear="30"/>
  </actuator>
</mujoco>
