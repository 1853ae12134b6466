<mujoco model="child_hand">
  <compiler autolimits="true" angle="radian"/>
  <option timestep="0.002" impratio="10" integrator="implicitfast" cone="elliptic"/>
  <default>
    <default class="/">
      <default class="child_hand">
        <joint type="hinge" armature="0.0001" damping="0.02"/>
        <geom density="930"/>
        <site group="4" size="0.0015" rgba="1 0.3 0.1 1"/>
        <equality solref="0.004 1"/>
        <position kp="2"/>
        <default class="visual">
          <geom contype="0" conaffinity="0" group="2" density="0"/>
        </default>
        <default class="collision">
          <geom type="capsule" condim="3" group="3" friction="1 0.005 0.0001" rgba="0.55 0.25 0.75 0.4"/>
          <default class="palm_collision">
            <geom type="box" density="372"/>
          </default>
        </default>
        <default class="lumped_mass">
          <geom type="box" contype="0" conaffinity="0" group="5" rgba="0.2 0.2 0.8 0.5"/>
        </default>
        <default class="range_0_90">
          <joint range="0 1.570796327"/>
          <position ctrlrange="0 1.570796327"/>
        </default>
      </default>
    </default>
  </default>
  <asset>
    <material name="shell" class="/" specular="0.3" shininess="0.4" rgba="0.92 0.92 0.9 1"/>
    <material name="palm" class="/" specular="0.3" shininess="0.4" rgba="0.85 0.86 0.88 1"/>
    <material name="joint" class="/" specular="0.3" shininess="0.4" rgba="0.25 0.27 0.3 1"/>
    <material name="pad" class="/" specular="0.3" shininess="0.4" rgba="0.12 0.12 0.13 1"/>
    <mesh name="palm_index" class="/" vertex="0.04636061377 0.00905 -0.0104 0.0518 0.00905 -0.0104 0.0518 0.01448938623 -0.0104 0.04636061377 0.00905 0.01 0.0518 0.00905 0.01 0.0518 0.01448938623 0.01"/>
    <mesh name="palm_index_thenar" class="/" vertex="0 0.00905 -0.0104 0.02732087461 0.00905 -0.0104 0.01077087461 0.0256 -0.0104 0 0.0256 -0.0104 0 0.00905 0.01 0.02732087461 0.00905 0.01 0.01077087461 0.0256 0.01 0 0.0256 0.01"/>
    <mesh name="palm_index_web0" class="/" vertex="0.03248502884 0.00905 -0.002316213704 0.04636061377 0.00905 -0.002316213704 0.0518 0.01448938623 -0.002316213704 0.0518 0.0256 -0.002316213704 0.04903502884 0.0256 -0.002316213704 0.03248502884 0.00905 0.01 0.04636061377 0.00905 0.01 0.0518 0.01448938623 0.01 0.0518 0.0256 0.01 0.04903502884 0.0256 0.01"/>
    <mesh name="palm_index_web1" class="/" vertex="0.02732087461 0.00905 -0.002316213704 0.03248502884 0.00905 -0.002316213704 0.03377888886 0.01034386002 -0.002316213704 0.01852274888 0.0256 -0.002316213704 0.01077087461 0.0256 -0.002316213704 0.02732087461 0.00905 0.01 0.03248502884 0.00905 0.01 0.03377888886 0.01034386002 0.01 0.01852274888 0.0256 0.01 0.01077087461 0.0256 0.01"/>
    <mesh name="palm_middle" class="/" vertex="0.02871061377 -0.0086 -0.0104 0.053 -0.0086 -0.0104 0.053 0.00905 -0.0104 0.04636061377 0.00905 -0.0104 0.02871061377 -0.0086 0.01 0.053 -0.0086 0.01 0.053 0.00905 0.01 0.04636061377 0.00905 0.01"/>
    <mesh name="palm_middle_thenar" class="/" vertex="0 -0.0086 -0.0104 0.02871061377 -0.0086 -0.0104 0.03684074419 -0.000469869583 -0.0104 0.02732087461 0.00905 -0.0104 0 0.00905 -0.0104 0 -0.0086 0.01 0.02871061377 -0.0086 0.01 0.03684074419 -0.000469869583 0.01 0.02732087461 0.00905 0.01 0 0.00905 0.01"/>
    <mesh name="palm_middle_web0" class="/" vertex="0.03684074419 -0.000469869583 -0.002316213704 0.04636061377 0.00905 -0.002316213704 0.03248502884 0.00905 -0.002316213704 0.02990295173 0.006467922882 -0.002316213704 0.03684074419 -0.000469869583 0.01 0.04636061377 0.00905 0.01 0.03248502884 0.00905 0.01 0.02990295173 0.006467922882 0.01"/>
    <mesh name="palm_middle_web1" class="/" vertex="0.03248502884 0.00905 -0.002316213704 0.02732087461 0.00905 -0.002316213704 0.02990295173 0.006467922882 -0.002316213704 0.03248502884 0.00905 0.01 0.02732087461 0.00905 0.01 0.02990295173 0.006467922882 0.01"/>
  </asset>
  <worldbody>
    <body name="palm" childclass="child_hand" pos="0 0 0.1" xyaxes="0 0 1 1 0 0">
      <geom name="palm_index_collision" class="palm_collision" type="mesh" mesh="palm_index"/>
      <geom name="palm_index_visual" class="visual" type="mesh" material="palm" mesh="palm_index"/>
      <geom name="palm_index_thenar_collision" class="palm_collision" type="mesh" mesh="palm_index_thenar"/>
      <geom name="palm_index_thenar_visual" class="visual" type="mesh" material="palm" mesh="palm_index_thenar"/>
      <geom name="palm_index_web0_collision" class="palm_collision" type="mesh" mesh="palm_index_web0"/>
      <geom name="palm_index_web0_visual" class="visual" type="mesh" material="palm" mesh="palm_index_web0"/>
      <geom name="palm_index_web1_collision" class="palm_collision" type="mesh" mesh="palm_index_web1"/>
      <geom name="palm_index_web1_visual" class="visual" type="mesh" material="palm" mesh="palm_index_web1"/>
      <geom name="palm_middle_collision" class="palm_collision" type="mesh" mesh="palm_middle"/>
      <geom name="palm_middle_visual" class="visual" type="mesh" material="palm" mesh="palm_middle"/>
      <geom name="palm_middle_thenar_collision" class="palm_collision" type="mesh" mesh="palm_middle_thenar"/>
      <geom name="palm_middle_thenar_visual" class="visual" type="mesh" material="palm" mesh="palm_middle_thenar"/>
      <geom name="palm_middle_web0_collision" class="palm_collision" type="mesh" mesh="palm_middle_web0"/>
      <geom name="palm_middle_web0_visual" class="visual" type="mesh" material="palm" mesh="palm_middle_web0"/>
      <geom name="palm_middle_web1_collision" class="palm_collision" type="mesh" mesh="palm_middle_web1"/>
      <geom name="palm_middle_web1_visual" class="visual" type="mesh" material="palm" mesh="palm_middle_web1"/>
      <geom name="palm_ring_collision" class="palm_collision" type="box" size="0.0243 0.007775 0.0102" pos="0.0243 -0.016375 -0.0002"/>
      <geom name="palm_ring_visual" class="visual" type="box" size="0.0243 0.007775 0.0102" material="palm" pos="0.0243 -0.016375 -0.0002"/>
      <geom name="palm_little_collision" class="palm_collision" type="box" size="0.0198 0.006725 0.0102" pos="0.0198 -0.030875 -0.0002"/>
      <geom name="palm_little_visual" class="visual" type="box" size="0.0198 0.006725 0.0102" material="palm" pos="0.0198 -0.030875 -0.0002"/>
      <geom name="wrist_visual" class="visual" type="cylinder" size="0.01632 0.01" material="joint" pos="-0.01 -0.006 0" zaxis="1 0 0"/>
      <geom name="motors_fingers" class="lumped_mass" size="0.013 0.02 0.006" mass="0.042" pos="0.0266 -0.006 -0.0002"/>
      <geom name="motors_thumb" class="lumped_mass" size="0.013 0.015 0.006" mass="0.0315" pos="0.013 -0.006 -0.0002"/>
      <geom name="electronics" class="lumped_mass" size="0.01584 0.02 0.001" mass="0.025" pos="0.0198 -0.006 0.008"/>
      <site name="palm_center" pos="0.0265 -0.006 -0.0104"/>
      <site name="palm_crease_target" pos="0.0331 -0.02415 -0.0104"/>
      <camera name="front" fovy="45" pos="0.06375 0.006842216549 -0.205136158" xyaxes="0 1 0 1 0 0"/>
      <camera name="palm" fovy="45" pos="0.001371129511 0.03519624859 -0.1292555601" xyaxes="0 0.9701425001 0.242535625 0.8822631571 0.1141752321 -0.4567009284"/>
      <camera name="side" fovy="45" pos="0.06375 0.1959027644 -0.02529245936" xyaxes="0 0.04993761694 0.9987523389 1 0 0"/>
      <camera name="back" fovy="45" pos="0.06375 0.006842216549 0.1734572941" xyaxes="0 -1 0 1 0 0"/>
      <camera name="perspective" fovy="45" pos="0.01658928765 0.1640445911 -0.1101608567" xyaxes="0 0.5144957554 0.8574929257 0.9684683962 0.2136327345 -0.1281796407"/>
      <camera name="radial_up" fovy="45" pos="0.06375 0.006842216549 -0.205136158" xyaxes="-1 0 0 0 1 0"/>
      <body name="index_proximal" pos="0.0593 0.0181 -0.0018" xyaxes="0.9924822049 0.1223890226 0 -0.1223890226 0.9924822049 0">
        <joint name="index_mcp" class="range_0_90" axis="0 1 0"/>
        <geom name="index_proximal_collision" class="collision" size="0.0075" fromto="0 0 0 0.0264 0 0"/>
        <geom name="index_proximal_visual" class="visual" type="capsule" size="0.00735" material="shell" fromto="0 0 0 0.0264 0 0"/>
        <geom name="index_proximal_axle_visual" class="visual" type="cylinder" size="0.003375" material="joint" fromto="0 -0.00765 0 0 0.00765 0"/>
        <site name="index_mcp_target" pos="0 0 -0.0075"/>
        <body name="index_middle" pos="0.0264 0 0">
          <joint name="index_pip" class="range_0_90" axis="0 1 0"/>
          <geom name="index_middle_collision" class="collision" size="0.007" fromto="0 0 0 0.0171 0 0"/>
          <geom name="index_middle_visual" class="visual" type="capsule" size="0.00686" material="shell" fromto="0 0 0 0.0171 0 0"/>
          <geom name="index_middle_axle_visual" class="visual" type="cylinder" size="0.00315" material="joint" fromto="0 -0.00714 0 0 0.00714 0"/>
          <site name="index_middle_lateral_target" pos="0.00855 0.007 0"/>
          <body name="index_distal" pos="0.0171 0 0">
            <joint name="index_dip" class="range_0_90" axis="0 1 0"/>
            <geom name="index_distal_collision" class="collision" size="0.0065" fromto="0 0 0 0.0103 0 0"/>
            <geom name="index_distal_visual" class="visual" type="capsule" size="0.00637" material="shell" fromto="0 0 0 0.0103 0 0"/>
            <geom name="index_distal_axle_visual" class="visual" type="cylinder" size="0.002925" material="joint" fromto="0 -0.00663 0 0 0.00663 0"/>
            <geom name="index_distal_pad_visual" class="visual" type="ellipsoid" size="0.004875 0.004875 0.00468" material="pad" pos="0.0103 0 -0.002275" zaxis="0 0 -1"/>
            <site name="index_tip_target" pos="0.0103 0 -0.0065"/>
            <site name="index_tip" pos="0.0168 0 0"/>
            <site name="index_nail" pos="0.0103 0 0.0065"/>
            <site name="index_distal_lateral_target" pos="0.00515 0.0065 0"/>
          </body>
        </body>
      </body>
      <body name="middle_proximal" pos="0.0605 0 0">
        <joint name="middle_mcp" class="range_0_90" axis="0 1 0"/>
        <geom name="middle_proximal_collision" class="collision" size="0.0075" fromto="0 0 0 0.0297 0 0"/>
        <geom name="middle_proximal_visual" class="visual" type="capsule" size="0.00735" material="shell" fromto="0 0 0 0.0297 0 0"/>
        <geom name="middle_proximal_axle_visual" class="visual" type="cylinder" size="0.003375" material="joint" fromto="0 -0.00765 0 0 0.00765 0"/>
        <site name="middle_mcp_target" pos="0 0 -0.0075"/>
        <body name="middle_middle" pos="0.0297 0 0">
          <joint name="middle_pip" class="range_0_90" axis="0 1 0"/>
          <geom name="middle_middle_collision" class="collision" size="0.007" fromto="0 0 0 0.0191 0 0"/>
          <geom name="middle_middle_visual" class="visual" type="capsule" size="0.00686" material="shell" fromto="0 0 0 0.0191 0 0"/>
          <geom name="middle_middle_axle_visual" class="visual" type="cylinder" size="0.00315" material="joint" fromto="0 -0.00714 0 0 0.00714 0"/>
          <body name="middle_distal" pos="0.0191 0 0">
            <joint name="middle_dip" class="range_0_90" axis="0 1 0"/>
            <geom name="middle_distal_collision" class="collision" size="0.0065" fromto="0 0 0 0.0117 0 0"/>
            <geom name="middle_distal_visual" class="visual" type="capsule" size="0.00637" material="shell" fromto="0 0 0 0.0117 0 0"/>
            <geom name="middle_distal_axle_visual" class="visual" type="cylinder" size="0.002925" material="joint" fromto="0 -0.00663 0 0 0.00663 0"/>
            <geom name="middle_distal_pad_visual" class="visual" type="ellipsoid" size="0.004875 0.004875 0.00468" material="pad" pos="0.0117 0 -0.002275" zaxis="0 0 -1"/>
            <site name="middle_tip_target" pos="0.0117 0 -0.0065"/>
            <site name="middle_tip" pos="0.0182 0 0"/>
            <site name="middle_nail" pos="0.0117 0 0.0065"/>
          </body>
        </body>
      </body>
      <body name="ring_proximal" pos="0.0561 -0.0172 -0.0027" xyaxes="0.9960410654 -0.08889429687 0 0.08889429687 0.9960410654 0">
        <joint name="ring_mcp" class="range_0_90" axis="0 1 0"/>
        <geom name="ring_proximal_collision" class="collision" size="0.0075" fromto="0 0 0 0.0269 0 0"/>
        <geom name="ring_proximal_visual" class="visual" type="capsule" size="0.00735" material="shell" fromto="0 0 0 0.0269 0 0"/>
        <geom name="ring_proximal_axle_visual" class="visual" type="cylinder" size="0.003375" material="joint" fromto="0 -0.00765 0 0 0.00765 0"/>
        <site name="ring_mcp_target" pos="0 0 -0.0075"/>
        <body name="ring_middle" pos="0.0269 0 0">
          <joint name="ring_pip" class="range_0_90" axis="0 1 0"/>
          <geom name="ring_middle_collision" class="collision" size="0.007" fromto="0 0 0 0.0185 0 0"/>
          <geom name="ring_middle_visual" class="visual" type="capsule" size="0.00686" material="shell" fromto="0 0 0 0.0185 0 0"/>
          <geom name="ring_middle_axle_visual" class="visual" type="cylinder" size="0.00315" material="joint" fromto="0 -0.00714 0 0 0.00714 0"/>
          <body name="ring_distal" pos="0.0185 0 0">
            <joint name="ring_dip" class="range_0_90" axis="0 1 0"/>
            <geom name="ring_distal_collision" class="collision" size="0.0065" fromto="0 0 0 0.0116 0 0"/>
            <geom name="ring_distal_visual" class="visual" type="capsule" size="0.00637" material="shell" fromto="0 0 0 0.0116 0 0"/>
            <geom name="ring_distal_axle_visual" class="visual" type="cylinder" size="0.002925" material="joint" fromto="0 -0.00663 0 0 0.00663 0"/>
            <geom name="ring_distal_pad_visual" class="visual" type="ellipsoid" size="0.004875 0.004875 0.00468" material="pad" pos="0.0116 0 -0.002275" zaxis="0 0 -1"/>
            <site name="ring_tip_target" pos="0.0116 0 -0.0065"/>
            <site name="ring_tip" pos="0.0181 0 0"/>
            <site name="ring_nail" pos="0.0116 0 0.0065"/>
          </body>
        </body>
      </body>
      <body name="little_proximal" pos="0.0461 -0.0311 -0.0068" xyaxes="0.9919608375 -0.1265452365 0 0.1265452365 0.9919608375 0">
        <joint name="little_mcp" class="range_0_90" axis="0 1 0"/>
        <geom name="little_proximal_collision" class="collision" size="0.0065" fromto="0 0 0 0.0214 0 0"/>
        <geom name="little_proximal_visual" class="visual" type="capsule" size="0.00637" material="shell" fromto="0 0 0 0.0214 0 0"/>
        <geom name="little_proximal_axle_visual" class="visual" type="cylinder" size="0.002925" material="joint" fromto="0 -0.00663 0 0 0.00663 0"/>
        <site name="little_mcp_target" pos="0 0 -0.0065"/>
        <body name="little_middle" pos="0.0214 0 0">
          <joint name="little_pip" class="range_0_90" axis="0 1 0"/>
          <geom name="little_middle_collision" class="collision" size="0.006" fromto="0 0 0 0.0131 0 0"/>
          <geom name="little_middle_visual" class="visual" type="capsule" size="0.00588" material="shell" fromto="0 0 0 0.0131 0 0"/>
          <geom name="little_middle_axle_visual" class="visual" type="cylinder" size="0.0027" material="joint" fromto="0 -0.00612 0 0 0.00612 0"/>
          <body name="little_distal" pos="0.0131 0 0">
            <joint name="little_dip" class="range_0_90" axis="0 1 0"/>
            <geom name="little_distal_collision" class="collision" size="0.0055" fromto="0 0 0 0.0102 0 0"/>
            <geom name="little_distal_visual" class="visual" type="capsule" size="0.00539" material="shell" fromto="0 0 0 0.0102 0 0"/>
            <geom name="little_distal_axle_visual" class="visual" type="cylinder" size="0.002475" material="joint" fromto="0 -0.00561 0 0 0.00561 0"/>
            <geom name="little_distal_pad_visual" class="visual" type="ellipsoid" size="0.004125 0.004125 0.00396" material="pad" pos="0.0102 0 -0.001925" zaxis="0 0 -1"/>
            <site name="little_tip_target" pos="0.0102 0 -0.0055"/>
            <site name="little_tip" pos="0.0157 0 0"/>
            <site name="little_nail" pos="0.0102 0 0.0055"/>
          </body>
        </body>
      </body>
      <body name="thumb_metacarpal" pos="0.012 0.002 -0.005" xyaxes="0.7071067812 0.7071067812 0 -0.7071067812 0.7071067812 0">
        <joint name="thumb_cmc_abd" class="range_0_90" axis="0.2379023433 -0.4775047034 -0.8458083313"/>
        <joint name="thumb_cmc_flex" class="range_0_90" axis="-0.1262014488 0.8482097375 -0.5144059054"/>
        <geom name="thumb_metacarpal_collision" class="collision" size="0.0125" fromto="0 0 0 0.0308 0 0"/>
        <geom name="thumb_metacarpal_visual" class="visual" type="capsule" size="0.01225" material="shell" fromto="0 0 0 0.0308 0 0"/>
        <geom name="thumb_metacarpal_axle_visual" class="visual" type="cylinder" size="0.005625" material="joint" fromto="0.001609068472 -0.01081467415 0.006558675294 -0.001609068472 0.01081467415 -0.006558675294"/>
        <body name="thumb_proximal" pos="0.0308 0 0">
          <joint name="thumb_mcp" class="range_0_90" axis="0.3103179695 -0.8471490556 0.4313249766"/>
          <geom name="thumb_proximal_collision" class="collision" size="0.008" fromto="0 0 0 0.0226 0 0"/>
          <geom name="thumb_proximal_visual" class="visual" type="capsule" size="0.00784" material="shell" fromto="0 0 0 0.0226 0 0"/>
          <geom name="thumb_proximal_axle_visual" class="visual" type="cylinder" size="0.0036" material="joint" fromto="-0.002532194631 0.006912736294 -0.003519611809 0.002532194631 -0.006912736294 0.003519611809"/>
          <body name="thumb_distal" pos="0.0226 0 0">
            <joint name="thumb_ip" class="range_0_90" axis="0.3103179695 -0.8471490556 0.4313249766"/>
            <geom name="thumb_distal_collision" class="collision" size="0.008" fromto="0 0 0 0.0127 0 0"/>
            <geom name="thumb_distal_visual" class="visual" type="capsule" size="0.00784" material="shell" fromto="0 0 0 0.0127 0 0"/>
            <geom name="thumb_distal_axle_visual" class="visual" type="cylinder" size="0.0036" material="joint" fromto="-0.002532194631 0.006912736294 -0.003519611809 0.002532194631 -0.006912736294 0.003519611809"/>
            <geom name="thumb_distal_pad_visual" class="visual" type="ellipsoid" size="0.006 0.006 0.00576" material="pad" pos="0.01533113934 0.0004345117445 0.0008534080658" zaxis="0.9396926208 0.1551827659 0.3047885949"/>
            <site name="thumb_pulp" pos="0.02021754097 0.001241462127 0.00243830876"/>
            <site name="thumb_tip" pos="0.0207 0 0"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <contact>
    <exclude name="palm_index_proximal" body1="palm" body2="index_proximal"/>
    <exclude name="palm_middle_proximal" body1="palm" body2="middle_proximal"/>
    <exclude name="palm_ring_proximal" body1="palm" body2="ring_proximal"/>
    <exclude name="palm_little_proximal" body1="palm" body2="little_proximal"/>
    <exclude name="palm_thumb_metacarpal" body1="palm" body2="thumb_metacarpal"/>
  </contact>
  <tendon>
    <fixed name="thumb_ip_coupling" class="child_hand">
      <joint joint="thumb_mcp" coef="1"/>
      <joint joint="thumb_ip" coef="-1"/>
    </fixed>
  </tendon>
  <equality>
    <joint name="index_pip_coupling" class="child_hand" joint1="index_pip" joint2="index_mcp" polycoef="0 1 0 0 0"/>
    <joint name="index_dip_coupling" class="child_hand" joint1="index_dip" joint2="index_mcp" polycoef="0 1 0 0 0"/>
    <joint name="middle_pip_coupling" class="child_hand" joint1="middle_pip" joint2="middle_mcp" polycoef="0 1 0 0 0"/>
    <joint name="middle_dip_coupling" class="child_hand" joint1="middle_dip" joint2="middle_mcp" polycoef="0 1 0 0 0"/>
    <joint name="ring_pip_coupling" class="child_hand" joint1="ring_pip" joint2="ring_mcp" polycoef="0 1 0 0 0"/>
    <joint name="ring_dip_coupling" class="child_hand" joint1="ring_dip" joint2="ring_mcp" polycoef="0 1 0 0 0"/>
    <joint name="little_pip_coupling" class="child_hand" joint1="little_pip" joint2="little_mcp" polycoef="0 1 0 0 0"/>
    <joint name="little_dip_coupling" class="child_hand" joint1="little_dip" joint2="little_mcp" polycoef="0 1 0 0 0"/>
    <tendon name="thumb_ip_coupling" class="child_hand" tendon1="thumb_ip_coupling" polycoef="0 0 0 0 0"/>
  </equality>
  <actuator>
    <position name="index" class="range_0_90" forcerange="-0.5 0.5" joint="index_mcp"/>
    <position name="middle" class="range_0_90" forcerange="-0.5 0.5" joint="middle_mcp"/>
    <position name="ring" class="range_0_90" forcerange="-0.5 0.5" joint="ring_mcp"/>
    <position name="little" class="range_0_90" forcerange="-0.5 0.5" joint="little_mcp"/>
    <position name="thumb_abd" class="range_0_90" forcerange="-0.5 0.5" joint="thumb_cmc_abd"/>
    <position name="thumb_flex" class="range_0_90" forcerange="-0.5 0.5" joint="thumb_cmc_flex"/>
    <position name="thumb_curl" class="range_0_90" forcerange="-0.5 0.5" joint="thumb_mcp"/>
  </actuator>
  <keyframe>
    <key name="home" qpos="0 0 0 0 0 0 0 0 0 0 0 0 1.221730476 1.570796327 0.5235987756 0.5235987756" ctrl="0 0 0 0 1.221730476 1.570796327 0.5235987756"/>
  </keyframe>
</mujoco>

