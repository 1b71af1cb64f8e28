# Planar 3R robot of Craig, Introduction to Robotics, MATLAB Exercise 6B
# (the arm of Figs. 3.6-3.8): L1 = 4, L2 = 3, L3 = 2 m; m1 = 20, m2 = 15,
# m3 = 10 kg; CIzz = 0.5, 0.2, 0.1 kg m^2; centres of mass at the link
# mid-points; gravity along -Y0 (g = 9.81 m/s^2). The tool frame {H} is at the
# end of link 3. Only Izz is given and only Izz acts in planar motion; the
# other moments are set as for a slender link (ixx = 0, iyy = izz) so that the
# tensors are physically possible.
symdyn: 1
name: matlab_3r
convention: modified_dh
gravity: [0, -g, 0]
parameters:
  L1: 4
  L2: 3
  L3: 2
  m1: 20
  m2: 15
  m3: 10
  Izz1: 0.5
  Izz2: 0.2
  Izz3: 0.1
  g: 9.81
links:
  - name: link1
    joint: revolute
    mass: m1
    com: [L1/2, 0, 0]
    inertia: {ixx: 0, iyy: Izz1, izz: Izz1}
  - name: link2
    joint: revolute
    a: L1
    mass: m2
    com: [L2/2, 0, 0]
    inertia: {ixx: 0, iyy: Izz2, izz: Izz2}
  - name: link3
    joint: revolute
    a: L2
    mass: m3
    com: [L3/2, 0, 0]
    inertia: {ixx: 0, iyy: Izz3, izz: Izz3}
tool: {a: L3}
