<!--
  A tennis ball (ITF rules: 65.4 to 68.6 mm, 56.0 to 59.4 g): 67 mm diameter, 58 g.

  Frame: origin at the ball's centre.

  Mass distribution: a hollow rubber core under its felt, as a thick spherical shell of
  outer radius R = 33.5 mm and inner radius r = 30.0 mm (about 3.5 mm of rubber and felt):
  I = 2/5 m (R^5 - r^5) / (R^3 - r^3) = 3.918e-5 kg m^2 about every axis.
  tests/test_grasp.py recomputes it.

  Contact (the "object" class): condim 4 (torsional friction, so the ball cannot spin in
  place about a contact normal); friction 0.6, felt on PA12. MuJoCo takes the larger
  friction of the two geoms in contact, so the hand's pads (mu 1) govern hand-ball contacts.
  solref 5 ms, critically damped, as the can and the phone (a pressurised ball is stiff at
  the few newtons of a child hand's grip).
-->
<mujoco model="tennis_ball">
  <default>
    <default class="object">
      <geom condim="4" friction="0.6 0.005 0.0001" solref="0.005 1" solimp="0.95 0.99 0.001"/>
      <default class="visual">
        <geom contype="0" conaffinity="0" group="2" density="0"/>
      </default>
    </default>
  </default>
  <asset>
    <material name="felt" rgba="0.8 0.9 0.15 1" specular="0.05" shininess="0.1"/>
  </asset>
  <worldbody>
    <body name="object" childclass="object">
      <inertial pos="0 0 0" mass="0.058" diaginertia="3.918e-5 3.918e-5 3.918e-5"/>
      <geom name="collision" type="sphere" size="0.0335" density="0" group="3"
            rgba="0.8 0.9 0.1 0.3"/>
      <geom name="felt" class="visual" type="sphere" size="0.0335" material="felt"/>
      <site name="center" pos="0 0 0" size="0.002" group="4"/>
    </body>
  </worldbody>
</mujoco>
