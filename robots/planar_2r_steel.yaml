# Planar 2R robot of Craig, Introduction to Robotics, MATLAB Exercise 6A:
# solid steel links (rho = 7806 kg/m^3) of width w = thickness t = 0.05 m and
# lengths L1 = 1.0 m, L2 = 0.5 m, jointed at their very edges, so each centre
# of mass is at the link mid-point and each inertia is that of a uniform box
# (Example 6.2). Gravity along -Y0; g is a runtime parameter (default 9.81) so
# the generated code can run the exercise without (g = 0) and with gravity.
# The task is the base-frame tip velocity (x, y) of the resolved-rate scheme.
symdyn: 1
name: planar_2r_steel
convention: modified_dh
gravity: [0, -g, 0]
parameters:
  rho: 7806
  w: 0.05
  t: 0.05
  L1: 1.0
  L2: 0.5
  g: {value: 9.81, runtime: true}
links:
  - name: link1
    joint: revolute
    mass: rho*L1*w*t
    com: [L1/2, 0, 0]
    inertia: {box: {x: L1, y: w, z: t}}
  - name: link2
    joint: revolute
    a: L1
    mass: rho*L2*w*t
    com: [L2/2, 0, 0]
    inertia: {box: {x: L2, y: w, z: t}}
tool: {a: L2}
task: {frame: base, components: [vx, vy]}
