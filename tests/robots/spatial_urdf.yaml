# URDF-convention test arm (not a real robot): joint origins with rotations, axes that are
# not along z (one negative, one oblique), a prismatic joint, full inertias, friction and a
# tool given as an origin.
symdyn: 1
name: spatial_urdf
convention: urdf
gravity: [0, 0, -g]
parameters:
  g: 9.81
links:
  - name: base
    joint: revolute
    origin: {xyz: [0, 0, 0.2]}
    axis: [0, 0, 1]
    mass: 3.0
    com: [0.01, 0.0, 0.05]
    inertia: {ixx: 0.02, iyy: 0.03, izz: 0.025, ixy: 0.001}
    friction: {viscous: 0.2, coulomb: 0.1}
  - name: shoulder
    joint: revolute
    origin: {xyz: [0.05, 0.02, 0.1], rpy: [1.5707963267948966, 0, 0.3]}
    axis: [0, -1, 0]
    mass: 2.0
    com: [0.15, 0.01, -0.02]
    inertia: {ixx: 0.01, iyy: 0.04, izz: 0.045, ixz: 0.002}
  - name: slide
    joint: prismatic
    origin: {xyz: [0.3, 0, 0], rpy: [0, -0.4, 0]}
    axis: [1, 0, 0]
    mass: 1.5
    com: [0.05, 0, 0.01]
    inertia: {box: {x: 0.2, y: 0.05, z: 0.05}}
    friction: {viscous: 1.0}
  - name: wrist
    joint: revolute
    origin: {xyz: [0.1, 0.0, 0.02], rpy: [0.2, 0.1, -0.3]}
    axis: [0.6, 0, 0.8]
    mass: 0.8
    com: [0.02, 0.01, 0.03]
    inertia: {ixx: 0.002, iyy: 0.003, izz: 0.0025, ixy: 0.0002, iyz: -0.0001}
tool: {xyz: [0.05, 0, 0.08], rpy: [0, 1.5707963267948966, 0]}
task: {frame: tool, components: [vx, vy, vz, wx]}
