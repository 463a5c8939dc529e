<!--
  The 12 mm suturing needle: a semicircle of radius 0.012 m, wire radius 0.0005 m, mass 1 g.
  Body frame = needle frame: circle centre at the origin, arc in the x-y plane on the y >= 0
  side, arc angle t at (r cos t, r sin t, 0). Collision is a chain of 16 capsules along the arc
  (chords sag 0.06 mm from the arc, well inside the wire radius). Explicit inertia: a half ring.
  Loads on its own; the scene copies the marked part.
-->
<mujoco model="needle">
  <compiler angle="radian" autolimits="true"/>
  <asset>
    <!-- BEGIN ASSETS -->
    <!-- Polished steel: a bright highlight where the light meets the wire, grey elsewhere (the
         needle tracker looks for grey, whatever its brightness). -->
    <material name="needle_steel" rgba="0.86 0.87 0.9 1" specular="1" shininess="0.9"
              reflectance="0"/>
    <!-- END ASSETS -->
  </asset>
  <worldbody>
    <light directional="true" pos="0 0 1" dir="0 0 -1"/>
    <!-- BEGIN BODY -->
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
    <!-- END BODY -->
  </worldbody>
</mujoco>
