<!--
  A smartphone of the paper's era (design-method section 7): 138.1 x 67.0 x 6.9 mm, 129 g.

  Frame: origin at the phone's centre, x along its length, y across, z out of the screen.

  Mass distribution: uniform (battery, board and glass spread over the whole footprint), as
  the explicit <inertial> of a solid box: I = m (b^2 + c^2) / 12 about each axis:
  Ixx = 4.877e-5, Iyy = 2.055e-4, Izz = 2.533e-4 kg m^2. tests/test_grasp.py recomputes them.

  Contact (the "object" class): condim 4 (torsional friction, so a pinched phone cannot
  pivot freely about the pinch axis); friction 0.3 is glass or anodised aluminium on PA12.
  MuJoCo takes the larger friction of the two geoms in contact, so the hand's pads (mu 1,
  set in the grasp scene) govern hand-phone contacts. solref 5 ms, critically damped: a
  rigid body, still 2.5x the 2 ms timestep.
-->
<mujoco model="phone">
  <default>
    <default class="object">
      <geom condim="4" friction="0.3 0.005 0.0001" solref="0.005 1" solimp="0.95 0.99 0.001"/>
      <default class="visual">
        <geom contype="0" conaffinity="0" group="2" density="0"/>
      </default>
    </default>
  </default>
  <asset>
    <material name="body" rgba="0.15 0.15 0.17 1" specular="0.6" shininess="0.7"/>
    <material name="screen" rgba="0.1 0.25 0.45 1" specular="0.9" shininess="0.9"/>
  </asset>
  <worldbody>
    <body name="object" childclass="object">
      <inertial pos="0 0 0" mass="0.129" diaginertia="4.877e-5 2.055e-4 2.533e-4"/>
      <geom name="collision" type="box" size="0.06905 0.0335 0.00345" density="0" group="3"
            rgba="0.2 0.2 0.6 0.3"/>
      <geom name="case" class="visual" type="box" size="0.06905 0.0335 0.00345" material="body"/>
      <geom name="screen" class="visual" type="box" size="0.064 0.0305 0.0002" pos="0 0 0.00345"
            material="screen"/>
      <site name="center" pos="0 0 0" size="0.002" group="4"/>
    </body>
  </worldbody>
</mujoco>
