# Spatial RRPR test arm (not a real robot): twists of +-90 deg, link offsets, a
# prismatic third joint with an offset, full inertia tensors with products,
# centre-of-mass offsets in every axis, viscous and Coulomb friction, a tool
# with a twist, gravity along -Z0, a runtime payload mass and a symbolic-free
# numeric set otherwise.
symdyn: 1
name: spatial_4dof
convention: modified_dh
gravity: [0, 0, -g]
parameters:
  g: 9.81
  m4: {value: 1.2, runtime: true}
links:
  - name: base_yaw
    joint: revolute
    d: 0.3
    mass: 4.0
    com: [0.01, -0.02, -0.1]
    inertia: {ixx: 0.05, iyy: 0.06, izz: 0.04, ixy: 0.002, ixz: -0.001, iyz: 0.003}
    friction: {viscous: 0.4, coulomb: 0.2}
  - name: shoulder
    joint: revolute
    alpha: -pi/2
    a: 0.1
    d: 0.05
    theta: 0.3
    mass: 3.0
    com: [0.15, 0.02, 0.01]
    inertia: {ixx: 0.01, iyy: 0.05, izz: 0.05, ixy: -0.003, ixz: 0.001, iyz: -0.002}
    friction: {viscous: 0.3, coulomb: 0.1}
  - name: slide
    joint: prismatic
    alpha: pi/2
    a: 0.05
    d: 0.2
    mass: 2.0
    com: [0.0, 0.01, -0.05]
    inertia: {box: {x: 0.05, y: 0.06, z: 0.3}}
    friction: {viscous: 2.0, coulomb: 0.5}
  - name: wrist
    joint: revolute
    alpha: -pi/2
    a: 0.02
    d: 0.1
    mass: m4
    com: [0.0, 0.03, 0.02]
    inertia: {ixx: 0.004, iyy: 0.005, izz: 0.003, ixy: 0.0005, ixz: 0.0002, iyz: -0.0004}
    friction: {viscous: 0.1, coulomb: 0.05}
tool: {alpha: pi/2, a: 0.03, d: 0.08, theta: 0.2}
task: {frame: tool, components: [vx, vz, wy, wz]}
