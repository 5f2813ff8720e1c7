<?xml version="1.0"?>
<!-- warpgrasp model of the DLR/HIT hand II, written by scripts/make_dlr_hit2.py; see the
     script for sources and simplifications. Units: metres, radians. -->
<robot name="dlr_hit2">
  <link name="palm">
    <collision><origin xyz="0 0 0.05" rpy="0 0 0"/><geometry><box size="0.03 0.09 0.10"/></geometry></collision>
  </link>
  <link name="thumb_base">
  </link>
  <link name="thumb_knuckle">
  </link>
  <link name="thumb_proximal">
    <collision><origin xyz="0.027500 0 0" rpy="0 1.570796327 0"/><geometry><capsule radius="0.009" length="0.055"/></geometry></collision>
  </link>
  <link name="thumb_medial">
    <collision><origin xyz="0.012500 0 0" rpy="0 1.570796327 0"/><geometry><capsule radius="0.0085" length="0.025"/></geometry></collision>
  </link>
  <link name="thumb_distal">
    <collision><origin xyz="0 0.012500 0" rpy="-1.570796327 0 0"/><geometry><capsule radius="0.008" length="0.025"/></geometry></collision>
  </link>
  <joint name="thumb_mount" type="fixed"><parent link="palm"/><child link="thumb_base"/><origin xyz="0.062175930 0.044372912 0.078734808" rpy="0.225810000 -1.083656000 0.411355000"/></joint>
  <joint name="thumb_j0" type="revolute"><parent link="thumb_base"/><child link="thumb_knuckle"/><origin xyz="0.000000000 0.000000000 0.000000000" rpy="0.000000000 -0.000000000 0.000000000"/><axis xyz="0 0 1"/><limit lower="-0.261799388" upper="0.261799388" effort="1.0" velocity="1"/></joint>
  <joint name="thumb_j1" type="revolute"><parent link="thumb_knuckle"/><child link="thumb_proximal"/><origin xyz="0.000000000 0.000000000 0.000000000" rpy="1.570796327 -0.000000000 0.000000000"/><axis xyz="0 0 1"/><limit lower="0.000000000" upper="1.483529864" effort="1.0" velocity="1"/></joint>
  <joint name="thumb_j2" type="revolute"><parent link="thumb_proximal"/><child link="thumb_medial"/><origin xyz="0.055000000 0.000000000 0.000000000" rpy="0.000000000 -0.000000000 0.000000000"/><axis xyz="0 0 1"/><limit lower="0.000000000" upper="1.134464014" effort="0.5" velocity="1"/></joint>
  <joint name="thumb_j3" type="revolute"><parent link="thumb_medial"/><child link="thumb_distal"/><origin xyz="0.025000000 0.000000000 0.000000000" rpy="0.000000000 -0.000000000 -1.570796327"/><axis xyz="0 0 1"/><limit lower="0.000000000" upper="1.134464014" effort="0.25" velocity="1"/><mimic joint="thumb_j2" multiplier="1" offset="0"/></joint>
  <link name="index_base">
  </link>
  <link name="index_knuckle">
  </link>
  <link name="index_proximal">
    <collision><origin xyz="0.027500 0 0" rpy="0 1.570796327 0"/><geometry><capsule radius="0.009" length="0.055"/></geometry></collision>
  </link>
  <link name="index_medial">
    <collision><origin xyz="0.012500 0 0" rpy="0 1.570796327 0"/><geometry><capsule radius="0.0085" length="0.025"/></geometry></collision>
  </link>
  <link name="index_distal">
    <collision><origin xyz="0 0.012500 0" rpy="-1.570796327 0 0"/><geometry><capsule radius="0.008" length="0.025"/></geometry></collision>
  </link>
  <joint name="index_mount" type="fixed"><parent link="palm"/><child link="index_base"/><origin xyz="-0.002529881 0.036800130 0.107783545" rpy="3.054326000 -1.570796327 0.000000000"/></joint>
  <joint name="index_j0" type="revolute"><parent link="index_base"/><child link="index_knuckle"/><origin xyz="0.000000000 0.000000000 0.000000000" rpy="0.000000000 -0.000000000 0.000000000"/><axis xyz="0 0 1"/><limit lower="-0.261799388" upper="0.261799388" effort="1.0" velocity="1"/></joint>
  <joint name="index_j1" type="revolute"><parent link="index_knuckle"/><child link="index_proximal"/><origin xyz="0.000000000 0.000000000 0.000000000" rpy="1.570796327 -0.000000000 0.000000000"/><axis xyz="0 0 1"/><limit lower="0.000000000" upper="1.483529864" effort="1.0" velocity="1"/></joint>
  <joint name="index_j2" type="revolute"><parent link="index_proximal"/><child link="index_medial"/><origin xyz="0.055000000 0.000000000 0.000000000" rpy="0.000000000 -0.000000000 0.000000000"/><axis xyz="0 0 1"/><limit lower="0.000000000" upper="1.134464014" effort="0.5" velocity="1"/></joint>
  <joint name="index_j3" type="revolute"><parent link="index_medial"/><child link="index_distal"/><origin xyz="0.025000000 0.000000000 0.000000000" rpy="0.000000000 -0.000000000 -1.570796327"/><axis xyz="0 0 1"/><limit lower="0.000000000" upper="1.134464014" effort="0.25" velocity="1"/><mimic joint="index_j2" multiplier="1" offset="0"/></joint>
  <link name="middle_base">
  </link>
  <link name="middle_knuckle">
  </link>
  <link name="middle_proximal">
    <collision><origin xyz="0.027500 0 0" rpy="0 1.570796327 0"/><geometry><capsule radius="0.009" length="0.055"/></geometry></collision>
  </link>
  <link name="middle_medial">
    <collision><origin xyz="0.012500 0 0" rpy="0 1.570796327 0"/><geometry><capsule radius="0.0085" length="0.025"/></geometry></collision>
  </link>
  <link name="middle_distal">
    <collision><origin xyz="0 0.012500 0" rpy="-1.570796327 0 0"/><geometry><capsule radius="0.008" length="0.025"/></geometry></collision>
  </link>
  <joint name="middle_mount" type="fixed"><parent link="palm"/><child link="middle_base"/><origin xyz="-0.003700000 0.010000000 0.117783545" rpy="-3.141592654 -1.570796327 0.000000000"/></joint>
  <joint name="middle_j0" type="revolute"><parent link="middle_base"/><child link="middle_knuckle"/><origin xyz="0.000000000 0.000000000 0.000000000" rpy="0.000000000 -0.000000000 0.000000000"/><axis xyz="0 0 1"/><limit lower="-0.261799388" upper="0.261799388" effort="1.0" velocity="1"/></joint>
  <joint name="middle_j1" type="revolute"><parent link="middle_knuckle"/><child link="middle_proximal"/><origin xyz="0.000000000 0.000000000 0.000000000" rpy="1.570796327 -0.000000000 0.000000000"/><axis xyz="0 0 1"/><limit lower="0.000000000" upper="1.483529864" effort="1.0" velocity="1"/></joint>
  <joint name="middle_j2" type="revolute"><parent link="middle_proximal"/><child link="middle_medial"/><origin xyz="0.055000000 0.000000000 0.000000000" rpy="0.000000000 -0.000000000 0.000000000"/><axis xyz="0 0 1"/><limit lower="0.000000000" upper="1.134464014" effort="0.5" velocity="1"/></joint>
  <joint name="middle_j3" type="revolute"><parent link="middle_medial"/><child link="middle_distal"/><origin xyz="0.025000000 0.000000000 0.000000000" rpy="0.000000000 -0.000000000 -1.570796327"/><axis xyz="0 0 1"/><limit lower="0.000000000" upper="1.134464014" effort="0.25" velocity="1"/><mimic joint="middle_j2" multiplier="1" offset="0"/></joint>
  <link name="ring_base">
  </link>
  <link name="ring_knuckle">
  </link>
  <link name="ring_proximal">
    <collision><origin xyz="0.027500 0 0" rpy="0 1.570796327 0"/><geometry><capsule radius="0.009" length="0.055"/></geometry></collision>
  </link>
  <link name="ring_medial">
    <collision><origin xyz="0.012500 0 0" rpy="0 1.570796327 0"/><geometry><capsule radius="0.0085" length="0.025"/></geometry></collision>
  </link>
  <link name="ring_distal">
    <collision><origin xyz="0 0.012500 0" rpy="-1.570796327 0 0"/><geometry><capsule radius="0.008" length="0.025"/></geometry></collision>
  </link>
  <joint name="ring_mount" type="fixed"><parent link="palm"/><child link="ring_base"/><origin xyz="0.000000000 -0.016800130 0.112583540" rpy="-3.054326000 -1.570796327 0.000000000"/></joint>
  <joint name="ring_j0" type="revolute"><parent link="ring_base"/><child link="ring_knuckle"/><origin xyz="0.000000000 0.000000000 0.000000000" rpy="0.000000000 -0.000000000 0.000000000"/><axis xyz="0 0 1"/><limit lower="-0.261799388" upper="0.261799388" effort="1.0" velocity="1"/></joint>
  <joint name="ring_j1" type="revolute"><parent link="ring_knuckle"/><child link="ring_proximal"/><origin xyz="0.000000000 0.000000000 0.000000000" rpy="1.570796327 -0.000000000 0.000000000"/><axis xyz="0 0 1"/><limit lower="0.000000000" upper="1.483529864" effort="1.0" velocity="1"/></joint>
  <joint name="ring_j2" type="revolute"><parent link="ring_proximal"/><child link="ring_medial"/><origin xyz="0.055000000 0.000000000 0.000000000" rpy="0.000000000 -0.000000000 0.000000000"/><axis xyz="0 0 1"/><limit lower="0.000000000" upper="1.134464014" effort="0.5" velocity="1"/></joint>
  <joint name="ring_j3" type="revolute"><parent link="ring_medial"/><child link="ring_distal"/><origin xyz="0.025000000 0.000000000 0.000000000" rpy="0.000000000 -0.000000000 -1.570796327"/><axis xyz="0 0 1"/><limit lower="0.000000000" upper="1.134464014" effort="0.25" velocity="1"/><mimic joint="ring_j2" multiplier="1" offset="0"/></joint>
  <link name="little_base">
  </link>
  <link name="little_knuckle">
  </link>
  <link name="little_proximal">
    <collision><origin xyz="0.027500 0 0" rpy="0 1.570796327 0"/><geometry><capsule radius="0.009" length="0.055"/></geometry></collision>
  </link>
  <link name="little_medial">
    <collision><origin xyz="0.012500 0 0" rpy="0 1.570796327 0"/><geometry><capsule radius="0.0085" length="0.025"/></geometry></collision>
  </link>
  <link name="little_distal">
    <collision><origin xyz="0 0.012500 0" rpy="-1.570796327 0 0"/><geometry><capsule radius="0.008" length="0.025"/></geometry></collision>
  </link>
  <joint name="little_mount" type="fixed"><parent link="palm"/><child link="little_base"/><origin xyz="0.000971571 -0.043396300 0.093583545" rpy="-2.967060000 -1.570796327 0.000000000"/></joint>
  <joint name="little_j0" type="revolute"><parent link="little_base"/><child link="little_knuckle"/><origin xyz="0.000000000 0.000000000 0.000000000" rpy="0.000000000 -0.000000000 0.000000000"/><axis xyz="0 0 1"/><limit lower="-0.261799388" upper="0.261799388" effort="1.0" velocity="1"/></joint>
  <joint name="little_j1" type="revolute"><parent link="little_knuckle"/><child link="little_proximal"/><origin xyz="0.000000000 0.000000000 0.000000000" rpy="1.570796327 -0.000000000 0.000000000"/><axis xyz="0 0 1"/><limit lower="0.000000000" upper="1.483529864" effort="1.0" velocity="1"/></joint>
  <joint name="little_j2" type="revolute"><parent link="little_proximal"/><child link="little_medial"/><origin xyz="0.055000000 0.000000000 0.000000000" rpy="0.000000000 -0.000000000 0.000000000"/><axis xyz="0 0 1"/><limit lower="0.000000000" upper="1.134464014" effort="0.5" velocity="1"/></joint>
  <joint name="little_j3" type="revolute"><parent link="little_medial"/><child link="little_distal"/><origin xyz="0.025000000 0.000000000 0.000000000" rpy="0.000000000 -0.000000000 -1.570796327"/><axis xyz="0 0 1"/><limit lower="0.000000000" upper="1.134464014" effort="0.25" velocity="1"/><mimic joint="little_j2" multiplier="1" offset="0"/></joint>
</robot>
