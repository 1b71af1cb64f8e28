# Franka Emika Panda (7 dof) in Craig's modified DH: Franka's published kinematic table
# (https://frankaemika.github.io/docs/control_parameters.html, Denavit-Hartenberg
# parameters in Craig's convention: a, d, alpha per joint, theta = q, and the flange F
# with d = 0.107 m), so q is Franka's joint vector. Frame {0} is the robot base
# (panda_link0), Z_0 up; gravity along -Z_0, g = 9.81 m/s^2. The tool frame is the flange
# F (no Franka Hand).
#
# Inertial parameters: example-robot-data 6.0.0, robots/panda_description/urdf/panda.urdf
# (links panda_link1 .. panda_link7: mass, <inertial><origin> and <inertia>), not the
# identified set of Gaz et al. 2019. The URDF's joint origins (rpy = +-pi/2 about x,
# xyz = (0, 0, 0.333), (0, -0.316, 0), (0.0825, 0, 0), (-0.0825, 0.384, 0), (0.088, 0, 0),
# flange (0, 0, 0.107)) are exactly Rx(alpha_{i-1}) Tx(a_{i-1}) Tz(d_i) of the DH table,
# so every URDF link frame panda_link<i> coincides with the DH frame {i} (checked with
# Pinocchio at random q, 1e-15) and panda_link8 with the flange; all inertial origins have
# rpy = 0. Centres of mass and inertia tensors are therefore taken over unchanged (URDF
# and symdyn use the same tensor elements). Left out: the Franka Hand that the URDF
# attaches to panda_link8 (panda_hand 0.73 kg, two fingers 0.015 kg each: add it as a
# payload if it is mounted), the URDF's simulation damping (0.003 N m s/rad), motor
# inertia and friction.
symdyn: 1
name: panda
convention: modified_dh
gravity: [0, 0, -g]
parameters:
  g: 9.81
links:
  - name: link1
    joint: revolute
    d: 0.333
    mass: 4.970684
    com: [0.003875, 0.002081, -0.04762]
    inertia: {ixx: 0.70337, iyy: 0.70661, izz: 0.009117, ixy: -0.000139, ixz: 0.006772, iyz: 0.019169}
  - name: link2
    joint: revolute
    alpha: -pi/2
    mass: 0.646926
    com: [-0.003141, -0.02872, 0.003495]
    inertia: {ixx: 0.007962, iyy: 0.02811, izz: 0.025995, ixy: -0.003925, ixz: 0.010254, iyz: 0.000704}
  - name: link3
    joint: revolute
    alpha: pi/2
    d: 0.316
    mass: 3.228604
    com: [0.027518, 0.039252, -0.066502]
    inertia: {ixx: 0.037242, iyy: 0.036155, izz: 0.01083, ixy: -0.004761, ixz: -0.011396, iyz: -0.012805}
  - name: link4
    joint: revolute
    alpha: pi/2
    a: 0.0825
    mass: 3.587895
    com: [-0.05317, 0.104419, 0.027454]
    inertia: {ixx: 0.025853, iyy: 0.019552, izz: 0.028323, ixy: 0.007796, ixz: -0.001332, iyz: 0.008641}
  - name: link5
    joint: revolute
    alpha: -pi/2
    a: -0.0825
    d: 0.384
    mass: 1.225946
    com: [-0.011953, 0.041065, -0.038437]
    inertia: {ixx: 0.035549, iyy: 0.029474, izz: 0.008627, ixy: -0.002117, ixz: -0.004037, iyz: 0.000229}
  - name: link6
    joint: revolute
    alpha: pi/2
    mass: 1.666555
    com: [0.060149, -0.014117, -0.010517]
    inertia: {ixx: 0.001964, iyy: 0.004354, izz: 0.005433, ixy: 0.000109, ixz: -0.001158, iyz: 0.000341}
  - name: link7
    joint: revolute
    alpha: pi/2
    a: 0.088
    mass: 0.735522
    com: [0.010517, -0.004252, 0.061597]
    inertia: {ixx: 0.012516, iyy: 0.010027, izz: 0.004815, ixy: -0.000428, ixz: -0.001196, iyz: -0.000741}
tool: {d: 0.107}
