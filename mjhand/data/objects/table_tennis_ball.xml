<!--
  A table-tennis ball (ITTF: 40 mm, 2.7 g).

  Frame: origin at the ball's centre.

  Mass distribution: a thin plastic shell of outer radius R = 20.0 mm and inner radius
  r = 19.6 mm (0.4 mm wall): I = 2/5 m (R^5 - r^5) / (R^3 - r^3) = 7.058e-7 kg m^2 about
  every axis. tests/test_grasp.py recomputes it.

  Contact (the "object" class): condim 4 (torsional friction); friction 0.4, ABS plastic on
  PA12. MuJoCo takes the larger friction of the two geoms in contact, so the hand's pads
  (mu 1) govern hand-ball contacts. solref 5 ms, critically damped; the ball is held by a
  fixture (the person handing it over) until the hand has closed.
-->
<mujoco model="table_tennis_ball">
  <default>
    <default class="object">
      <geom condim="4" friction="0.4 0.005 0.0001" solref="0.005 1" solimp="0.95 0.99 0.001"/>
      <default class="visual">
        <geom contype="0" conaffinity="0" group="2" density="0"/>
      </default>
    </default>
  </default>
  <asset>
    <material name="plastic" rgba="0.95 0.5 0.1 1" specular="0.4" shininess="0.6"/>
  </asset>
  <worldbody>
    <body name="object" childclass="object">
      <inertial pos="0 0 0" mass="0.0027" diaginertia="7.058e-7 7.058e-7 7.058e-7"/>
      <geom name="collision" type="sphere" size="0.020" density="0" group="3"
            rgba="0.9 0.5 0.1 0.3"/>
      <geom name="shell" class="visual" type="sphere" size="0.020" material="plastic"/>
      <site name="center" pos="0 0 0" size="0.002" group="4"/>
    </body>
  </worldbody>
</mujoco>
