# A 3-PRS head of the Sprint Z3 kind (example values): three vertical rails at 120 deg on a circle
# of radius 0.3 m; each slider carries a revolute whose axis is tangential (fixed to the slider,
# normal to the rail) and a steel bar of 0.5 m, 40 x 60 mm, its 60 mm side along the revolute
# axis (the bar's local z: the constraint direction), to a spherical joint on the platform at
# radius 0.12 m.  Drives 1.5e8 N/m.  Branch "+++": the sliders above the platform.  The pose
# sets z, rx, ry; the parasitic x, y, rz are solved and reported.  This case: a slice map over
# the platform's tilts rx, ry at z = -0.45 m (the parasitic x, y, rz grow with the tilt: the CSV
# gives them per point).
name: 3-PRS map
machine:
  name: 3-PRS
  platform:
    points: {A1: [0.12, 0, 0], A2: [-0.06, 0.103923048454, 0], A3: [-0.06, -0.103923048454, 0]}
  ground:
    points: {G1: [0.3, 0, 0], G2: [-0.15, 0.259807621135, 0], G3: [-0.15, -0.259807621135, 0]}
  legs:
    - type: PRS
      actuated: 1
      rail: {origin: G1, direction: [0, 0, 1]}
      revolute: {axis: [0, 1, 0]}
      bar: {length: 0.5, E: 210.0e9, G: 81.0e9, section: {shape: rectangle, b: 0.04, h: 0.06}}
      drive: {k: 1.5e8}
      platform: A1
    - type: PRS
      actuated: 1
      rail: {origin: G2, direction: [0, 0, 1]}
      revolute: {axis: [-0.866025403784, -0.5, 0]}
      bar: {length: 0.5, E: 210.0e9, G: 81.0e9, section: {shape: rectangle, b: 0.04, h: 0.06}}
      drive: {k: 1.5e8}
      platform: A2
    - type: PRS
      actuated: 1
      rail: {origin: G3, direction: [0, 0, 1]}
      revolute: {axis: [0.866025403784, -0.5, 0]}
      bar: {length: 0.5, E: 210.0e9, G: 81.0e9, section: {shape: rectangle, b: 0.04, h: 0.06}}
      drive: {k: 1.5e8}
      platform: A3
workspace:
  z: -0.45
  rx_deg: {start: -12.0, stop: 12.0, points: 5}
  ry_deg: {start: -12.0, stop: 12.0, points: 5}
  branch: "+++"
# One exact element per bar and crank (constant sections: the FE is exact with one), to keep the
# map's FE model quick.
fem: {elements_per_bar: 1}
wrench: {fx: 400.0, fy: -300.0, fz: -1500.0, mx: 20.0, my: -30.0, mz: 15.0}
# Masses (example values): the platform and spindle head 12 kg, J about P in platform axes.
masses:
  platform: {m: 12.0, J: [0.06, 0.06, 0.11]}
