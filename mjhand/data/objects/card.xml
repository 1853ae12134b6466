<!--
  A payment card (ISO/IEC 7810 ID-1): 85.60 x 53.98 x 0.76 mm, 5 g.

  Frame: origin at the card's centre, x along its length, y across, z normal to its faces.

  Mass distribution: uniform PVC, as the explicit <inertial> of a solid box:
  I = m (b^2 + c^2) / 12 about each axis: Ixx = 1.215e-6, Iyy = 3.053e-6,
  Izz = 4.268e-6 kg m^2. tests/test_grasp.py recomputes them.

  Contact (the "object" class): condim 4 (torsional friction: a pinched card would otherwise
  pivot freely about the pinch axis); friction 0.4, PVC on PA12. MuJoCo takes the larger
  friction of the two geoms in contact, so the thumb's pad (mu 1) governs its contact.
  solref 5 ms, critically damped. The collision box has the card's real thickness; the
  hand's contacts sink a few tenths of a mm into it under load, less than its half-thickness.
-->
<mujoco model="card">
  <default>
    <default class="object">
      <geom condim="4" friction="0.4 0.005 0.0001" solref="0.005 1" solimp="0.95 0.99 0.001"/>
      <default class="visual">
        <geom contype="0" conaffinity="0" group="2" density="0"/>
      </default>
    </default>
  </default>
  <asset>
    <material name="pvc" rgba="0.1 0.45 0.3 1" specular="0.5" shininess="0.6"/>
  </asset>
  <worldbody>
    <body name="object" childclass="object">
      <inertial pos="0 0 0" mass="0.005" diaginertia="1.215e-6 3.053e-6 4.268e-6"/>
      <geom name="collision" type="box" size="0.0428 0.02699 0.00038" density="0" group="3"
            rgba="0.1 0.5 0.3 0.3"/>
      <geom name="face" class="visual" type="box" size="0.0428 0.02699 0.00038" material="pvc"/>
      <site name="center" pos="0 0 0" size="0.002" group="4"/>
    </body>
  </worldbody>
</mujoco>
