# Stanford (Scheinman) arm in standard DH, with its prismatic joint 3 (the boom), after
# Corke's Robotics Toolbox model (MATLAB mdl_stanford.m; Python models/DH/Stanford.py):
# kinematics from Paul, "Modelling, trajectory calculation and servoing of a computer
# controlled arm", Stanford AIM-177 (1972), Fig. 2.3 (d_1 = 0.412, d_2 = 0.154 m, hand
# length 0.263 m, joint 3 offset theta_3 = -90 deg); link masses, centres of mass and
# inertias from Paul, "Robot Manipulators: Mathematics, Programming, and Control" (MIT
# Press 1981), Tables 6.5 and 6.6, as the Toolbox lists them. Motor inertias are left out;
# no friction. Gravity along -Z_0, g = 9.81 m/s^2. The task is the tool-frame twist.
#
# Units. Everything here is SI. The Toolbox's table mixes units in the centres of mass:
# links 1 and 4 (0.0175, -0.1105 and 0.092, -0.054) are plausible in metres, but links 2,
# 3, 5 and 6 (-1.054, -6.447, 0.566, 1.554) would put, e.g., the hand's centre of mass
# 1.55 m from the wrist and the 5 kg shoulder's 1.05 m off its axis: they are inches, and
# are converted here with the parameter inch = 0.0254 m (-26.8, -163.8, 14.4, 39.5 mm).
# Paul's 1981 table itself could not be consulted, so this reading rests on the Toolbox's
# numbers and physical plausibility. Inertias are kept in kg m^2 as listed (link 3's
# 2.51 kg m^2 is large for a 4.25 kg, 38 in boom, but admissible).
#
# Other choices against the copies in circulation:
# - link 5: the Toolbox's current row (com [0, 0.566, 0.003], inertia [0.003, 0.0004, 0])
#   is its 2002 row (com [0, 0, 0.566], inertia [0.003, 0.003, 0.0004]) shifted by one
#   column (the current inertia violates the triangle inequality); the 2002 row is used.
# - a_3 = 0 (AIM-177, MATLAB Toolbox); the Python Toolbox's a_3 = 0.0203 is the PUMA's.
# - frame {6} is at the wrist centre (d_6 = 0, as in the Python Toolbox): the centre of
#   mass of link 6 is measured from there (with the MATLAB Toolbox's d_6 = 0.263 it would
#   lie beyond the fingertips); the 0.263 m hand length is the tool frame {7}.
symdyn: 1
name: stanford_arm
convention: standard_dh
gravity: [0, 0, -g]
parameters:
  g: 9.81
  inch: 0.0254
links:
  - name: base
    joint: revolute
    alpha: -pi/2
    d: 0.412
    mass: 9.29
    com: [0, 0.0175, -0.1105]
    inertia: {ixx: 0.276, iyy: 0.255, izz: 0.071}
  - name: shoulder
    joint: revolute
    alpha: pi/2
    d: 0.154
    mass: 5.01
    com: [0, -1.054*inch, 0]
    inertia: {ixx: 0.108, iyy: 0.018, izz: 0.100}
  - name: boom
    joint: prismatic
    theta: -pi/2
    mass: 4.25
    com: [0, 0, -6.447*inch]
    inertia: {ixx: 2.51, iyy: 2.51, izz: 0.006}
  - name: wrist_roll
    joint: revolute
    alpha: -pi/2
    mass: 1.08
    com: [0, 0.092, -0.054]
    inertia: {ixx: 0.002, iyy: 0.001, izz: 0.001}
  - name: wrist_pitch
    joint: revolute
    alpha: pi/2
    mass: 0.63
    com: [0, 0, 0.566*inch]
    inertia: {ixx: 0.003, iyy: 0.003, izz: 0.0004}
  - name: hand
    joint: revolute
    mass: 0.51
    com: [0, 0, 1.554*inch]
    inertia: {ixx: 0.013, iyy: 0.013, izz: 0.0003}
tool: {d: 0.263}
task: {frame: tool, components: [vx, vy, vz, wx, wy, wz]}
