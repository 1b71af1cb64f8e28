# Spatial RPR test arm in standard DH (not a real robot): alpha_i, a_i, d_i,
# theta_i with joint i about/along z_{i-1}; full inertias, com offsets,
# friction, a tool, and symbolic link masses.
symdyn: 1
name: spatial_3dof_std
convention: standard_dh
gravity: [0, -g, -0.5*g]
parameters:
  g: 9.81
  m1: null
  m2: null
  m3: null
links:
  - name: turret
    joint: revolute
    alpha: pi/2
    a: 0.05
    d: 0.4
    mass: m1
    com: [-0.02, -0.1, 0.01]
    inertia: {ixx: 0.03, iyy: 0.02, izz: 0.03, ixy: 0.001, iyz: -0.002}
    friction: {viscous: 0.2}
  - name: boom
    joint: prismatic
    alpha: -pi/2
    a: 0.1
    d: 0.3
    theta: pi/2
    mass: m2
    com: [0.01, 0.02, -0.15]
    inertia: {cylinder: {radius: 0.03, length: 0.4, axis: z}}
    friction: {viscous: 1.0, coulomb: 0.3}
  - name: head
    joint: revolute
    a: 0.12
    mass: m3
    com: [-0.05, 0.0, 0.01]
    inertia: {ixx: 0.002, iyy: 0.004, izz: 0.004, ixz: 0.0003}
tool: {a: 0.04, d: 0.02, alpha: 0.4}
task: {frame: base, components: [vx, vy, vz]}
