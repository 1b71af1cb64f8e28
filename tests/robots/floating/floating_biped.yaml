# A small floating-base test robot (not a real one): a base body on a free-flyer with two
# two-joint legs (one with a prismatic knee), dense centres of mass and full inertia tensors,
# gravity off the z axis, friction and armature, feet frames and a frame on the base.
symdyn: 1
name: floating_biped
convention: urdf
gravity: [0.3, -0.2, -9.81]
base: {joint: floating, name: pelvis, mass: 3.2, com: [0.02, -0.01, 0.05],
       inertia: {ixx: 0.05, iyy: 0.04, izz: 0.03, ixy: 0.002, ixz: -0.001, iyz: 0.003}}
links:
  - name: lhip
    parent: pelvis
    joint: revolute
    origin: {xyz: [0.0, 0.1, -0.05], rpy: [0.1, 0.0, 0.2]}
    axis: [1, 0, 0]
    mass: 0.8
    com: [0.01, 0.02, -0.1]
    inertia: {ixx: 0.004, iyy: 0.005, izz: 0.002, ixy: 0.0002, ixz: 0.0001, iyz: -0.0003}
    friction: {viscous: 0.05, coulomb: 0.1}
  - name: lknee
    joint: revolute
    origin: {xyz: [0.0, 0.0, -0.25], rpy: [0, 0, 0]}
    axis: [0, 1, 0]
    mass: 0.5
    com: [0.0, 0.01, -0.12]
    inertia: {ixx: 0.003, iyy: 0.003, izz: 0.001, ixz: 0.0002}
    armature: 0.01
  - name: rhip
    parent: pelvis
    joint: revolute
    origin: {xyz: [0.0, -0.1, -0.05], rpy: [0, 0.3, 0]}
    axis: [0.6, 0.8, 0]
    mass: 0.8
    com: [-0.01, 0.0, -0.1]
    inertia: {ixx: 0.004, iyy: 0.005, izz: 0.002, ixy: -0.0002}
  - name: rshin
    joint: prismatic
    origin: {xyz: [0.0, 0.0, -0.25], rpy: [0, 0, 0]}
    axis: [0, 0, 1]
    mass: 0.4
    com: [0.01, 0.0, -0.1]
    inertia: {ixx: 0.002, iyy: 0.002, izz: 0.0005}
frames:
  - {name: lfoot, link: lknee, origin: {xyz: [0.02, 0, -0.24]}}
  - {name: rfoot, link: rshin, origin: {xyz: [0, 0.01, -0.2], rpy: [0.1, 0.2, 0.3]}}
  - {name: imu, link: pelvis, origin: {xyz: [0.05, 0, 0.1], rpy: [0, 0, 1.5707963267948966]}}
