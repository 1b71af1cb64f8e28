# UR5 (Universal Robots) from the URDF of the example-robot-data package (version 6.0.0,
# robots/ur_description/urdf/ur5_robot.urdf), imported with:
#   symdyn import-urdf ur5_robot.urdf -o robots/ur5.yaml
# Imported by `symdyn import-urdf` from ur5_robot.urdf: the serial chain of
# 6 moving joints (shoulder_pan_joint, shoulder_lift_joint, elbow_joint, wrist_1_joint, wrist_2_joint, wrist_3_joint), fixed joints merged.
# Joint origins, axes, centres of mass and inertias are in the URDF's link frames.
symdyn: 1
name: ur5
convention: urdf
gravity: [0, 0, -g]
parameters: {g: 9.81}
links:
- name: shoulder_link
  joint: revolute
  origin:
    xyz: [0, 0, 0.089159]
    rpy: [0, 0, 0]
  axis: [0, 0, 1]
  mass: 3.7
  com: [0, 0, 0]
  inertia: {ixx: 0.010267495893, iyy: 0.010267495893, izz: 0.00666, ixy: 0, ixz: 0, iyz: 0}
  limits: {lower: -6.28318530718, upper: 6.28318530718, velocity: 3.15, effort: 150}
- name: upper_arm_link
  joint: revolute
  origin:
    xyz: [0, 0.13585, 0]
    rpy: [0, 1.57079632679, 0]
  axis: [0, 1, 0]
  mass: 8.393
  com: [0, 0, 0.28]
  inertia: {ixx: 0.22689067591, iyy: 0.22689067591, izz: 0.0151074, ixy: 0, ixz: 0, iyz: 0}
  limits: {lower: -6.28318530718, upper: 6.28318530718, velocity: 3.15, effort: 150}
- name: forearm_link
  joint: revolute
  origin:
    xyz: [0, -0.1197, 0.425]
    rpy: [0, 0, 0]
  axis: [0, 1, 0]
  mass: 2.275
  com: [0, 0, 0.25]
  inertia: {ixx: 0.049443313556, iyy: 0.049443313556, izz: 0.004095, ixy: 0, ixz: 0, iyz: 0}
  limits: {lower: -3.14159265359, upper: 3.14159265359, velocity: 3.15, effort: 150}
- name: wrist_1_link
  joint: revolute
  origin:
    xyz: [0, 0, 0.39225]
    rpy: [0, 1.57079632679, 0]
  axis: [0, 1, 0]
  mass: 1.219
  com: [0, 0, 0]
  inertia: {ixx: 0.111172755531, iyy: 0.111172755531, izz: 0.21942, ixy: 0, ixz: 0, iyz: 0}
  limits: {lower: -6.28318530718, upper: 6.28318530718, velocity: 3.2, effort: 28}
- name: wrist_2_link
  joint: revolute
  origin:
    xyz: [0, 0.093, 0]
    rpy: [0, 0, 0]
  axis: [0, 0, 1]
  mass: 1.219
  com: [0, 0, 0]
  inertia: {ixx: 0.111172755531, iyy: 0.111172755531, izz: 0.21942, ixy: 0, ixz: 0, iyz: 0}
  limits: {lower: -6.28318530718, upper: 6.28318530718, velocity: 3.2, effort: 28}
- name: wrist_3_link
  joint: revolute
  origin:
    xyz: [0, 0, 0.09465]
    rpy: [0, 0, 0]
  axis: [0, 1, 0]
  mass: 0.1879
  com: [0, 0, 0]
  inertia: {ixx: 0.0171364731454, iyy: 0.0171364731454, izz: 0.033822, ixy: 0, ixz: 0, iyz: 0}
  limits: {lower: -6.28318530718, upper: 6.28318530718, velocity: 3.2, effort: 28}
