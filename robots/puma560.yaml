# Unimation PUMA 560 in Craig's modified DH: the link-parameter table of Craig,
# Introduction to Robotics, Section 3.7 (alpha_0..alpha_5 = 0, -90, 0, -90, 90, -90 deg;
# a_2 = 0.4318, a_3 = 0.0203, d_3 = 0.15005, d_4 = 0.4318 m; all theta offsets 0), so q is
# Craig's theta. Frame {0} is at the shoulder (Z_0 = joint-1 axis, up); the pedestal
# (26.45 in in the Python Toolbox) is not modelled. Gravity along -Z_0, g = 9.81 m/s^2.
#
# Inertial parameters: Armstrong, Khatib and Burdick, "The explicit dynamic model and
# inertial parameters of the PUMA 560 arm", ICRA 1986, as the Robotics Toolbox uses them
# (Corke, Robotics Toolbox for Python, models/DH/Puma560.py; MATLAB Toolbox mdl_puma560.m,
# "params of 8/95"; cross-checked against the AKB modified-DH model mdl_puma560akb.m). Motor
# inertia, gear ratios and friction are left out. The Toolbox gives centres of mass and
# inertias in its STANDARD-DH link frames (Paul's frames); they are re-expressed here in
# Craig's frames. The two frame sets are related by q_RTB = q - (0, pi, 0, 0, 0, 0) with the
# Toolbox's base frame = Craig's {0} turned by 180 deg about Z_0; then Craig's {i} equals the
# Toolbox's joint frame {(i-1)} Rz(q_i) Tz(d_i) for i = 2..6 and that frame turned by 180 deg
# about Z for i = 1, so com_i = C (Tx(a_i) Rx(alpha_i) r_i), I_i = R I_RTB R^T with the
# Toolbox's own a_i, alpha_i (checked numerically: tau agrees with the standard-DH data to
# 1e-14 at random states, tests/test_pinocchio.py). The mdl_puma560akb frames are NOT
# Craig's (its d_2 = 0.2435, d_3 = -0.0934, a_3 = -0.0203 and twisted wrist axes differ);
# its centres of mass agree with the ones below after the change of frame.
#
# Deviations, both without effect on the joint torques or in line with physics:
# - link 1: the Toolbox sets m1 = 0 (AKB give no mass: the link only turns about its own
#   fixed axis). symdyn requires a positive mass, so link 1 has a nominal 1 g with its
#   centre of mass on the joint-1 axis at the origin of {1}, which has no acceleration:
#   mass, ixx and iyy of link 1 then enter neither tau nor the energies, exactly. Only
#   izz = 0.35 kg m^2 (AKB) acts; ixx = iyy = izz/2 (a disc) only make the tensor possible.
# - link 3: the Toolbox's 0.086 kg m^2 about the axis parallel to Z_3 violates the
#   triangle inequality with the other two moments (0.066 + 0.0125 < 0.086: no rigid body
#   has it), so the AKB value 0.066 of mdl_puma560akb is used.
symdyn: 1
name: puma560
convention: modified_dh
gravity: [0, 0, -g]
parameters:
  g: 9.81
links:
  - name: trunk
    joint: revolute
    mass: 0.001
    com: [0, 0, 0]
    inertia: {ixx: 0.175, iyy: 0.175, izz: 0.35}
  - name: upper_arm
    joint: revolute
    alpha: -pi/2
    mass: 17.4
    com: [0.068, 0.006, 0.2275]
    inertia: {ixx: 0.13, iyy: 0.524, izz: 0.539}
  - name: forearm
    joint: revolute
    a: 0.4318
    d: 0.15005
    mass: 4.8
    com: [0, 0.070, 0.0141]
    inertia: {ixx: 0.066, iyy: 0.0125, izz: 0.066}
  - name: wrist_roll
    joint: revolute
    alpha: -pi/2
    a: 0.0203
    d: 0.4318
    mass: 0.82
    com: [0, 0, 0.019]
    inertia: {ixx: 0.0018, iyy: 0.0018, izz: 0.0013}
  - name: wrist_pitch
    joint: revolute
    alpha: pi/2
    mass: 0.34
    com: [0, 0, 0]
    inertia: {ixx: 0.0003, iyy: 0.0003, izz: 0.0004}
  - name: flange
    joint: revolute
    alpha: -pi/2
    mass: 0.09
    com: [0, 0, 0.032]
    inertia: {ixx: 0.00015, iyy: 0.00015, izz: 0.00004}
