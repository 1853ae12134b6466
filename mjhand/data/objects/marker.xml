<!--
  A marker pen: 12 mm diameter, 130 mm long, 15 g.

  Frame: origin at the pen's centre, z along its axis (the cap at +z).

  Mass distribution: uniform (ink reservoir and barrel along the whole length), a solid
  cylinder r = 6 mm, h = 130 mm: Ixx = Iyy = m (3 r^2 + h^2) / 12 = 2.126e-5,
  Izz = m r^2 / 2 = 2.700e-7 kg m^2. tests/test_grasp.py recomputes them.

  Contact (the "object" class): condim 4 (torsional friction); friction 0.4, a
  polypropylene barrel on PA12. MuJoCo takes the larger friction of the two geoms in
  contact, so the hand's pads (mu 1) govern hand-pen contacts. solref 5 ms, critically
  damped. The collision geom is a cylinder (flat ends), the barrel's shape.
-->
<mujoco model="marker">
  <default>
    <default class="object">
      <geom condim="4" friction="0.4 0.005 0.0001" solref="0.005 1" solimp="0.95 0.99 0.001"/>
      <default class="visual">
        <geom contype="0" conaffinity="0" group="2" density="0"/>
      </default>
    </default>
  </default>
  <asset>
    <material name="barrel" rgba="0.92 0.92 0.9 1" specular="0.3" shininess="0.5"/>
    <material name="cap" rgba="0.1 0.3 0.8 1" specular="0.3" shininess="0.5"/>
  </asset>
  <worldbody>
    <body name="object" childclass="object">
      <inertial pos="0 0 0" mass="0.015" diaginertia="2.126e-5 2.126e-5 2.700e-7"/>
      <geom name="collision" type="cylinder" size="0.006 0.065" density="0" group="3"
            rgba="0.9 0.9 0.9 0.3"/>
      <geom name="barrel" class="visual" type="cylinder" size="0.006 0.047" pos="0 0 -0.018"
            material="barrel"/>
      <geom name="cap" class="visual" type="cylinder" size="0.0061 0.018" pos="0 0 0.047"
            material="cap"/>
      <site name="center" pos="0 0 0" size="0.002" group="4"/>
    </body>
  </worldbody>
</mujoco>
