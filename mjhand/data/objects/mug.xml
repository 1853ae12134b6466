<!--
  A ceramic mug: 80 mm diameter, 95 mm tall, 0.300 kg, with a four-finger handle
  (inner opening 25 mm from the wall to the bar, 70 mm between the arms).

  Frame: origin at the body's geometric centre, z along its axis (the rim at +z), the
  handle in the x-z plane at +x.

  Mass distribution, as the explicit <inertial> below (the geoms carry no mass): uniform
  stoneware (2366 kg/m^3, from the 300 g over the volume; stoneware is 2.3 to 2.5 g/cm^3),
  split by volume into
    wall     214.69 g: a hollow cylinder r 36..40 mm, 95 mm tall, centred;
    bottom    57.81 g: a solid disc r 36 mm, 6 mm thick, its centre at z = -44.5 mm;
    bar       14.87 g: the handle's outer bar, a rod r 5 mm, 80 mm long, along z at x = 70 mm;
    arms   2 x 6.32 g: rods r 5 mm, 34 mm long, along x from the wall (x 36 mm) to the bar,
                       at z = +-40 mm.
  (The handle's capsules are counted as rods of their length between the centres of the
  parts they join.) Total 0.300 kg, centre of mass at x = 5.70 mm, z = -8.57 mm; about it
  Ixx = 4.5661e-4, Iyy = 5.5635e-4, Izz = 4.4841e-4, Ixz = -1.4667e-5 kg m^2 (Ixy = Iyz = 0,
  the mug symmetric about its x-z plane). tests/test_grasp.py recomputes them from the parts.

  Contact (the "object" class): condim 4 (torsional friction); friction 0.5, glazed ceramic
  on PA12. MuJoCo takes the larger friction of the two geoms in contact, so the hand's pads
  (mu 1) govern their contacts. solref 5 ms, critically damped. The body's collision geom is
  a solid cylinder (the hand touches only its outside); the handle is three capsules.
-->
<mujoco model="mug">
  <default>
    <default class="object">
      <geom condim="4" friction="0.5 0.005 0.0001" solref="0.005 1" solimp="0.95 0.99 0.001"/>
      <default class="visual">
        <geom contype="0" conaffinity="0" group="2" density="0"/>
      </default>
    </default>
  </default>
  <asset>
    <material name="glaze" rgba="0.85 0.82 0.75 1" specular="0.6" shininess="0.7"/>
  </asset>
  <worldbody>
    <body name="object" childclass="object">
      <inertial pos="0.005702 0 -0.008574" mass="0.3"
                fullinertia="4.5661e-4 5.5635e-4 4.4841e-4 0 -1.4667e-5 0"/>
      <geom name="collision" type="cylinder" size="0.040 0.0475" density="0" group="3"
            rgba="0.85 0.82 0.75 0.3"/>
      <geom name="handle_bar" type="capsule" size="0.005 0.040" pos="0.070 0 0" density="0"
            group="3" rgba="0.85 0.82 0.75 0.3"/>
      <geom name="handle_top" type="capsule" fromto="0.036 0 0.040 0.070 0 0.040" size="0.005"
            density="0" group="3" rgba="0.85 0.82 0.75 0.3"/>
      <geom name="handle_bottom" type="capsule" fromto="0.036 0 -0.040 0.070 0 -0.040"
            size="0.005" density="0" group="3" rgba="0.85 0.82 0.75 0.3"/>
      <geom name="body" class="visual" type="cylinder" size="0.040 0.0475" material="glaze"/>
      <geom name="bar" class="visual" type="capsule" size="0.005 0.040" pos="0.070 0 0"
            material="glaze"/>
      <geom name="top" class="visual" type="capsule" fromto="0.036 0 0.040 0.070 0 0.040"
            size="0.005" material="glaze"/>
      <geom name="bottom" class="visual" type="capsule" fromto="0.036 0 -0.040 0.070 0 -0.040"
            size="0.005" material="glaze"/>
      <site name="center" pos="0 0 0" size="0.002" group="4"/>
    </body>
  </worldbody>
</mujoco>
