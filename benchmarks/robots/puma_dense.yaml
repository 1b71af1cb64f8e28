# Issue 18's measuring arm: the PUMA 560's geometry as programs write it (every twist the double
# nearest +-pi/2, so the structure recovery must find the right angles), with all three
# centre-of-mass components non-zero, full inertia tensors (every product of inertia non-zero) and
# a tool. The same arm as tests/kinematics/test_structure.py's PUMA, written by benchmarks/ops.py's targets.
symdyn: 1
name: puma_dense
gravity:
- 0
- 0
- -g
parameters:
  g: 9.81
links:
- joint: revolute
  mass: 1.0
  com:
  - 0.01
  - -0.02
  - 0.03
  inertia:
    ixx: 0.2
    iyy: 0.25
    izz: 0.35
    ixy: 0.01
    ixz: -0.02
    iyz: 0.015
- joint: revolute
  alpha: -1.5707963267948966
  mass: 17.4
  com:
  - 0.068
  - 0.006
  - -0.016
  inertia:
    ixx: 0.13
    iyy: 0.524
    izz: 0.539
    ixy: 0.01
    ixz: 0.02
    iyz: -0.01
- joint: revolute
  a: 0.4318
  d: 0.15005
  mass: 4.8
  com:
  - 0.01
  - -0.07
  - 0.014
  inertia:
    ixx: 0.066
    iyy: 0.0125
    izz: 0.066
    ixy: 0.001
    ixz: -0.002
    iyz: 0.003
- joint: revolute
  alpha: -1.5707963267948966
  a: 0.0203
  d: 0.4318
  mass: 0.82
  com:
  - 0.001
  - 0.019
  - -0.002
  inertia:
    ixx: 0.0018
    iyy: 0.0018
    izz: 0.0013
    ixy: 1.0e-05
    ixz: 2.0e-05
    iyz: -1.0e-05
- joint: revolute
  alpha: 1.5707963267948966
  mass: 0.34
  com:
  - 0.002
  - -0.001
  - 0.003
  inertia:
    ixx: 0.0003
    iyy: 0.0003
    izz: 0.0004
    ixy: 1.0e-06
    ixz: -2.0e-06
    iyz: 1.0e-06
- joint: revolute
  alpha: -1.5707963267948966
  mass: 0.09
  com:
  - 0.001
  - 0.002
  - 0.032
  inertia:
    ixx: 0.00015
    iyy: 0.00015
    izz: 4.0e-05
    ixy: 1.0e-07
    ixz: 2.0e-07
    iyz: -1.0e-07
tool:
  d: 0.1
  a: 0.02
  theta: 1.5707963267948966
