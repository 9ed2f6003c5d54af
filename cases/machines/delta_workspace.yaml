# A rotary Delta (example values, of the kind of the pick-and-place Deltas): three motors at
# 120 deg on a circle of radius 0.2 m, their axes horizontal and tangential; steel cranks of
# 0.25 m (30 x 50 mm, the 50 mm side along the motor axis; zero: pointing outwards), each driving
# a parallelogram of two aluminium tubes (16 x 1.5 mm) of 0.6 m, 0.06 m apart along the crank
# axis, to the platform at radius 0.05 m.  Motors 2e4 N m/rad through a 10:1 gear (2e6 N m/rad at
# the crank).  Branch "---": the cranks outwards and down.  The pose sets x, y, z; the
# parallelograms hold rx = ry = rz = 0 -- and carry the moments, by pulling one bar and pushing
# the other: the constrained directions of the report.  This case: a vertical slice map over x
# and z at y = 0.
name: Delta (rotary) map
machine:
  name: Delta
  platform:
    points: {A1: [0.05, 0, 0], A2: [-0.025, 0.0433012701892, 0], A3: [-0.025, -0.0433012701892, 0]}
  ground:
    points: {B1: [0.2, 0, 0], B2: [-0.1, 0.173205080757, 0], B3: [-0.1, -0.173205080757, 0]}
  legs:
    - type: R-Pa
      actuated: 1
      base: B1
      crank: {length: 0.25, axis: [0, 1, 0], zero: [1, 0, 0], E: 210.0e9, G: 81.0e9,
              section: {shape: rectangle, b: 0.03, h: 0.05}}
      parallelogram: {length: 0.6, cross_bar: [0, 0.06, 0], E: 70.0e9, G: 26.0e9, section: {shape: tube, d: 0.016, t: 0.0015}}
      drive: {k_rot: 2.0e4, gear_ratio: 10}
      platform: A1
    - type: R-Pa
      actuated: 1
      base: B2
      crank: {length: 0.25, axis: [-0.866025403784, -0.5, 0], zero: [-0.5, 0.866025403784, 0], E: 210.0e9, G: 81.0e9,
              section: {shape: rectangle, b: 0.03, h: 0.05}}
      parallelogram: {length: 0.6, cross_bar: [-0.0519615242271, -0.03, 0], E: 70.0e9, G: 26.0e9, section: {shape: tube, d: 0.016, t: 0.0015}}
      drive: {k_rot: 2.0e4, gear_ratio: 10}
      platform: A2
    - type: R-Pa
      actuated: 1
      base: B3
      crank: {length: 0.25, axis: [0.866025403784, -0.5, 0], zero: [-0.5, -0.866025403784, 0], E: 210.0e9, G: 81.0e9,
              section: {shape: rectangle, b: 0.03, h: 0.05}}
      parallelogram: {length: 0.6, cross_bar: [0.0519615242271, -0.03, 0], E: 70.0e9, G: 26.0e9, section: {shape: tube, d: 0.016, t: 0.0015}}
      drive: {k_rot: 2.0e4, gear_ratio: 10}
      platform: A3
workspace:
  x: {start: -0.2, stop: 0.2, points: 5}
  y: 0.0
  z: {start: -0.7, stop: -0.4, points: 4}
  branch: "---"
# One exact element per bar and crank (constant sections: the FE is exact with one), to keep the
# map's FE model quick.
fem: {elements_per_bar: 1}
wrench: {fx: 20.0, fy: -15.0, fz: -50.0, mx: 1.0, my: -0.5, mz: 0.8}
# Masses (example values): a platform of 0.4 kg with a gripper (J about P, platform axes).
masses:
  platform: {m: 0.4, J: [4.0e-4, 4.0e-4, 7.0e-4]}
