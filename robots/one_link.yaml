# One-link "manipulator" of Craig, Introduction to Robotics, Exercise 6.12
# (Fig. 6.9): total mass m = 1, centre of mass 1Pc = [2, 0, 0], inertia about
# the centre of mass diag(1, 2, 2). The exercise asks only for accelerations,
# so no gravity is given.
symdyn: 1
name: one_link
convention: modified_dh
links:
  - name: link1
    joint: revolute
    mass: 1
    com: [2, 0, 0]
    inertia: {ixx: 1, iyy: 2, izz: 2}
