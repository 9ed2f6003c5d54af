# The rotary Delta of delta.yaml (example values) with the assumption study: what the analytic
# model's ideal joints and rigid cross-bars leave out.  Every rod's ball joints as bushings in
# series (example values of the kind of a preloaded ball joint: 2e7 N/m across, 50 N m/rad), and
# the cross-bars as aluminium beams (20 x 10 mm, the 20 mm side in the parallelogram's plane) in
# place of rigid ones.  One element per member (the FE elements are exact).  Run:
#   python -m compare cases/machines/delta_assumptions.yaml [--check 1e-9] [--out DIR]
name: Delta (rotary) assumptions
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
pose: {x: 0.03, y: -0.02, z: -0.55, branch: "---"}
wrench: {fx: 20.0, fy: -15.0, fz: -50.0, mx: 1.0, my: -0.5, mz: 0.8}
fem: {elements_per_bar: 1}
detail:
  joints:
    universal: {k_trans: 2.0e7, k_rot: 50.0}
    spherical: {k_trans: 2.0e7, k_rot: 50.0}
  cross_bars: {E: 70.0e9, G: 26.0e9, section: {shape: rectangle, b: 0.01, h: 0.02}}
