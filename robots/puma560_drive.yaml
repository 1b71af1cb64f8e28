# Unimation PUMA 560 with its drive trains: robots/puma560.yaml (Craig's modified DH,
# Armstrong-Khatib-Burdick inertias; see that file for the frames and the two deviations)
# plus the motor and gear data of the Robotics Toolbox for Python's Puma560
# (roboticstoolbox/models/DH/Puma560.py, "params of 8/95" of the MATLAB Toolbox's
# mdl_puma560.m), reflected to the joints as the Toolbox's rne and friction do:
#   armature (reflected rotor inertia)  = Jm G^2            (kg m^2)
#   viscous friction                    = B G^2             (N m s/rad)
#   Coulomb friction, qd > 0            = |G| Tc+           (N m)
#   Coulomb friction, qd < 0            = |G| |Tc-|         (N m), so tau_f = -|G| |Tc-|
# with the motor inertias Jm, gear ratios G, motor viscous friction B and motor Coulomb
# friction Tc = [Tc+, Tc-] below (per joint: Jm<i>, G<i> = |G|, B<i>, Tcp<i> = Tc+,
# Tcn<i> = -Tc-). The armatures are 0.784, 2.32, 0.577, 0.191, 0.171 and 0.194 kg m^2:
# leaving them out changes the mass matrix by 61 %. tests/test_toolbox.py compares this
# robot with the Toolbox's rne and inertia with the motor terms (skipped without
# roboticstoolbox-python); tests/test_drive.py with Pinocchio (model.armature).
symdyn: 1
name: puma560_drive
convention: modified_dh
gravity: [0, 0, -g]
parameters:
  g: 9.81
  Jm1: 200e-6
  G1: 62.6111
  B1: 1.48e-3
  Tcp1: 0.395
  Tcn1: 0.435
  Jm2: 200e-6
  G2: 107.815
  B2: 0.817e-3
  Tcp2: 0.126
  Tcn2: 0.071
  Jm3: 200e-6
  G3: 53.7063
  B3: 1.38e-3
  Tcp3: 0.132
  Tcn3: 0.105
  Jm4: 33e-6
  G4: 76.0364
  B4: 71.2e-6
  Tcp4: 11.2e-3
  Tcn4: 16.9e-3
  Jm5: 33e-6
  G5: 71.923
  B5: 82.6e-6
  Tcp5: 9.26e-3
  Tcn5: 14.5e-3
  Jm6: 33e-6
  G6: 76.686
  B6: 36.7e-6
  Tcp6: 3.96e-3
  Tcn6: 10.5e-3
links:
  - name: trunk
    joint: revolute
    mass: 0.001
    com: [0, 0, 0]
    inertia: {ixx: 0.175, iyy: 0.175, izz: 0.35}
    armature: Jm1*G1**2
    friction: {viscous: B1*G1**2, coulomb: G1*Tcp1, coulomb_negative: G1*Tcn1}
  - name: upper_arm
    joint: revolute
    alpha: -pi/2
    mass: 17.4
    com: [0.068, 0.006, 0.2275]
    inertia: {ixx: 0.13, iyy: 0.524, izz: 0.539}
    armature: Jm2*G2**2
    friction: {viscous: B2*G2**2, coulomb: G2*Tcp2, coulomb_negative: G2*Tcn2}
  - name: forearm
    joint: revolute
    a: 0.4318
    d: 0.15005
    mass: 4.8
    com: [0, 0.070, 0.0141]
    inertia: {ixx: 0.066, iyy: 0.0125, izz: 0.066}
    armature: Jm3*G3**2
    friction: {viscous: B3*G3**2, coulomb: G3*Tcp3, coulomb_negative: G3*Tcn3}
  - name: wrist_roll
    joint: revolute
    alpha: -pi/2
    a: 0.0203
    d: 0.4318
    mass: 0.82
    com: [0, 0, 0.019]
    inertia: {ixx: 0.0018, iyy: 0.0018, izz: 0.0013}
    armature: Jm4*G4**2
    friction: {viscous: B4*G4**2, coulomb: G4*Tcp4, coulomb_negative: G4*Tcn4}
  - name: wrist_pitch
    joint: revolute
    alpha: pi/2
    mass: 0.34
    com: [0, 0, 0]
    inertia: {ixx: 0.0003, iyy: 0.0003, izz: 0.0004}
    armature: Jm5*G5**2
    friction: {viscous: B5*G5**2, coulomb: G5*Tcp5, coulomb_negative: G5*Tcn5}
  - name: flange
    joint: revolute
    alpha: -pi/2
    mass: 0.09
    com: [0, 0, 0.032]
    inertia: {ixx: 0.00015, iyy: 0.00015, izz: 0.00004}
    armature: Jm6*G6**2
    friction: {viscous: B6*G6**2, coulomb: G6*Tcp6, coulomb_negative: G6*Tcn6}
