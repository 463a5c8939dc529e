<!--
  Template of scenes/dual_psm_needle.xml and scenes/suture_pad.xml (the same scene plus the
  tissue pad). Do not edit the generated scenes: edit this file or the models it copies from,
  then run  cmake -P scripts/generate_scene.cmake  (a test checks that the shipped scenes are
  up to date).

  World frame: origin at the workspace centre, z up, metres. Each PSM base (its RCM) sits
  0.15 m from the origin, turned 30 deg toward the centre about world y (PSM1 +30 deg at +x,
  PSM2 -30 deg at -x), so that at zero joints its shaft aims at the origin.
-->
<mujoco model="suture_pad">
  <compiler angle="radian" eulerseq="xyz" autolimits="true"/>
  <!-- 1 ms Euler steps (docs/DESIGN.md, "The step"): what the servos and welds need -->
  <option timestep="0.001" integrator="Euler" gravity="0 0 -9.81"/>
  <visual>
    <global offwidth="1280" offheight="960"/>
    <map znear="0.002" zfar="50" shadowclip="0.35"/>
    <quality shadowsize="4096" offsamples="8"/>
  </visual>
    <default>
    <default class="dvrk">
      <joint armature="0.01" damping="0.0"/>
      <geom contype="3" conaffinity="1" condim="3" group="2" rgba="0.78 0.78 0.8 1"/>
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
  <asset>
    <!-- What the pictures show around the work; none of it is geometry planning sees. A body
         cavity: a dark red gradient sky, a tissue floor and a far wall with mottled texture. -->
    <texture name="cavity" type="skybox" builtin="gradient" rgb1="0.45 0.22 0.2"
             rgb2="0.12 0.04 0.04" width="256" height="256"/>
    <texture name="tissue" type="2d" builtin="flat" width="512" height="512"
             rgb1="0.74 0.43 0.41" rgb2="0.6 0.3 0.3" mark="random" random="0.3"
             markrgb="0.86 0.6 0.56"/>
    <material name="tissue" texture="tissue" texrepeat="6 6" specular="0.3" shininess="0.3"/>
    <material name="cavity_wall" texture="tissue" texrepeat="8 3" specular="0.15" shininess="0.2"
              rgba="0.8 0.7 0.7 1"/>
    <!-- Polished steel: a bright highlight where the light meets the wire, grey elsewhere (the
         needle tracker looks for grey, whatever its brightness). -->
    <material name="needle_steel" rgba="0.86 0.87 0.9 1" specular="1" shininess="0.9"
              reflectance="0"/>
  </asset>
  <asset>
    <texture name="tissue_pad" type="2d" builtin="gradient" width="256" height="256"
             rgb1="0.9 0.64 0.5" rgb2="0.78 0.48 0.38" mark="random" random="0.12"
             markrgb="0.6 0.22 0.2"/>
    <material name="tissue_pad" texture="tissue_pad" texrepeat="4 4" specular="0.25"
              shininess="0.4" reflectance="0"/>
  </asset>
  <worldbody>
    <!-- Light as an endoscope gives it: mostly from the lens (models/endoscope.xml), a little
         from above, whose soft shadows on the tissue say how high the instruments are. -->
    <light name="key" directional="true" pos="0 -0.3 0.6" dir="0 0.4 -1" diffuse="0.3 0.3 0.3"
           specular="0.1 0.1 0.1" castshadow="true"/>
    <!-- tissue floor and far wall, visual only (contype 0, conaffinity 0). The floor's top,
         z = -0.065, lies below every point of a needle whose centre is within the 50 mm
         workspace of the origin (as low as -0.062), so it never hides the needle (the 600
         states of the seed-1 benchmark reach down to -0.0582); the wall behind the
         instruments' reach fills the upper half of the endoscope's view. -->
    <geom name="tissue" type="box" pos="0 0 -0.067" size="0.2 0.2 0.002" material="tissue"
          contype="0" conaffinity="0" group="1"/>
    <geom name="cavity_wall" type="box" pos="0 0.17 0.04" size="0.3 0.002 0.1"
          material="cavity_wall" contype="0" conaffinity="0" group="1"/>
    <camera name="overview" pos="0.1 -0.28 0.2" xyaxes="0.9417 0.3363 0 -0.2030 0.5683 0.7974"
            fovy="50"/>
    <!-- the endoscope's lens zoomed in on the needle, wherever it is: the key frames' and
         videos' close-up (docs/INTERFACES.md, "Cameras"), never what the tracker sees. -->
    <camera name="closeup" mode="targetbodycom" target="needle"
            pos="0 -0.06884901214085283 0.03975" fovy="28"/>
    <body name="psm1_base" pos="0.075 0 0.12990381056766580" euler="0 0.52359877559829887 0" childclass="dvrk">
      <site name="psm1_rcm" size="0.002" rgba="1 0 0 1"/>
      <!-- the parallelogram and carriage stay outside the patient: visual only -->
      <geom class="dvrk_visual" type="box" pos="0 0 0.07" size="0.012 0.02 0.03"/>
      <body name="psm1_outer_yaw_link" euler="1.5707963267948966 0 1.5707963267948966">
        <joint name="psm1_outer_yaw" axis="0 0 1" range="-1.5707 1.5707"/>
        <inertial pos="0 0 0" mass="0.2" diaginertia="2e-4 2e-4 2e-4"/>
        <body name="psm1_outer_pitch_link" euler="-1.5707963267948966 0 -1.5707963267948966">
          <joint name="psm1_outer_pitch" axis="0 0 1" range="-0.7 0.7"/>
          <inertial pos="0 0 0" mass="0.2" diaginertia="2e-4 2e-4 2e-4"/>
          <body name="psm1_insertion_link" pos="0 0.4318 0" euler="1.5707963267948966 0 0">
            <joint name="psm1_insertion" type="slide" axis="0 0 1" range="0.05 0.23"/>
            <inertial pos="0 0 0" mass="0.1" diaginertia="1e-4 1e-4 1e-4"/>
            <geom class="dvrk_visual" type="box" pos="0 0 -0.05" size="0.008 0.012 0.02"/>
            <body name="psm1_tool_roll_link" pos="0 0 0.4162">
              <joint name="psm1_tool_roll" axis="0 0 1" range="-3.0485 3.0485"/>
              <inertial pos="0 0 -0.1" mass="0.05" diaginertia="1e-4 1e-4 1e-5"/>
              <!-- 8 mm instrument shaft, from outside the RCM down to the wrist pitch axis, as
                   two capsules end to end (the same solid): planning asks the outer half,
                   which swings furthest and is far from everything, to a larger distance -->
              <geom name="psm1_shaft" type="capsule" fromto="0 0 -0.15 0 0 -0.0045" size="0.004"/>
              <geom name="psm1_shaft_outer" type="capsule" fromto="0 0 -0.3 0 0 -0.15" size="0.004"/>
              <geom name="psm1_shaft_bound" class="dvrk_bound" fromto="0 0 -0.15 0 0 -0.0045"
                    size="0.004"/>
              <geom name="psm1_shaft_outer_bound" class="dvrk_bound" fromto="0 0 -0.3 0 0 -0.15"
                    size="0.004"/>
              <body name="psm1_wrist_pitch_link" euler="-1.5707963267948966 0 -1.5707963267948966">
                <joint name="psm1_wrist_pitch" axis="0 0 1" range="-1.57 1.57"/>
                <inertial pos="0.0045 0 0" mass="0.005" diaginertia="1e-6 1e-6 1e-6"/>
                <geom name="psm1_wrist_pitch" type="capsule" fromto="0 0 0 0.0091 0 0" size="0.002"/>
                <geom name="psm1_wrist_pitch_bound" class="dvrk_bound" fromto="0 0 0 0.0091 0 0"
                      size="0.002"/>
                <body name="psm1_wrist_yaw_link" pos="0.0091 0 0"
                      euler="-1.5707963267948966 0 -1.5707963267948966">
                  <joint name="psm1_wrist_yaw" axis="0 0 1" range="-1.39 1.39"/>
                  <inertial pos="0 0.005 0" mass="0.005" diaginertia="1e-6 1e-6 1e-6"/>
                  <!-- tool tip: x = -z6 (needle wire), y = -x6 (jaws close), z = y6 (distal) -->
                  <site name="psm1_tool_tip" pos="0 0.0102 0" xyaxes="0 0 -1 -1 0 0" size="0.001"
                        rgba="0 1 0 1"/>
                  <!-- Closed jaws leave 0.25 mm either side of the 0.5 mm wire, more than the servos'
                       tracking error: the weld holds the
                       needle, so the jaws never need to press on it. -->
                  <body name="psm1_jaw1_link">
                    <joint name="psm1_jaw1" axis="0 0 1" range="0 0.5"/>
                    <inertial pos="-0.00125 0.0056 0" mass="0.001" diaginertia="1e-8 1e-8 1e-8"/>
                    <geom name="psm1_jaw1" type="box" pos="-0.00125 0.0056 0" size="0.0005 0.0046 0.001"/>
                    <geom name="psm1_jaw1_bound" class="dvrk_bound" size="0.00112"
                          fromto="-0.00125 0.001 0 -0.00125 0.0102 0"/>
                  </body>
                  <body name="psm1_jaw2_link">
                    <joint name="psm1_jaw2" axis="0 0 1" range="-0.5 0"/>
                    <inertial pos="0.00125 0.0056 0" mass="0.001" diaginertia="1e-8 1e-8 1e-8"/>
                    <geom name="psm1_jaw2" type="box" pos="0.00125 0.0056 0" size="0.0005 0.0046 0.001"/>
                    <geom name="psm1_jaw2_bound" class="dvrk_bound" size="0.00112"
                          fromto="0.00125 0.001 0 0.00125 0.0102 0"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
    <body name="psm2_base" pos="-0.075 0 0.12990381056766580" euler="0 -0.52359877559829887 0" childclass="dvrk">
      <site name="psm2_rcm" size="0.002" rgba="1 0 0 1"/>
      <!-- the parallelogram and carriage stay outside the patient: visual only -->
      <geom class="dvrk_visual" type="box" pos="0 0 0.07" size="0.012 0.02 0.03"/>
      <body name="psm2_outer_yaw_link" euler="1.5707963267948966 0 1.5707963267948966">
        <joint name="psm2_outer_yaw" axis="0 0 1" range="-1.5707 1.5707"/>
        <inertial pos="0 0 0" mass="0.2" diaginertia="2e-4 2e-4 2e-4"/>
        <body name="psm2_outer_pitch_link" euler="-1.5707963267948966 0 -1.5707963267948966">
          <joint name="psm2_outer_pitch" axis="0 0 1" range="-0.7 0.7"/>
          <inertial pos="0 0 0" mass="0.2" diaginertia="2e-4 2e-4 2e-4"/>
          <body name="psm2_insertion_link" pos="0 0.4318 0" euler="1.5707963267948966 0 0">
            <joint name="psm2_insertion" type="slide" axis="0 0 1" range="0.05 0.23"/>
            <inertial pos="0 0 0" mass="0.1" diaginertia="1e-4 1e-4 1e-4"/>
            <geom class="dvrk_visual" type="box" pos="0 0 -0.05" size="0.008 0.012 0.02"/>
            <body name="psm2_tool_roll_link" pos="0 0 0.4162">
              <joint name="psm2_tool_roll" axis="0 0 1" range="-3.0485 3.0485"/>
              <inertial pos="0 0 -0.1" mass="0.05" diaginertia="1e-4 1e-4 1e-5"/>
              <!-- 8 mm instrument shaft, from outside the RCM down to the wrist pitch axis, as
                   two capsules end to end (the same solid): planning asks the outer half,
                   which swings furthest and is far from everything, to a larger distance -->
              <geom name="psm2_shaft" type="capsule" fromto="0 0 -0.15 0 0 -0.0045" size="0.004"/>
              <geom name="psm2_shaft_outer" type="capsule" fromto="0 0 -0.3 0 0 -0.15" size="0.004"/>
              <geom name="psm2_shaft_bound" class="dvrk_bound" fromto="0 0 -0.15 0 0 -0.0045"
                    size="0.004"/>
              <geom name="psm2_shaft_outer_bound" class="dvrk_bound" fromto="0 0 -0.3 0 0 -0.15"
                    size="0.004"/>
              <body name="psm2_wrist_pitch_link" euler="-1.5707963267948966 0 -1.5707963267948966">
                <joint name="psm2_wrist_pitch" axis="0 0 1" range="-1.57 1.57"/>
                <inertial pos="0.0045 0 0" mass="0.005" diaginertia="1e-6 1e-6 1e-6"/>
                <geom name="psm2_wrist_pitch" type="capsule" fromto="0 0 0 0.0091 0 0" size="0.002"/>
                <geom name="psm2_wrist_pitch_bound" class="dvrk_bound" fromto="0 0 0 0.0091 0 0"
                      size="0.002"/>
                <body name="psm2_wrist_yaw_link" pos="0.0091 0 0"
                      euler="-1.5707963267948966 0 -1.5707963267948966">
                  <joint name="psm2_wrist_yaw" axis="0 0 1" range="-1.39 1.39"/>
                  <inertial pos="0 0.005 0" mass="0.005" diaginertia="1e-6 1e-6 1e-6"/>
                  <!-- tool tip: x = -z6 (needle wire), y = -x6 (jaws close), z = y6 (distal) -->
                  <site name="psm2_tool_tip" pos="0 0.0102 0" xyaxes="0 0 -1 -1 0 0" size="0.001"
                        rgba="0 1 0 1"/>
                  <!-- Closed jaws leave 0.25 mm either side of the 0.5 mm wire, more than the servos'
                       tracking error: the weld holds the
                       needle, so the jaws never need to press on it. -->
                  <body name="psm2_jaw1_link">
                    <joint name="psm2_jaw1" axis="0 0 1" range="0 0.5"/>
                    <inertial pos="-0.00125 0.0056 0" mass="0.001" diaginertia="1e-8 1e-8 1e-8"/>
                    <geom name="psm2_jaw1" type="box" pos="-0.00125 0.0056 0" size="0.0005 0.0046 0.001"/>
                    <geom name="psm2_jaw1_bound" class="dvrk_bound" size="0.00112"
                          fromto="-0.00125 0.001 0 -0.00125 0.0102 0"/>
                  </body>
                  <body name="psm2_jaw2_link">
                    <joint name="psm2_jaw2" axis="0 0 1" range="-0.5 0"/>
                    <inertial pos="0.00125 0.0056 0" mass="0.001" diaginertia="1e-8 1e-8 1e-8"/>
                    <geom name="psm2_jaw2" type="box" pos="0.00125 0.0056 0" size="0.0005 0.0046 0.001"/>
                    <geom name="psm2_jaw2_bound" class="dvrk_bound" size="0.00112"
                          fromto="0.00125 0.001 0 0.00125 0.0102 0"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
    <body name="endoscope_column">
      <geom name="endoscope_shaft" type="capsule" size="0.006" rgba="0.2 0.2 0.22 1"
            fromto="0 -0.07447818472546173 0.043 0 -0.17320508075688773 0.1"/>
      <!-- its bound, for planning only (see models/psm.xml) -->
      <geom name="endoscope_shaft_bound" type="capsule" size="0.006" contype="0" conaffinity="0"
            group="3" rgba="1 1 0 0.3" fromto="0 -0.07447818472546173 0.043 0 -0.17320508075688773 0.1"/>
      <camera name="endoscope" pos="0 -0.06884901214085283 0.03975" fovy="60"
              xyaxes="1 0 0 0 0.5 0.8660254037844386"/>
      <!-- the stereo pair the tracker sees with (docs/INTERFACES.md, "Seeing the needle"):
           parallel, 5 mm apart along the view's x axis, "endoscope" midway -->
      <camera name="endoscope_left" pos="-0.0025 -0.06884901214085283 0.03975" fovy="60"
              xyaxes="1 0 0 0 0.5 0.8660254037844386"/>
      <camera name="endoscope_right" pos="0.0025 -0.06884901214085283 0.03975" fovy="60"
              xyaxes="1 0 0 0 0.5 0.8660254037844386"/>
      <!-- the light at the lens, along the view: what lights an endoscope's picture. No
           shadows: from the lens they fall behind what casts them, and they would cost 2.5x
           the rendering time (tests/bench_render). -->
      <light name="endoscope_light" pos="0 -0.06884901214085283 0.03975" dir="0 0.866 -0.5"
             cutoff="70" exponent="1" diffuse="0.95 0.9 0.85" specular="0.4 0.4 0.4"
             attenuation="1 0 0" castshadow="false"/>
    </body>
    <body name="needle" pos="0 0 0.02">
      <!-- a free joint with a little damping, which Euler steps implicitly: without it a
           needle tumbling free gains energy every explicit step until it blows up
           (docs/DESIGN.md, "The step") -->
      <joint name="needle_free" type="free" damping="1e-7"/>
      <inertial pos="0 0.0076394372684109768 0" mass="0.001" diaginertia="1.4e-8 7.2e-8 8.5e-8"/>
      <geom name="needle_0" type="capsule" size="0.0005" material="needle_steel" contype="1" conaffinity="1" fromto="0.012 0 0 0.011769423364838766 0.0023410838641935391 0"/>
      <geom name="needle_1" type="capsule" size="0.0005" material="needle_steel" contype="1" conaffinity="1" fromto="0.011769423364838766 0.0023410838641935391 0 0.011086554390135442 0.0045922011883810778 0"/>
      <geom name="needle_2" type="capsule" size="0.0005" material="needle_steel" contype="1" conaffinity="1" fromto="0.011086554390135442 0.0045922011883810778 0 0.0099776353476305427 0.0066668427962352263 0"/>
      <geom name="needle_3" type="capsule" size="0.0005" material="needle_steel" contype="1" conaffinity="1" fromto="0.0099776353476305427 0.0066668427962352263 0 0.0084852813742385715 0.0084852813742385697 0"/>
      <geom name="needle_4" type="capsule" size="0.0005" material="needle_steel" contype="1" conaffinity="1" fromto="0.0084852813742385715 0.0084852813742385697 0 0.006666842796235228 0.0099776353476305427 0"/>
      <geom name="needle_5" type="capsule" size="0.0005" material="needle_steel" contype="1" conaffinity="1" fromto="0.006666842796235228 0.0099776353476305427 0 0.0045922011883810778 0.011086554390135442 0"/>
      <geom name="needle_6" type="capsule" size="0.0005" material="needle_steel" contype="1" conaffinity="1" fromto="0.0045922011883810778 0.011086554390135442 0 0.00234108386419354 0.011769423364838766 0"/>
      <geom name="needle_7" type="capsule" size="0.0005" material="needle_steel" contype="1" conaffinity="1" fromto="0.00234108386419354 0.011769423364838766 0 0 0.012 0"/>
      <geom name="needle_8" type="capsule" size="0.0005" material="needle_steel" contype="1" conaffinity="1" fromto="0 0.012 0 -0.0023410838641935382 0.011769423364838766 0"/>
      <geom name="needle_9" type="capsule" size="0.0005" material="needle_steel" contype="1" conaffinity="1" fromto="-0.0023410838641935382 0.011769423364838766 0 -0.004592201188381077 0.011086554390135442 0"/>
      <geom name="needle_10" type="capsule" size="0.0005" material="needle_steel" contype="1" conaffinity="1" fromto="-0.004592201188381077 0.011086554390135442 0 -0.0066668427962352237 0.0099776353476305462 0"/>
      <geom name="needle_11" type="capsule" size="0.0005" material="needle_steel" contype="1" conaffinity="1" fromto="-0.0066668427962352237 0.0099776353476305462 0 -0.0084852813742385697 0.0084852813742385715 0"/>
      <geom name="needle_12" type="capsule" size="0.0005" material="needle_steel" contype="1" conaffinity="1" fromto="-0.0084852813742385697 0.0084852813742385715 0 -0.0099776353476305445 0.0066668427962352263 0"/>
      <geom name="needle_13" type="capsule" size="0.0005" material="needle_steel" contype="1" conaffinity="1" fromto="-0.0099776353476305445 0.0066668427962352263 0 -0.011086554390135442 0.0045922011883810787 0"/>
      <geom name="needle_14" type="capsule" size="0.0005" material="needle_steel" contype="1" conaffinity="1" fromto="-0.011086554390135442 0.0045922011883810787 0 -0.011769423364838766 0.0023410838641935434 0"/>
      <geom name="needle_15" type="capsule" size="0.0005" material="needle_steel" contype="1" conaffinity="1" fromto="-0.011769423364838766 0.0023410838641935434 0 -0.012 0 0"/>
      <!-- Bounds, for planning only (see models/psm.xml): four capsules each enclosing a
           quarter of the arc (chord sag 0.913 mm + wire 0.5 mm < 1.42 mm). -->
      <geom name="needle_bound_0" type="capsule" size="0.00142" contype="0" conaffinity="0" group="3" rgba="1 1 0 0.3" fromto="0.012 0 0 0.0084852813742385715 0.0084852813742385697 0"/>
      <geom name="needle_bound_1" type="capsule" size="0.00142" contype="0" conaffinity="0" group="3" rgba="1 1 0 0.3" fromto="0.0084852813742385715 0.0084852813742385697 0 7.3478807948841193e-19 0.012 0"/>
      <geom name="needle_bound_2" type="capsule" size="0.00142" contype="0" conaffinity="0" group="3" rgba="1 1 0 0.3" fromto="7.3478807948841193e-19 0.012 0 -0.0084852813742385697 0.0084852813742385715 0"/>
      <geom name="needle_bound_3" type="capsule" size="0.00142" contype="0" conaffinity="0" group="3" rgba="1 1 0 0.3" fromto="-0.0084852813742385697 0.0084852813742385715 0 -0.012 1.4695761589768239e-18 0"/>
    </body>
    <body name="tissue_pad">
      <geom name="tissue_pad" type="box" pos="0 0.01 -0.035" size="0.04 0.04 0.005"
            material="tissue_pad" contype="0" conaffinity="2" condim="3" group="2"/>
      <geom name="tissue_pad_bound" type="plane" pos="0 0.01 -0.03" size="0.04 0.04 0.001"
            contype="0" conaffinity="0" group="3" rgba="1 1 0 0.3"/>
    </body>
  </worldbody>
  <contact>
    <!-- links closer than parent-child that touch by construction -->
    <exclude body1="psm1_tool_roll_link" body2="psm1_wrist_yaw_link"/>
    <exclude body1="psm1_tool_roll_link" body2="psm1_jaw1_link"/>
    <exclude body1="psm1_tool_roll_link" body2="psm1_jaw2_link"/>
    <exclude body1="psm1_wrist_pitch_link" body2="psm1_jaw1_link"/>
    <exclude body1="psm1_wrist_pitch_link" body2="psm1_jaw2_link"/>
    <exclude body1="psm1_jaw1_link" body2="psm1_jaw2_link"/>
    <!-- links closer than parent-child that touch by construction -->
    <exclude body1="psm2_tool_roll_link" body2="psm2_wrist_yaw_link"/>
    <exclude body1="psm2_tool_roll_link" body2="psm2_jaw1_link"/>
    <exclude body1="psm2_tool_roll_link" body2="psm2_jaw2_link"/>
    <exclude body1="psm2_wrist_pitch_link" body2="psm2_jaw1_link"/>
    <exclude body1="psm2_wrist_pitch_link" body2="psm2_jaw2_link"/>
    <exclude body1="psm2_jaw1_link" body2="psm2_jaw2_link"/>
  </contact>
  <equality>
    <!-- Grasps: welds between each tool's wrist-yaw body and the needle, off at load. The
         executor writes the jaw-to-needle pose of the moment into relpose before switching
         one on, so it holds the grasp it has instead of snapping. -->
    <weld name="psm1_grasp" body1="psm1_wrist_yaw_link" body2="needle" active="false"
          solref="0.002 1" solimp="0.99 0.999 0.0001"/>
    <weld name="psm2_grasp" body1="psm2_wrist_yaw_link" body2="needle" active="false"
          solref="0.002 1" solimp="0.99 0.999 0.0001"/>
    <!-- The tissue holds a needle in it that no arm holds (a re-grip): switched on where the
         needle is when the last jaws let go, off when jaws take it again. -->
    <weld name="tissue_hold" body1="tissue_pad" body2="needle" active="false"
          solref="0.002 1" solimp="0.99 0.999 0.0001"/>
  </equality>
  <actuator>
    <!-- a PD servo per joint: position term plus a velocity term fed the planned velocity -->
    <position name="psm1_outer_yaw_pos" class="dvrk_servo" joint="psm1_outer_yaw"/>
    <position name="psm1_outer_pitch_pos" class="dvrk_servo" joint="psm1_outer_pitch"/>
    <position name="psm1_insertion_pos" class="dvrk_servo" joint="psm1_insertion" kp="20000"/>
    <position name="psm1_tool_roll_pos" class="dvrk_servo" joint="psm1_tool_roll" kp="100"/>
    <position name="psm1_wrist_pitch_pos" class="dvrk_servo" joint="psm1_wrist_pitch" kp="100"/>
    <position name="psm1_wrist_yaw_pos" class="dvrk_servo" joint="psm1_wrist_yaw" kp="100"/>
    <position name="psm1_jaw1_pos" class="dvrk_jaw_servo" joint="psm1_jaw1"/>
    <position name="psm1_jaw2_pos" class="dvrk_jaw_servo" joint="psm1_jaw2"/>
    <velocity name="psm1_outer_yaw_vel" class="dvrk_servo" joint="psm1_outer_yaw"/>
    <velocity name="psm1_outer_pitch_vel" class="dvrk_servo" joint="psm1_outer_pitch"/>
    <velocity name="psm1_insertion_vel" class="dvrk_servo" joint="psm1_insertion" kv="40"/>
    <velocity name="psm1_tool_roll_vel" class="dvrk_servo" joint="psm1_tool_roll" kv="2"/>
    <velocity name="psm1_wrist_pitch_vel" class="dvrk_servo" joint="psm1_wrist_pitch" kv="2"/>
    <velocity name="psm1_wrist_yaw_vel" class="dvrk_servo" joint="psm1_wrist_yaw" kv="2"/>
    <!-- a PD servo per joint: position term plus a velocity term fed the planned velocity -->
    <position name="psm2_outer_yaw_pos" class="dvrk_servo" joint="psm2_outer_yaw"/>
    <position name="psm2_outer_pitch_pos" class="dvrk_servo" joint="psm2_outer_pitch"/>
    <position name="psm2_insertion_pos" class="dvrk_servo" joint="psm2_insertion" kp="20000"/>
    <position name="psm2_tool_roll_pos" class="dvrk_servo" joint="psm2_tool_roll" kp="100"/>
    <position name="psm2_wrist_pitch_pos" class="dvrk_servo" joint="psm2_wrist_pitch" kp="100"/>
    <position name="psm2_wrist_yaw_pos" class="dvrk_servo" joint="psm2_wrist_yaw" kp="100"/>
    <position name="psm2_jaw1_pos" class="dvrk_jaw_servo" joint="psm2_jaw1"/>
    <position name="psm2_jaw2_pos" class="dvrk_jaw_servo" joint="psm2_jaw2"/>
    <velocity name="psm2_outer_yaw_vel" class="dvrk_servo" joint="psm2_outer_yaw"/>
    <velocity name="psm2_outer_pitch_vel" class="dvrk_servo" joint="psm2_outer_pitch"/>
    <velocity name="psm2_insertion_vel" class="dvrk_servo" joint="psm2_insertion" kv="40"/>
    <velocity name="psm2_tool_roll_vel" class="dvrk_servo" joint="psm2_tool_roll" kv="2"/>
    <velocity name="psm2_wrist_pitch_vel" class="dvrk_servo" joint="psm2_wrist_pitch" kv="2"/>
    <velocity name="psm2_wrist_yaw_vel" class="dvrk_servo" joint="psm2_wrist_yaw" kv="2"/>
  </actuator>
</mujoco>
