# RP manipulator of Craig, Introduction to Robotics, Example 6.5 (Fig. 6.7),
# eqs (6.78)-(6.89). Joint 1 revolute (theta1), joint 2 prismatic (d2) along
# the arm. The centre of mass of link 1 is at l1 from the joint-1 axis, that
# of link 2 at the variable distance d2 (the origin of frame {2}).
#
# Frames (modified DH): Z2 must be perpendicular to Z1, so the arm lies along
# Y1 (alpha1 = -90 deg turns Z2 onto Y1). The offset theta = -90 deg on joint 1
# makes the arm point along X0 at q1 = 0, so q1 is the book's theta1 measured
# from X0; gravity is -Y0, giving u = g (m1 l1 + m2 d2) sin(theta1) as (6.84).
#
# The book's centre-of-mass frames (6.78) have Z parallel to joint 1 and X along
# the arm. In frame {1} the arm is Y1, so Ixx1 and Iyy1 trade places; in frame
# {2} X2 = X1 (across the arm), Y2 = -Z1 and Z2 is the arm, so the book's
# (Ixx2, Iyy2, Izz2) are frame {2}'s (izz, ixx, iyy).
symdyn: 1
name: rp_arm
convention: modified_dh
gravity: [0, -g, 0]
#
# The parameters are runtime parameters: symbols in every equation, the LaTeX
# and the generated params struct, with these defaults (a 0.6 m, 2 kg arm and
# a 0.8 m, 1 kg slider) for simulate and check.
parameters:
  m1: {value: 2.0, runtime: true}     # kg
  m2: {value: 1.0, runtime: true}     # kg
  l1: {value: 0.3, runtime: true}     # m
  Ixx1: {value: 0.004, runtime: true} # kg m^2, about the book's X1 (along the arm)
  Iyy1: {value: 0.06, runtime: true}
  Izz1: {value: 0.06, runtime: true}  # about the joint-1 axis
  Ixx2: {value: 0.002, runtime: true} # about the book's X2 (along the slider)
  Iyy2: {value: 0.053, runtime: true}
  Izz2: {value: 0.053, runtime: true}
  g: {value: 9.81, runtime: true}     # m/s^2
links:
  - name: link1
    joint: revolute
    theta: -pi/2
    mass: m1
    com: [0, l1, 0]
    inertia: {ixx: Iyy1, iyy: Ixx1, izz: Izz1}
  - name: link2
    joint: prismatic
    alpha: -pi/2
    mass: m2
    com: [0, 0, 0]
    inertia: {ixx: Iyy2, iyy: Izz2, izz: Ixx2}
