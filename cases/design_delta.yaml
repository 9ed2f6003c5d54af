# A design study of the rotary Delta of cases/machines/delta.yaml (example values): which
# parallelogram tube and which crank length give the stiffest platform -- in the directions the
# Delta moves in (k_trans_min) and in those it does not (the parallelograms' couples,
# k_constrained_rot_min: the rotations they hold)?  Each design is the base case with every leg's
# aluminium rods set (outer diameter d, wall 0.09375 d as the base case's: one parameter through
# the three legs' key paths, machine.legs[*]) and every crank's length; its small map (x = -0.1
# .. 0.1 m by z = -0.65 .. -0.55 m) runs through both models, and its row holds the global indices of a machine of lower
# mobility (compare/studies/design/lower.py: min/mean/max over the map of k_trans_min,
# k_actuated_min, k_constrained_rot_min, worst_deflection, ...) and the FE - analytic gap.  The
# legs are massless in both models: no moving mass per design (the tube diameter stands for it on
# the Pareto front).  Small enough for the test that runs every case (4 designs of 4 poses).
# python -m compare cases/design_delta.yaml --out out/design_delta --workers 1   (docs/design-studies.md)
name: Design of a rotary Delta -- parallelogram tube and crank length against its constrained-direction stiffness
study: design
base:
  name: Delta (rotary) over x, z at y = 0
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
    x: {start: -0.1, stop: 0.1, points: 2}
    y: 0.0
    z: {start: -0.65, stop: -0.55, points: 2}
    branch: "---"
  fem: {elements_per_bar: 1}
  wrench: {fx: 20.0, fy: -15.0, fz: -50.0, mx: 1.0, my: -0.5, mz: 0.8}
parameters:
  rod_d:                          # every parallelogram rod: outer diameter d, wall t = 0.09375 d (the base 1.5 of 16 mm)
    keys:
      - machine.legs[*].parallelogram.section.d
      - {key: "machine.legs[*].parallelogram.section.t", times: 0.09375}
    values: [0.012, 0.02]
  crank_length:                   # every crank (the base case's: 0.25 m)
    keys: ["machine.legs[*].crank.length"]
    values: [0.22, 0.28]
sampling: {method: grid}
models: [analytic, fem]
objectives:
  min_k_constrained_rot_min_fem: max   # the parallelograms' worst rotational stiffness over the map (N m/rad)
  min_k_trans_min_fem: max             # the worst translational stiffness over the map (N/m)
  rod_d: min                           # the thinnest rods (the legs' mass)
pareto: [rod_d, min_k_constrained_rot_min_fem]
