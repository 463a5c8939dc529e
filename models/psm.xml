<!--
  One da Vinci Patient Side Manipulator (dVRK PSM), built from the modified-DH table
  (Craig convention) in docs/DESIGN.md. Each DH row T = Rx(alpha) Tx(a) Rz(theta) Tz(d) is one
  body: pos/euler hold the constant part (Rx(alpha), Tx(a), Rz(offset), Tz(d_offset)) and the
  joint turns or slides about the body's own z axis, so joint zero and sign match the DH table.
  The base body frame is the remote center of motion (RCM).

  This file loads on its own (a single PSM at the origin). scripts/generate_scene.cmake copies
  the marked sections into scenes/dual_psm_needle.xml, replacing the "psm_" name prefix with
  "psm1_" / "psm2_" and the base placement.
-->
<mujoco model="psm">
  <compiler angle="radian" eulerseq="xyz" autolimits="true"/>
  <option timestep="0.0005" integrator="implicit"/>
  <!-- BEGIN DEFAULTS -->
  <default>
    <default class="dvrk">
      <joint armature="0.01" damping="0.0"/>
      <geom contype="1" conaffinity="1" condim="3" group="2" rgba="0.78 0.78 0.8 1"/>
      <site group="4"/>
      <default class="dvrk_visual">
        <geom contype="0" conaffinity="0" group="1" rgba="0.35 0.35 0.4 1"/>
      </default>
      <!-- Bounds: for each collision geom a capsule enclosing it (itself, for a capsule), for
           planning only: they never collide in physics and are not drawn (group 3). Planning
           asks real geometry only up to the clearance (the verdict) and bounds further (how far
           apart parts are): fewer contacts per query, and MuJoCo 2.2.2's box-box routine, which
           reports false distances when asked with a large margin, is never asked so. A bound is
           named after its geom with "_bound". -->
      <default class="dvrk_bound">
        <geom type="capsule" contype="0" conaffinity="0" group="3" rgba="1 1 0 0.3"/>
      </default>
    </default>
    <!-- Force limits well above what tracking the plans needs (gravity is fed forward), so that
         a servo at its limit means something went wrong; the verifier reports it. -->
    <default class="dvrk_servo">
      <position kp="1000" forcelimited="true" forcerange="-20 20"/>
      <velocity kv="6" forcelimited="true" forcerange="-20 20"/>
    </default>
    <default class="dvrk_jaw_servo">
      <position kp="20" forcelimited="true" forcerange="-1 1"/>
    </default>
  </default>
  <!-- END DEFAULTS -->
  <worldbody>
    <light directional="true" pos="0 0 1" dir="0 0 -1"/>
    <!-- BEGIN BODY -->
    <body name="psm_base" pos="0 0 0" euler="0 0 0" childclass="dvrk">
      <site name="psm_rcm" size="0.002" rgba="1 0 0 1"/>
      <!-- the parallelogram and carriage stay outside the patient: visual only -->
      <geom class="dvrk_visual" type="box" pos="0 0 0.07" size="0.012 0.02 0.03"/>
      <body name="psm_outer_yaw_link" euler="1.5707963267948966 0 1.5707963267948966">
        <joint name="psm_outer_yaw" axis="0 0 1" range="-1.5707 1.5707"/>
        <inertial pos="0 0 0" mass="0.2" diaginertia="2e-4 2e-4 2e-4"/>
        <body name="psm_outer_pitch_link" euler="-1.5707963267948966 0 -1.5707963267948966">
          <joint name="psm_outer_pitch" axis="0 0 1" range="-0.7 0.7"/>
          <inertial pos="0 0 0" mass="0.2" diaginertia="2e-4 2e-4 2e-4"/>
          <body name="psm_insertion_link" pos="0 0.4318 0" euler="1.5707963267948966 0 0">
            <joint name="psm_insertion" type="slide" axis="0 0 1" range="0.05 0.23"/>
            <inertial pos="0 0 0" mass="0.1" diaginertia="1e-4 1e-4 1e-4"/>
            <geom class="dvrk_visual" type="box" pos="0 0 -0.05" size="0.008 0.012 0.02"/>
            <body name="psm_tool_roll_link" pos="0 0 0.4162">
              <joint name="psm_tool_roll" axis="0 0 1" range="-3.0485 3.0485"/>
              <inertial pos="0 0 -0.1" mass="0.05" diaginertia="1e-4 1e-4 1e-5"/>
              <!-- 8 mm instrument shaft, from outside the RCM down to the wrist pitch axis, as
                   two capsules end to end (the same solid): planning asks the outer half,
                   which swings furthest and is far from everything, to a larger distance -->
              <geom name="psm_shaft" type="capsule" fromto="0 0 -0.15 0 0 -0.0045" size="0.004"/>
              <geom name="psm_shaft_outer" type="capsule" fromto="0 0 -0.3 0 0 -0.15" size="0.004"/>
              <geom name="psm_shaft_bound" class="dvrk_bound" fromto="0 0 -0.15 0 0 -0.0045"
                    size="0.004"/>
              <geom name="psm_shaft_outer_bound" class="dvrk_bound" fromto="0 0 -0.3 0 0 -0.15"
                    size="0.004"/>
              <body name="psm_wrist_pitch_link" euler="-1.5707963267948966 0 -1.5707963267948966">
                <joint name="psm_wrist_pitch" axis="0 0 1" range="-1.57 1.57"/>
                <inertial pos="0.0045 0 0" mass="0.005" diaginertia="1e-6 1e-6 1e-6"/>
                <geom name="psm_wrist_pitch" type="capsule" fromto="0 0 0 0.0091 0 0" size="0.002"/>
                <geom name="psm_wrist_pitch_bound" class="dvrk_bound" fromto="0 0 0 0.0091 0 0"
                      size="0.002"/>
                <body name="psm_wrist_yaw_link" pos="0.0091 0 0"
                      euler="-1.5707963267948966 0 -1.5707963267948966">
                  <joint name="psm_wrist_yaw" axis="0 0 1" range="-1.39 1.39"/>
                  <inertial pos="0 0.005 0" mass="0.005" diaginertia="1e-6 1e-6 1e-6"/>
                  <!-- tool tip: x = -z6 (needle wire), y = -x6 (jaws close), z = y6 (distal) -->
                  <site name="psm_tool_tip" pos="0 0.0102 0" xyaxes="0 0 -1 -1 0 0" size="0.001"
                        rgba="0 1 0 1"/>
                  <!-- Closed jaws leave 0.25 mm either side of the 0.5 mm wire, more than the servos'
                       tracking error: the weld holds the
                       needle, so the jaws never need to press on it. -->
                  <body name="psm_jaw1_link">
                    <joint name="psm_jaw1" axis="0 0 1" range="0 0.5"/>
                    <inertial pos="-0.00125 0.0056 0" mass="0.001" diaginertia="1e-8 1e-8 1e-8"/>
                    <geom name="psm_jaw1" type="box" pos="-0.00125 0.0056 0" size="0.0005 0.0046 0.001"/>
                    <geom name="psm_jaw1_bound" class="dvrk_bound" size="0.00112"
                          fromto="-0.00125 0.001 0 -0.00125 0.0102 0"/>
                  </body>
                  <body name="psm_jaw2_link">
                    <joint name="psm_jaw2" axis="0 0 1" range="-0.5 0"/>
                    <inertial pos="0.00125 0.0056 0" mass="0.001" diaginertia="1e-8 1e-8 1e-8"/>
                    <geom name="psm_jaw2" type="box" pos="0.00125 0.0056 0" size="0.0005 0.0046 0.001"/>
                    <geom name="psm_jaw2_bound" class="dvrk_bound" size="0.00112"
                          fromto="0.00125 0.001 0 0.00125 0.0102 0"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
    <!-- END BODY -->
  </worldbody>
  <contact>
    <!-- BEGIN CONTACT -->
    <!-- links closer than parent-child that touch by construction -->
    <exclude body1="psm_tool_roll_link" body2="psm_wrist_yaw_link"/>
    <exclude body1="psm_tool_roll_link" body2="psm_jaw1_link"/>
    <exclude body1="psm_tool_roll_link" body2="psm_jaw2_link"/>
    <exclude body1="psm_wrist_pitch_link" body2="psm_jaw1_link"/>
    <exclude body1="psm_wrist_pitch_link" body2="psm_jaw2_link"/>
    <exclude body1="psm_jaw1_link" body2="psm_jaw2_link"/>
    <!-- END CONTACT -->
  </contact>
  <actuator>
    <!-- BEGIN ACTUATOR -->
    <!-- a PD servo per joint: position term plus a velocity term fed the planned velocity -->
    <position name="psm_outer_yaw_pos" class="dvrk_servo" joint="psm_outer_yaw"/>
    <position name="psm_outer_pitch_pos" class="dvrk_servo" joint="psm_outer_pitch"/>
    <position name="psm_insertion_pos" class="dvrk_servo" joint="psm_insertion" kp="20000"/>
    <position name="psm_tool_roll_pos" class="dvrk_servo" joint="psm_tool_roll" kp="100"/>
    <position name="psm_wrist_pitch_pos" class="dvrk_servo" joint="psm_wrist_pitch" kp="100"/>
    <position name="psm_wrist_yaw_pos" class="dvrk_servo" joint="psm_wrist_yaw" kp="100"/>
    <position name="psm_jaw1_pos" class="dvrk_jaw_servo" joint="psm_jaw1"/>
    <position name="psm_jaw2_pos" class="dvrk_jaw_servo" joint="psm_jaw2"/>
    <velocity name="psm_outer_yaw_vel" class="dvrk_servo" joint="psm_outer_yaw"/>
    <velocity name="psm_outer_pitch_vel" class="dvrk_servo" joint="psm_outer_pitch"/>
    <velocity name="psm_insertion_vel" class="dvrk_servo" joint="psm_insertion" kv="40"/>
    <velocity name="psm_tool_roll_vel" class="dvrk_servo" joint="psm_tool_roll" kv="2"/>
    <velocity name="psm_wrist_pitch_vel" class="dvrk_servo" joint="psm_wrist_pitch" kv="2"/>
    <velocity name="psm_wrist_yaw_vel" class="dvrk_servo" joint="psm_wrist_yaw" kv="2"/>
    <!-- END ACTUATOR -->
  </actuator>
</mujoco>
