<?xml version="1.0"?>
<!--
  Surefoot's model of the Unitree Aliengo quadruped.

  Written for Surefoot from the figures in docs/aliengo-parameters.md, which cites each number's
  source. They come from Unitree's URDF, unitreerobotics/unitree_ros
  robots/aliengo_description/urdf/aliengo.urdf at commit fc15975b28a8b166302696ebb12081f1df8dfbed
  ("reconfirm Aliengo inertial params", 2022-11-16), cited below as U:line, and, for the thigh joint
  limits, from unitreerobotics/unitree_legged_sdk branch Aliengo, commit
  1e1bb091cfa496c6a84ba86238a729df53b3acec, include/unitree_legged_sdk/aliengo_const.h lines 10-15.
  Those figures are Copyright (c) 2016-2022 HangZhou YuShu TECHNOLOGY CO.,LTD. ("Unitree Robotics"),
  BSD 3-Clause licence (full text: the LICENSE file of unitreerobotics/unitree_ros at that commit).

  Differences from Unitree's file, on purpose:
  - No dummy `base` link and `floating_base` fixed joint: the floating base is `trunk` itself (the
    dummy link carried no inertia).
  - The thigh joints are revolute with the SDK's limits (Unitree's URDF leaves them continuous).
  - The rotor links stay fixed links at Unitree's positions; RobotModel merges each rotor, the IMU
    link and each foot into its moving parent (the foot frame is kept as the contact point), so the
    dynamic tree has 13 bodies. Rotor spin (reflected inertia) is not modelled: no gear ratio is
    published (docs/aliengo-parameters.md §6).
  - No meshes, visuals, materials, Gazebo tags or transmissions.

  Frames: every link frame has zero rotation at q = 0, x forward, y left, z up. SI units. Inertias
  are about the link CoM, in the link frame. Total mass: 11.644 + 0.001 + 4 x 3.323 = 24.937 kg.
-->
<robot name="aliengo">
  <link name="trunk">
    <inertial>  <!-- U:326-330 -->
      <origin xyz="0.008811 0.003839 0.000273" rpy="0 0 0"/>
      <mass value="11.644"/>
      <inertia ixx="0.051944892" ixy="0.001703617" ixz="0.000235941" iyy="0.24693924" iyz="0.000119783" izz="0.270948307"/>
    </inertial>
    <collision>  <!-- U:314-319 -->
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.647 0.15 0.112"/></geometry>
    </collision>
  </link>
  <!-- IMU frame at the trunk origin, a 0.001 kg dummy (U:332-342); merged into trunk. -->
  <joint name="imu_joint" type="fixed">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="trunk"/>
    <child link="imu_link"/>
  </joint>
  <link name="imu_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.000001" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <!-- ================= FR leg (U:357-539) ================= -->
  <joint name="FR_hip_joint" type="revolute">
    <origin xyz="0.2407 -0.051 0" rpy="0 0 0"/>
    <parent link="trunk"/>
    <child link="FR_hip"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.2217304763960306" upper="1.2217304763960306" effort="35.278" velocity="20"/>
  </joint>
  <link name="FR_hip">
    <inertial>  <!-- U:384-388 -->
      <origin xyz="-0.022191 -0.015144 -1.5e-05" rpy="0 0 0"/>
      <mass value="1.993"/>
      <inertia ixx="0.002446735" ixy="0.00059805" ixz="1.945e-06" iyy="0.003925876" iyz="-1.284e-06" izz="0.004148145"/>
    </inertial>
    <collision>
      <origin xyz="0 -0.083 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder length="0.0418" radius="0.046"/></geometry>
    </collision>
  </link>
  <!-- Rotor of the hip motor: fixed to the trunk here; RobotModel merges it into trunk. -->
  <joint name="FR_hip_rotor_joint" type="fixed">
    <origin xyz="0.139985 -0.051 0" rpy="0 0 0"/>
    <parent link="trunk"/>
    <child link="FR_hip_rotor"/>
  </joint>
  <link name="FR_hip_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.146"/>
      <inertia ixx="0.000138702" ixy="0" ixz="0" iyy="8.3352e-05" iyz="0" izz="8.3352e-05"/>
    </inertial>
  </link>
  <!-- Unitree leaves the thigh joint continuous; Surefoot makes it revolute with the SDK's
       limits (aliengo_const.h: -0.524 ... 3.927 rad, docs/aliengo-parameters.md §5). -->
  <joint name="FR_thigh_joint" type="revolute">
    <origin xyz="0 -0.0868 0" rpy="0 0 0"/>
    <parent link="FR_hip"/>
    <child link="FR_thigh"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.524" upper="3.927" effort="35.278" velocity="20"/>
  </joint>
  <link name="FR_thigh">
    <inertial>  <!-- U:437-441 -->
      <origin xyz="-0.005607 0.003877 -0.048199" rpy="0 0 0"/>
      <mass value="0.639"/>
      <inertia ixx="0.004173855" ixy="-1.0284e-05" ixz="-0.000318874" iyy="0.004343802" iyz="-0.000109233" izz="0.000340136"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.125" rpy="0 1.5707963267948966 0"/>
      <geometry><box size="0.25 0.0374 0.043"/></geometry>
    </collision>
  </link>
  <!-- Rotor of the thigh motor: fixed to the hip; merged into FR_hip. -->
  <joint name="FR_thigh_rotor_joint" type="fixed">
    <origin xyz="0 -0.0298 0" rpy="0 0 0"/>
    <parent link="FR_hip"/>
    <child link="FR_thigh_rotor"/>
  </joint>
  <link name="FR_thigh_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.146"/>
      <inertia ixx="8.3352e-05" ixy="0" ixz="0" iyy="0.000138702" iyz="0" izz="8.3352e-05"/>
    </inertial>
  </link>
  <joint name="FR_calf_joint" type="revolute">
    <origin xyz="0 0 -0.25" rpy="0 0 0"/>
    <parent link="FR_thigh"/>
    <child link="FR_calf"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.775073510670984" upper="-0.6457718232379019" effort="44.4" velocity="15.89"/>
  </joint>
  <link name="FR_calf">
    <inertial>  <!-- U:490-494 -->
      <origin xyz="0.002781 6.3e-05 -0.142518" rpy="0 0 0"/>
      <mass value="0.207"/>
      <inertia ixx="0.002129279" ixy="3.9e-08" ixz="5.757e-06" iyy="0.002141463" iyz="-5.16e-07" izz="3.7583e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.125" rpy="0 1.5707963267948966 0"/>
      <geometry><box size="0.25 0.0208 0.016"/></geometry>
    </collision>
  </link>
  <!-- Rotor of the knee motor: fixed to the thigh (inboard); merged into FR_thigh. -->
  <joint name="FR_calf_rotor_joint" type="fixed">
    <origin xyz="0 0.0997 0" rpy="0 0 0"/>
    <parent link="FR_thigh"/>
    <child link="FR_calf_rotor"/>
  </joint>
  <link name="FR_calf_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.132"/>
      <inertia ixx="0.000145463" ixy="0" ixz="0" iyy="0.000133031" iyz="0" izz="0.000145463"/>
    </inertial>
  </link>
  <!-- Foot: fixed to the calf; its frame is kept (contact point), its mass merged into FR_calf. -->
  <joint name="FR_foot_fixed" type="fixed">
    <origin xyz="0 0 -0.25" rpy="0 0 0"/>
    <parent link="FR_calf"/>
    <child link="FR_foot"/>
  </joint>
  <link name="FR_foot">
    <inertial>  <!-- 2/5 m r^2 with m = 0.06, r = 0.0265 -->
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="1.6854e-05" ixy="0" ixz="0" iyy="1.6854e-05" iyz="0" izz="1.6854e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.0265"/></geometry>
    </collision>
  </link>
  <!-- ================= FL leg (U:570-752) ================= -->
  <joint name="FL_hip_joint" type="revolute">
    <origin xyz="0.2407 0.051 0" rpy="0 0 0"/>
    <parent link="trunk"/>
    <child link="FL_hip"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.2217304763960306" upper="1.2217304763960306" effort="35.278" velocity="20"/>
  </joint>
  <link name="FL_hip">
    <inertial>  <!-- U:597-601 -->
      <origin xyz="-0.022191 0.015144 -1.5e-05" rpy="0 0 0"/>
      <mass value="1.993"/>
      <inertia ixx="0.002446735" ixy="-0.00059805" ixz="1.945e-06" iyy="0.003925876" iyz="1.284e-06" izz="0.004148145"/>
    </inertial>
    <collision>
      <origin xyz="0 0.083 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder length="0.0418" radius="0.046"/></geometry>
    </collision>
  </link>
  <!-- Rotor of the hip motor: fixed to the trunk here; RobotModel merges it into trunk. -->
  <joint name="FL_hip_rotor_joint" type="fixed">
    <origin xyz="0.139985 0.051 0" rpy="0 0 0"/>
    <parent link="trunk"/>
    <child link="FL_hip_rotor"/>
  </joint>
  <link name="FL_hip_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.146"/>
      <inertia ixx="0.000138702" ixy="0" ixz="0" iyy="8.3352e-05" iyz="0" izz="8.3352e-05"/>
    </inertial>
  </link>
  <!-- Unitree leaves the thigh joint continuous; Surefoot makes it revolute with the SDK's
       limits (aliengo_const.h: -0.524 ... 3.927 rad, docs/aliengo-parameters.md §5). -->
  <joint name="FL_thigh_joint" type="revolute">
    <origin xyz="0 0.0868 0" rpy="0 0 0"/>
    <parent link="FL_hip"/>
    <child link="FL_thigh"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.524" upper="3.927" effort="35.278" velocity="20"/>
  </joint>
  <link name="FL_thigh">
    <inertial>  <!-- U:650-654 -->
      <origin xyz="-0.005607 -0.003877 -0.048199" rpy="0 0 0"/>
      <mass value="0.639"/>
      <inertia ixx="0.004173855" ixy="1.0284e-05" ixz="-0.000318874" iyy="0.004343802" iyz="0.000109233" izz="0.000340136"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.125" rpy="0 1.5707963267948966 0"/>
      <geometry><box size="0.25 0.0374 0.043"/></geometry>
    </collision>
  </link>
  <!-- Rotor of the thigh motor: fixed to the hip; merged into FL_hip. -->
  <joint name="FL_thigh_rotor_joint" type="fixed">
    <origin xyz="0 0.0298 0" rpy="0 0 0"/>
    <parent link="FL_hip"/>
    <child link="FL_thigh_rotor"/>
  </joint>
  <link name="FL_thigh_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.146"/>
      <inertia ixx="8.3352e-05" ixy="0" ixz="0" iyy="0.000138702" iyz="0" izz="8.3352e-05"/>
    </inertial>
  </link>
  <joint name="FL_calf_joint" type="revolute">
    <origin xyz="0 0 -0.25" rpy="0 0 0"/>
    <parent link="FL_thigh"/>
    <child link="FL_calf"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.775073510670984" upper="-0.6457718232379019" effort="44.4" velocity="15.89"/>
  </joint>
  <link name="FL_calf">
    <inertial>  <!-- U:703-707 -->
      <origin xyz="0.002781 6.3e-05 -0.142518" rpy="0 0 0"/>
      <mass value="0.207"/>
      <inertia ixx="0.002129279" ixy="3.9e-08" ixz="5.757e-06" iyy="0.002141463" iyz="-5.16e-07" izz="3.7583e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.125" rpy="0 1.5707963267948966 0"/>
      <geometry><box size="0.25 0.0208 0.016"/></geometry>
    </collision>
  </link>
  <!-- Rotor of the knee motor: fixed to the thigh (inboard); merged into FL_thigh. -->
  <joint name="FL_calf_rotor_joint" type="fixed">
    <origin xyz="0 -0.0997 0" rpy="0 0 0"/>
    <parent link="FL_thigh"/>
    <child link="FL_calf_rotor"/>
  </joint>
  <link name="FL_calf_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.132"/>
      <inertia ixx="0.000145463" ixy="0" ixz="0" iyy="0.000133031" iyz="0" izz="0.000145463"/>
    </inertial>
  </link>
  <!-- Foot: fixed to the calf; its frame is kept (contact point), its mass merged into FL_calf. -->
  <joint name="FL_foot_fixed" type="fixed">
    <origin xyz="0 0 -0.25" rpy="0 0 0"/>
    <parent link="FL_calf"/>
    <child link="FL_foot"/>
  </joint>
  <link name="FL_foot">
    <inertial>  <!-- 2/5 m r^2 with m = 0.06, r = 0.0265 -->
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="1.6854e-05" ixy="0" ixz="0" iyy="1.6854e-05" iyz="0" izz="1.6854e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.0265"/></geometry>
    </collision>
  </link>
  <!-- ================= RR leg (U:783-965) ================= -->
  <joint name="RR_hip_joint" type="revolute">
    <origin xyz="-0.2407 -0.051 0" rpy="0 0 0"/>
    <parent link="trunk"/>
    <child link="RR_hip"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.2217304763960306" upper="1.2217304763960306" effort="35.278" velocity="20"/>
  </joint>
  <link name="RR_hip">
    <inertial>  <!-- U:810-814 -->
      <origin xyz="0.022191 -0.015144 -1.5e-05" rpy="0 0 0"/>
      <mass value="1.993"/>
      <inertia ixx="0.002446735" ixy="-0.00059805" ixz="-1.945e-06" iyy="0.003925876" iyz="-1.284e-06" izz="0.004148145"/>
    </inertial>
    <collision>
      <origin xyz="0 -0.083 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder length="0.0418" radius="0.046"/></geometry>
    </collision>
  </link>
  <!-- Rotor of the hip motor: fixed to the trunk here; RobotModel merges it into trunk. -->
  <joint name="RR_hip_rotor_joint" type="fixed">
    <origin xyz="-0.139985 -0.051 0" rpy="0 0 0"/>
    <parent link="trunk"/>
    <child link="RR_hip_rotor"/>
  </joint>
  <link name="RR_hip_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.146"/>
      <inertia ixx="0.000138702" ixy="0" ixz="0" iyy="8.3352e-05" iyz="0" izz="8.3352e-05"/>
    </inertial>
  </link>
  <!-- Unitree leaves the thigh joint continuous; Surefoot makes it revolute with the SDK's
       limits (aliengo_const.h: -0.524 ... 3.927 rad, docs/aliengo-parameters.md §5). -->
  <joint name="RR_thigh_joint" type="revolute">
    <origin xyz="0 -0.0868 0" rpy="0 0 0"/>
    <parent link="RR_hip"/>
    <child link="RR_thigh"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.524" upper="3.927" effort="35.278" velocity="20"/>
  </joint>
  <link name="RR_thigh">
    <inertial>  <!-- U:863-867 -->
      <origin xyz="-0.005607 0.003877 -0.048199" rpy="0 0 0"/>
      <mass value="0.639"/>
      <inertia ixx="0.004173855" ixy="-1.0284e-05" ixz="-0.000318874" iyy="0.004343802" iyz="-0.000109233" izz="0.000340136"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.125" rpy="0 1.5707963267948966 0"/>
      <geometry><box size="0.25 0.0374 0.043"/></geometry>
    </collision>
  </link>
  <!-- Rotor of the thigh motor: fixed to the hip; merged into RR_hip. -->
  <joint name="RR_thigh_rotor_joint" type="fixed">
    <origin xyz="0 -0.0298 0" rpy="0 0 0"/>
    <parent link="RR_hip"/>
    <child link="RR_thigh_rotor"/>
  </joint>
  <link name="RR_thigh_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.146"/>
      <inertia ixx="8.3352e-05" ixy="0" ixz="0" iyy="0.000138702" iyz="0" izz="8.3352e-05"/>
    </inertial>
  </link>
  <joint name="RR_calf_joint" type="revolute">
    <origin xyz="0 0 -0.25" rpy="0 0 0"/>
    <parent link="RR_thigh"/>
    <child link="RR_calf"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.775073510670984" upper="-0.6457718232379019" effort="44.4" velocity="15.89"/>
  </joint>
  <link name="RR_calf">
    <inertial>  <!-- U:916-920 -->
      <origin xyz="0.002781 6.3e-05 -0.142518" rpy="0 0 0"/>
      <mass value="0.207"/>
      <inertia ixx="0.002129279" ixy="3.9e-08" ixz="5.757e-06" iyy="0.002141463" iyz="-5.16e-07" izz="3.7583e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.125" rpy="0 1.5707963267948966 0"/>
      <geometry><box size="0.25 0.0208 0.016"/></geometry>
    </collision>
  </link>
  <!-- Rotor of the knee motor: fixed to the thigh (inboard); merged into RR_thigh. -->
  <joint name="RR_calf_rotor_joint" type="fixed">
    <origin xyz="0 0.0997 0" rpy="0 0 0"/>
    <parent link="RR_thigh"/>
    <child link="RR_calf_rotor"/>
  </joint>
  <link name="RR_calf_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.132"/>
      <inertia ixx="0.000145463" ixy="0" ixz="0" iyy="0.000133031" iyz="0" izz="0.000145463"/>
    </inertial>
  </link>
  <!-- Foot: fixed to the calf; its frame is kept (contact point), its mass merged into RR_calf. -->
  <joint name="RR_foot_fixed" type="fixed">
    <origin xyz="0 0 -0.25" rpy="0 0 0"/>
    <parent link="RR_calf"/>
    <child link="RR_foot"/>
  </joint>
  <link name="RR_foot">
    <inertial>  <!-- 2/5 m r^2 with m = 0.06, r = 0.0265 -->
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="1.6854e-05" ixy="0" ixz="0" iyy="1.6854e-05" iyz="0" izz="1.6854e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.0265"/></geometry>
    </collision>
  </link>
  <!-- ================= RL leg (U:996-1178) ================= -->
  <joint name="RL_hip_joint" type="revolute">
    <origin xyz="-0.2407 0.051 0" rpy="0 0 0"/>
    <parent link="trunk"/>
    <child link="RL_hip"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.2217304763960306" upper="1.2217304763960306" effort="35.278" velocity="20"/>
  </joint>
  <link name="RL_hip">
    <inertial>  <!-- U:1023-1027 -->
      <origin xyz="0.022191 0.015144 -1.5e-05" rpy="0 0 0"/>
      <mass value="1.993"/>
      <inertia ixx="0.002446735" ixy="0.00059805" ixz="-1.945e-06" iyy="0.003925876" iyz="1.284e-06" izz="0.004148145"/>
    </inertial>
    <collision>
      <origin xyz="0 0.083 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder length="0.0418" radius="0.046"/></geometry>
    </collision>
  </link>
  <!-- Rotor of the hip motor: fixed to the trunk here; RobotModel merges it into trunk. -->
  <joint name="RL_hip_rotor_joint" type="fixed">
    <origin xyz="-0.139985 0.051 0" rpy="0 0 0"/>
    <parent link="trunk"/>
    <child link="RL_hip_rotor"/>
  </joint>
  <link name="RL_hip_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.146"/>
      <inertia ixx="0.000138702" ixy="0" ixz="0" iyy="8.3352e-05" iyz="0" izz="8.3352e-05"/>
    </inertial>
  </link>
  <!-- Unitree leaves the thigh joint continuous; Surefoot makes it revolute with the SDK's
       limits (aliengo_const.h: -0.524 ... 3.927 rad, docs/aliengo-parameters.md §5). -->
  <joint name="RL_thigh_joint" type="revolute">
    <origin xyz="0 0.0868 0" rpy="0 0 0"/>
    <parent link="RL_hip"/>
    <child link="RL_thigh"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.524" upper="3.927" effort="35.278" velocity="20"/>
  </joint>
  <link name="RL_thigh">
    <inertial>  <!-- U:1076-1080 -->
      <origin xyz="-0.005607 -0.003877 -0.048199" rpy="0 0 0"/>
      <mass value="0.639"/>
      <inertia ixx="0.004173855" ixy="1.0284e-05" ixz="-0.000318874" iyy="0.004343802" iyz="0.000109233" izz="0.000340136"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.125" rpy="0 1.5707963267948966 0"/>
      <geometry><box size="0.25 0.0374 0.043"/></geometry>
    </collision>
  </link>
  <!-- Rotor of the thigh motor: fixed to the hip; merged into RL_hip. -->
  <joint name="RL_thigh_rotor_joint" type="fixed">
    <origin xyz="0 0.0298 0" rpy="0 0 0"/>
    <parent link="RL_hip"/>
    <child link="RL_thigh_rotor"/>
  </joint>
  <link name="RL_thigh_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.146"/>
      <inertia ixx="8.3352e-05" ixy="0" ixz="0" iyy="0.000138702" iyz="0" izz="8.3352e-05"/>
    </inertial>
  </link>
  <joint name="RL_calf_joint" type="revolute">
    <origin xyz="0 0 -0.25" rpy="0 0 0"/>
    <parent link="RL_thigh"/>
    <child link="RL_calf"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.775073510670984" upper="-0.6457718232379019" effort="44.4" velocity="15.89"/>
  </joint>
  <link name="RL_calf">
    <inertial>  <!-- U:1129-1133 -->
      <origin xyz="0.002781 6.3e-05 -0.142518" rpy="0 0 0"/>
      <mass value="0.207"/>
      <inertia ixx="0.002129279" ixy="3.9e-08" ixz="5.757e-06" iyy="0.002141463" iyz="-5.16e-07" izz="3.7583e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.125" rpy="0 1.5707963267948966 0"/>
      <geometry><box size="0.25 0.0208 0.016"/></geometry>
    </collision>
  </link>
  <!-- Rotor of the knee motor: fixed to the thigh (inboard); merged into RL_thigh. -->
  <joint name="RL_calf_rotor_joint" type="fixed">
    <origin xyz="0 -0.0997 0" rpy="0 0 0"/>
    <parent link="RL_thigh"/>
    <child link="RL_calf_rotor"/>
  </joint>
  <link name="RL_calf_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.132"/>
      <inertia ixx="0.000145463" ixy="0" ixz="0" iyy="0.000133031" iyz="0" izz="0.000145463"/>
    </inertial>
  </link>
  <!-- Foot: fixed to the calf; its frame is kept (contact point), its mass merged into RL_calf. -->
  <joint name="RL_foot_fixed" type="fixed">
    <origin xyz="0 0 -0.25" rpy="0 0 0"/>
    <parent link="RL_calf"/>
    <child link="RL_foot"/>
  </joint>
  <link name="RL_foot">
    <inertial>  <!-- 2/5 m r^2 with m = 0.06, r = 0.0265 -->
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="1.6854e-05" ixy="0" ixz="0" iyy="1.6854e-05" iyz="0" izz="1.6854e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.0265"/></geometry>
    </collision>
  </link>
</robot>
