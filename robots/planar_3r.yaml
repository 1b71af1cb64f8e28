# Three-link planar arm of Craig, Introduction to Robotics, Programming
# Exercise (Part 6), on the arm of Example 3.3 (Fig. 3.6): l1 = l2 = 0.5 m,
# m1 = 4.6 kg, m2 = 2.3 kg, m3 = 1.0 kg, g = 9.8 m/s^2. Links 1 and 2 are point
# masses at their distal ends (1Pc1 = l1 X1, 2Pc2 = l2 X2); link 3 has its centre
# of mass at the origin of frame {3} and inertia diag(0.05, 0.1, 0.1) kg m^2.
# Gravity along -Y0 as in Section 6.7.
symdyn: 1
name: planar_3r
convention: modified_dh
gravity: [0, -g, 0]
parameters:
  l1: 0.5
  l2: 0.5
  m1: 4.6
  m2: 2.3
  m3: 1.0
  g: 9.8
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
  - name: link3
    joint: revolute
    a: l2
    mass: m3
    com: [0, 0, 0]
    inertia: {ixx: 0.05, iyy: 0.1, izz: 0.1}
