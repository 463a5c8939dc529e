<!--
  The endoscope: a rigid 6 mm-radius column from its port at (0, -0.1299, 0.075), 60 deg from
  vertical, toward the workspace centre, its tip 0.08 m from the origin; the camera "endoscope"
  sits at the tip and looks along the column, between the stereo pair "endoscope_left" and
  "endoscope_right". The capsule segment stops one radius short of 0.08 m so that its rounded
  end is the tip. Loads on its own; the scene copies the marked part.
-->
<mujoco model="endoscope">
  <compiler angle="radian" autolimits="true"/>
  <worldbody>
    <light directional="true" pos="0 0 1" dir="0 0 -1"/>
    <!-- BEGIN BODY -->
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
    <!-- END BODY -->
  </worldbody>
</mujoco>
