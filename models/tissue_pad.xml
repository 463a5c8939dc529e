<!--
  The tissue pad of scenes/suture_pad.xml: a box whose top face is the plane z = -0.03 m,
  centred at (0, 0.01), 80 mm x 80 mm (docs/INTERFACES.md, "Stitches"), in the endoscope's
  view. In physics the instruments collide with it (their contype in that scene has bit 2, the
  pad's conaffinity is 2) and the needle does not (contype 1): the needle passes through tissue
  when driven, and whether it is where it may be is checked against the top plane instead, in
  planning and verification alike. Its bound (for planning only, never in physics) is the
  half-space below the top face: a plane, which never says an instrument is further than it is.
  Loads on its own; the scene copies the marked parts.
-->
<mujoco model="tissue_pad">
  <asset>
    <!-- BEGIN ASSETS -->
    <texture name="tissue_pad" type="2d" builtin="gradient" width="256" height="256"
             rgb1="0.9 0.64 0.5" rgb2="0.78 0.48 0.38" mark="random" random="0.12"
             markrgb="0.6 0.22 0.2"/>
    <material name="tissue_pad" texture="tissue_pad" texrepeat="4 4" specular="0.25"
              shininess="0.4" reflectance="0"/>
    <!-- END ASSETS -->
  </asset>
  <worldbody>
    <!-- BEGIN BODY -->
    <body name="tissue_pad">
      <geom name="tissue_pad" type="box" pos="0 0.01 -0.035" size="0.04 0.04 0.005"
            material="tissue_pad" contype="0" conaffinity="2" condim="3" group="2"/>
      <geom name="tissue_pad_bound" type="plane" pos="0 0.01 -0.03" size="0.04 0.04 0.001"
            contype="0" conaffinity="0" group="3" rgba="1 1 0 0.3"/>
    </body>
    <!-- END BODY -->
  </worldbody>
</mujoco>
