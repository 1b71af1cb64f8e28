# Universal Robots UR5 (CB-series) in standard DH: UR's published DH table ("DH parameters
# for calculations of kinematics and dynamics", Universal Robots support article):
# d_1 = 0.089159, a_2 = -0.425, a_3 = -0.39225, d_4 = 0.10915, d_5 = 0.09465,
# d_6 = 0.0823 m; alpha = pi/2, 0, 0, pi/2, -pi/2, 0. Frame {6} is UR's flange (tool0).
# Inertial parameters: example-robot-data 6.0.0, robots/ur_description/urdf/ur5_robot.urdf
# (masses, <inertial><origin>, <inertia> of shoulder_link .. wrist_3_link), re-expressed in
# the DH link frames. No friction (the URDF's damping and friction are 0). Gravity along
# -Z_0, g = 9.81 m/s^2. The task is the flange twist in {0}.
#
# Frames. {0} is the URDF's root link base_link (Pinocchio's world); UR's Base frame (the
# URDF link "base") is base_link turned by 180 deg about Z. Expressed in base_link, UR's
# table needs theta_1 = pi, the only change to it: with it, q = 0 here is the URDF's q = 0
# (the arm stretched out along +X of base_link), joint directions agree (q = q_URDF), and
# frame {6} is tool0. (With theta_1 = 0 the same rows give UR's table in UR's Base frame;
# the joint-space dynamics are the same, gravity being along the turn axis.) Each URDF
# link frame is fixed to the DH frame {i} of its link; the fixed transforms, found with
# Pinocchio at q = 0 and checked constant at random q, are (rotation columns = URDF axes in
# {i}; offset of the URDF frame origin in {i}, m):
#   shoulder_link  x -> -x, y -> z,  z -> y;   0
#   upper_arm_link x -> -y, y -> z,  z -> -x;  (0.425, 0, 0.13585)
#   forearm_link   x -> -y, y -> z,  z -> -x;  (0.39225, 0, 0.01615)
#   wrist_1_link   identity;                    (0, -0.093, 0)
#   wrist_2_link   x -> x,  y -> z,  z -> -y;  (0, 0.09465, 0)
#   wrist_3_link   x -> x,  y -> z,  z -> -y;  (0, 0, -0.0823)
# so com_DH = R com_URDF + p and I_DH = R I_URDF R^T (all URDF inertial origins have
# rpy = 0; the tensors stay diagonal). The URDF writes pi/2 as 1.57079632679 (5e-12 short);
# the table's exact pi/2 is used, so the two models differ at the 1e-11 level.
symdyn: 1
name: ur5_dh
convention: standard_dh
gravity: [0, 0, -g]
parameters:
  g: 9.81
links:
  - name: shoulder
    joint: revolute
    alpha: pi/2
    d: 0.089159
    theta: pi
    mass: 3.7
    com: [0, 0, 0]
    inertia: {ixx: 0.010267495893, iyy: 0.00666, izz: 0.010267495893}
  - name: upper_arm
    joint: revolute
    a: -0.425
    mass: 8.393
    com: [0.145, 0, 0.13585]
    inertia: {ixx: 0.0151074, iyy: 0.22689067591, izz: 0.22689067591}
  - name: forearm
    joint: revolute
    a: -0.39225
    mass: 2.275
    com: [0.14225, 0, 0.01615]
    inertia: {ixx: 0.004095, iyy: 0.049443313556, izz: 0.049443313556}
  - name: wrist_1
    joint: revolute
    alpha: pi/2
    d: 0.10915
    mass: 1.219
    com: [0, -0.093, 0]
    inertia: {ixx: 0.111172755531, iyy: 0.111172755531, izz: 0.21942}
  - name: wrist_2
    joint: revolute
    alpha: -pi/2
    d: 0.09465
    mass: 1.219
    com: [0, 0.09465, 0]
    inertia: {ixx: 0.111172755531, iyy: 0.21942, izz: 0.111172755531}
  - name: wrist_3
    joint: revolute
    d: 0.0823
    mass: 0.1879
    com: [0, 0, -0.0823]
    inertia: {ixx: 0.0171364731454, iyy: 0.033822, izz: 0.0171364731454}
task: {frame: base, components: [vx, vy, vz, wx, wy, wz]}
