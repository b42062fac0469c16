<?xml version="1.0"?>
<!-- The paper's 5R arm on REX (docs/model.md, The arm) with its default parameters:
     l = (1, 1, 0.5, 0.5) m, m = (3, 2, 1, 1) kg, gripper box (0.5, 0.3, 0.3) m.
     Rods are thin and homogeneous (inertia about the centre m l^2 / 12 across, 0 along);
     the gripper is a homogeneous box. Joints 2-4 pitch about local -y (positive raises the
     arm), joint 5 rolls about x at joint 4; the body between joints 4 and 5 has no mass.
     The link "tool" marks the far end of the gripper box, the tool point.
     Written for mobman; the same licence as the repository. -->
<robot name="rex-5r">
  <link name="base_link"/>
  <link name="link1">
    <inertial>
      <origin xyz="0 0 0.5"/>
      <mass value="3"/>
      <inertia ixx="0.25" ixy="0" ixz="0" iyy="0.25" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="link2">
    <inertial>
      <origin xyz="0.5 0 0"/>
      <mass value="2"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.16666666666666666" iyz="0" izz="0.16666666666666666"/>
    </inertial>
  </link>
  <link name="link3">
    <inertial>
      <origin xyz="0.25 0 0"/>
      <mass value="1"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.020833333333333332" iyz="0" izz="0.020833333333333332"/>
    </inertial>
  </link>
  <link name="wrist"/>
  <link name="gripper">
    <inertial>
      <origin xyz="0.25 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.015" ixy="0" ixz="0" iyy="0.02833333333333333" iyz="0" izz="0.02833333333333333"/>
    </inertial>
  </link>
  <link name="tool"/>
  <joint name="q1" type="continuous">
    <parent link="base_link"/>
    <child link="link1"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="q2" type="continuous">
    <origin xyz="0 0 1"/>
    <parent link="link1"/>
    <child link="link2"/>
    <axis xyz="0 -1 0"/>
  </joint>
  <joint name="q3" type="continuous">
    <origin xyz="1 0 0"/>
    <parent link="link2"/>
    <child link="link3"/>
    <axis xyz="0 -1 0"/>
  </joint>
  <joint name="q4" type="continuous">
    <origin xyz="0.5 0 0"/>
    <parent link="link3"/>
    <child link="wrist"/>
    <axis xyz="0 -1 0"/>
  </joint>
  <joint name="q5" type="continuous">
    <parent link="wrist"/>
    <child link="gripper"/>
    <axis xyz="1 0 0"/>
  </joint>
  <joint name="tool" type="fixed">
    <origin xyz="0.5 0 0"/>
    <parent link="gripper"/>
    <child link="tool"/>
  </joint>
</robot>
