<!--
  A full 330 ml soda can (design-method section 7): 66 mm diameter, 115 mm tall, 0.345 kg.

  Frame: origin at the can's geometric centre, z along its axis (the lid at +z).

  Mass distribution, as the explicit <inertial> below (the geoms carry no mass):
    aluminium shell  15 g: a thin wall, r = 33 mm, h = 115 mm, split by area into the side
                     wall (11.66 g) and two ends (1.67 g each); symmetric about the centre.
    liquid          330 g: a solid cylinder r = 32.9 mm filling 330 ml from the bottom, so
                     97.0 mm high; its centre sits 9.0 mm below the can's centre. It is
                     treated as rigid: no sloshing, an upper bound on the rotational inertia
                     about the axis (a real liquid barely spins with the can).
    total 0.345 kg, centre of mass 8.59 mm below the geometric centre;
    Ixx = Iyy = sum(parts about the COM) = 3.806e-4 kg m^2, Izz = 1.931e-4 kg m^2.
  tests/test_grasp.py recomputes these from the parts.

  Contact (the "object" class): condim 4 adds torsional friction so the can cannot spin in
  place about a contact normal; friction 0.3 is aluminium on PA12 or a table. MuJoCo takes the
  larger friction of the two geoms in contact, so the hand's pads (mu 1, set in the grasp
  scene) govern hand-can contacts. solref 5 ms (time constant, critically damped): stiff
  like thin aluminium, still 2.5x the 2 ms timestep as MuJoCo needs to stay stable.
-->
<mujoco model="can">
  <default>
    <default class="object">
      <geom condim="4" friction="0.3 0.005 0.0001" solref="0.005 1" solimp="0.95 0.99 0.001"/>
      <default class="visual">
        <geom contype="0" conaffinity="0" group="2" density="0"/>
      </default>
    </default>
  </default>
  <asset>
    <material name="aluminium" rgba="0.78 0.79 0.8 1" specular="0.8" shininess="0.8"/>
    <material name="label" rgba="0.8 0.08 0.1 1" specular="0.5" shininess="0.6"/>
  </asset>
  <worldbody>
    <body name="object" childclass="object">
      <inertial pos="0 0 -0.008587" mass="0.345" diaginertia="3.806e-4 3.806e-4 1.931e-4"/>
      <geom name="collision" type="cylinder" size="0.033 0.0575" density="0" group="3"
            rgba="0.8 0.1 0.1 0.3"/>
      <geom name="label" class="visual" type="cylinder" size="0.0331 0.045" material="label"/>
      <geom name="shell" class="visual" type="cylinder" size="0.033 0.0575" material="aluminium"/>
      <site name="center" pos="0 0 0" size="0.002" group="4"/>
    </body>
  </worldbody>
</mujoco>
