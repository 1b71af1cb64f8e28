# Two-link planar arm of Craig, Introduction to Robotics, Section 6.7 (Fig. 6.6):
# point masses m1, m2 at the distal ends of links of lengths l1, l2; gravity
# g along -Y0 (the book's 0vdot0 = g Y0). Everything symbolic, so the derived
# equations are exactly (6.58)-(6.62); the task is the tool-frame velocity
# (vx, vy) of Example 6.6, giving the Cartesian dynamics (6.103)-(6.109).
# The parameters are runtime parameters: symbols in every equation, the LaTeX
# and the generated params struct, with these defaults for simulate and check.
symdyn: 1
name: planar_2r
convention: modified_dh
gravity: [0, -g, 0]
parameters:
  l1: {value: 0.5, runtime: true}   # m
  l2: {value: 0.4, runtime: true}   # m
  m1: {value: 2.0, runtime: true}   # kg
  m2: {value: 1.0, runtime: true}   # kg
  g: {value: 9.81, runtime: true}   # m/s^2
links:
  - name: link1
    joint: revolute
    mass: m1
    com: [l1, 0, 0]
    inertia: point
  - name: link2
    joint: revolute
    a: l1
    mass: m2
    com: [l2, 0, 0]
    inertia: point
tool: {a: l2}
task: {frame: tool, components: [vx, vy]}
