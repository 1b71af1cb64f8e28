# Imported by `symdyn import-urdf --tree --floating` from solo12.urdf (robot solo):
# the tree below base_link: 12 coordinates (FL_HAA, FL_HFE, FL_KFE, FR_HAA, FR_HFE, FR_KFE, HL_HAA, HL_HFE, HL_KFE, HR_HAA, HR_HFE, HR_KFE).
# 0 joints locked, 4 links merged into the chain links, dropped: none; gravity: -Z of the world (base_link floats).
# Joint origins, axes, centres of mass and inertias are in the URDF's link frames.
symdyn: 1
name: solo12
convention: urdf
gravity: [0, 0, -g]
parameters: {g: 9.81}
base:
  joint: floating
  name: base_link
  mass: 1.16115091
  com: [0, 0, 0]
  inertia: {ixx: 0.00578574, iyy: 0.01938108, izz: 0.02476124, ixy: 0, ixz: 0, iyz: 0}
links:
- name: FL_SHOULDER
  joint_name: FL_HAA
  joint: revolute
  origin:
    xyz: [0.1946, 0.0875, 0]
    rpy: [0, 0, 0]
  axis: [1, 0, 0]
  mass: 0.14853845
  com: [-0.078707, 0.01, 0]
  inertia: {ixx: 3.024e-05, iyy: 0.00041193, izz: 0.00041107, ixy: 4.671e-05, ixz: 0, iyz: 0}
  limits: {lower: -10, upper: 10, velocity: 1000, effort: 1000}
- name: FL_UPPER_LEG
  joint_name: FL_HFE
  joint: revolute
  origin:
    xyz: [0, 0.014, 0]
    rpy: [0, 0, 0]
  axis: [0, 1, 0]
  mass: 0.14853845
  com: [1.377e-05, 0.01935853, -0.078707]
  inertia: {ixx: 0.00041107, iyy: 0.00041193, izz: 3.024e-05, ixy: 0, ixz: 0, iyz: 4.671e-05}
  limits: {lower: -10, upper: 10, velocity: 1000, effort: 1000}
- name: FL_LOWER_LEG
  joint_name: FL_KFE
  joint: revolute
  origin:
    xyz: [0, 0.03745, -0.16]
    rpy: [0, 0, 0]
  axis: [0, 1, 0]
  mass: 0.03763607
  com: [0, 0.007899211229132053, -0.10224903071020168]
  inertia: {ixx: 0.0001488193037682854, iyy: 0.00014913921739033597, izz: 2.6900863779494345e-06, ixy: 0,
    ixz: 0, iyz: 3.0991871808848403e-06}
  limits: {lower: -10, upper: 10, velocity: 1000, effort: 1000}
- name: FR_SHOULDER
  parent: base_link
  joint_name: FR_HAA
  joint: revolute
  origin:
    xyz: [0.1946, -0.0875, 0]
    rpy: [0, 0, 0]
  axis: [1, 0, 0]
  mass: 0.14853845
  com: [-0.078707, -0.01, 0]
  inertia: {ixx: 3.024e-05, iyy: 0.00041193, izz: 0.00041107, ixy: -4.671e-05, ixz: 0, iyz: 0}
  limits: {lower: -10, upper: 10, velocity: 1000, effort: 1000}
- name: FR_UPPER_LEG
  joint_name: FR_HFE
  joint: revolute
  origin:
    xyz: [0, -0.014, 0]
    rpy: [0, 0, 0]
  axis: [0, 1, 0]
  mass: 0.14853845
  com: [-1.377e-05, -0.01935853, -0.078707]
  inertia: {ixx: 0.00041107, iyy: 0.00041193, izz: 3.024e-05, ixy: 0, ixz: 0, iyz: -4.671e-05}
  limits: {lower: -10, upper: 10, velocity: 1000, effort: 1000}
- name: FR_LOWER_LEG
  joint_name: FR_KFE
  joint: revolute
  origin:
    xyz: [0, -0.03745, -0.16]
    rpy: [0, 0, 0]
  axis: [0, 1, 0]
  mass: 0.03763607
  com: [0, -0.007899211229132053, -0.10224903071020168]
  inertia: {ixx: 0.0001488193037682854, iyy: 0.00014913921739033597, izz: 2.6900863779494345e-06, ixy: 0,
    ixz: 0, iyz: -3.0991871808848403e-06}
  limits: {lower: -10, upper: 10, velocity: 1000, effort: 1000}
- name: HL_SHOULDER
  parent: base_link
  joint_name: HL_HAA
  joint: revolute
  origin:
    xyz: [-0.1946, 0.0875, 0]
    rpy: [0, 0, 0]
  axis: [1, 0, 0]
  mass: 0.14853845
  com: [0.078707, 0.01, 0]
  inertia: {ixx: 3.024e-05, iyy: 0.00041193, izz: 0.00041107, ixy: 4.671e-05, ixz: 0, iyz: 0}
  limits: {lower: -10, upper: 10, velocity: 1000, effort: 1000}
- name: HL_UPPER_LEG
  joint_name: HL_HFE
  joint: revolute
  origin:
    xyz: [0, 0.014, 0]
    rpy: [0, 0, 0]
  axis: [0, 1, 0]
  mass: 0.14853845
  com: [1.377e-05, 0.01935853, -0.078707]
  inertia: {ixx: 0.00041107, iyy: 0.00041193, izz: 3.024e-05, ixy: 0, ixz: 0, iyz: 4.671e-05}
  limits: {lower: -10, upper: 10, velocity: 1000, effort: 1000}
- name: HL_LOWER_LEG
  joint_name: HL_KFE
  joint: revolute
  origin:
    xyz: [0, 0.03745, -0.16]
    rpy: [0, 0, 0]
  axis: [0, 1, 0]
  mass: 0.03763607
  com: [0, 0.007899211229132053, -0.10224903071020168]
  inertia: {ixx: 0.0001488193037682854, iyy: 0.00014913921739033597, izz: 2.6900863779494345e-06, ixy: 0,
    ixz: 0, iyz: 3.0991871808848403e-06}
  limits: {lower: -10, upper: 10, velocity: 1000, effort: 1000}
- name: HR_SHOULDER
  parent: base_link
  joint_name: HR_HAA
  joint: revolute
  origin:
    xyz: [-0.1946, -0.0875, 0]
    rpy: [0, 0, 0]
  axis: [1, 0, 0]
  mass: 0.14853845
  com: [0.078707, -0.01, 0]
  inertia: {ixx: 3.024e-05, iyy: 0.00041193, izz: 0.00041107, ixy: -4.671e-05, ixz: 0, iyz: 0}
  limits: {lower: -10, upper: 10, velocity: 1000, effort: 1000}
- name: HR_UPPER_LEG
  joint_name: HR_HFE
  joint: revolute
  origin:
    xyz: [0, -0.014, 0]
    rpy: [0, 0, 0]
  axis: [0, 1, 0]
  mass: 0.14853845
  com: [-1.377e-05, -0.01935853, -0.078707]
  inertia: {ixx: 0.00041107, iyy: 0.00041193, izz: 3.024e-05, ixy: 0, ixz: 0, iyz: -4.671e-05}
  limits: {lower: -10, upper: 10, velocity: 1000, effort: 1000}
- name: HR_LOWER_LEG
  joint_name: HR_KFE
  joint: revolute
  origin:
    xyz: [0, -0.03745, -0.16]
    rpy: [0, 0, 0]
  axis: [0, 1, 0]
  mass: 0.03763607
  com: [0, -0.007899211229132053, -0.10224903071020168]
  inertia: {ixx: 0.0001488193037682854, iyy: 0.00014913921739033597, izz: 2.6900863779494345e-06, ixy: 0,
    ixz: 0, iyz: -3.0991871808848403e-06}
  limits: {lower: -10, upper: 10, velocity: 1000, effort: 1000}
frames:
- name: FL_FOOT
  link: FL_LOWER_LEG
  origin:
    xyz: [0, 0.008, -0.16]
    rpy: [0, 0, 0]
- name: FR_FOOT
  link: FR_LOWER_LEG
  origin:
    xyz: [0, -0.008, -0.16]
    rpy: [0, 0, 0]
- name: HL_FOOT
  link: HL_LOWER_LEG
  origin:
    xyz: [0, 0.008, -0.16]
    rpy: [0, 0, 0]
- name: HR_FOOT
  link: HR_LOWER_LEG
  origin:
    xyz: [0, -0.008, -0.16]
    rpy: [0, 0, 0]
