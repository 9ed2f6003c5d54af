# A Tricept (example values, of the kind of the Neos Tricept heads): three UPS legs from
# universal joints at radius 0.4 m on the ground (z = 0) to spherical joints at radius 0.15 m on
# the platform, steel tubes 60 x 5 mm, ball screws of 10 mm lead with 1e3 N m/rad
# (k = (2 pi / 0.01)^2 1e3 = 3.95e8 N/m); the passive central leg: a universal joint at the origin
# O (its first axis the ground x, its second the platform's y), a telescoping steel tube 120 x 10 mm
# fixed to the platform 0.1 m above P on its axis.  The pose sets P's x, y, z; rx, ry, rz follow
# from the central leg (rz its parasitic torsion).
# This case: a horizontal slice map over x and y at z = -0.8 m.
name: Tricept map
machine:
  name: Tricept
  platform:
    points: {A1: [0.15, 0, 0], A2: [-0.075, 0.129903810568, 0], A3: [-0.075, -0.129903810568, 0]}
  ground:
    points: {B1: [0.4, 0, 0], B2: [-0.2, 0.346410161514, 0], B3: [-0.2, -0.346410161514, 0], O: [0, 0, 0]}
  legs:
    - type: UPS
      actuated: 2
      base: B1
      bar: {E: 210.0e9, G: 81.0e9, section: {shape: tube, d: 0.06, t: 0.005}}
      drive: {lead: 0.01, gear_ratio: 1, k_tor: 1.0e3}
      platform: A1
    - type: UPS
      actuated: 2
      base: B2
      bar: {E: 210.0e9, G: 81.0e9, section: {shape: tube, d: 0.06, t: 0.005}}
      drive: {lead: 0.01, gear_ratio: 1, k_tor: 1.0e3}
      platform: A2
    - type: UPS
      actuated: 2
      base: B3
      bar: {E: 210.0e9, G: 81.0e9, section: {shape: tube, d: 0.06, t: 0.005}}
      drive: {lead: 0.01, gear_ratio: 1, k_tor: 1.0e3}
      platform: A3
    - type: UP
      base: O
      tube: {end: 0.1, E: 210.0e9, G: 81.0e9, section: {shape: tube, d: 0.12, t: 0.01}}
workspace:
  x: {start: -0.15, stop: 0.15, points: 5}
  y: {start: -0.15, stop: 0.15, points: 4}
  z: -0.8
# One exact element per bar and rod (constant sections: the FE is exact with one), to keep the
# map's FE model quick.
fem: {elements_per_bar: 1}
wrench: {fx: 500.0, fy: -400.0, fz: -2000.0, mx: 30.0, my: -20.0, mz: 40.0}
# Masses (example values): the spindle head 25 kg (J about P, platform axes).
masses:
  platform: {m: 25.0, J: [0.4, 0.4, 0.3]}
