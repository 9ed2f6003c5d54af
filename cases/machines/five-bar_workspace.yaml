# A workspace map of the five-bar of cases/machines/five-bar.yaml (branch "-+", both elbows
# outwards) under the same wrench: where both legs reach, how well the force matrix is
# conditioned, how stiff the tool point is and how far the FE model is from the analytic one.
# The grid runs past the reachable region.  A point platform: no phi.
name: Workspace of the five-bar 2-RRR
machine:
  ground:
    points: {B1: [0.15, 0.0], B2: [-0.15, 0.0]}
  legs:
    - type: RRR
      actuated: 1
      base: B1
      crank: {length: 0.25, E: 200.0e9, area: 1.2e-3, inertia: 4.0e-7}
      bar: {length: 0.3, E: 200.0e9, area: 3.0e-4, inertia: 2.5e-9}
      drive: {k_rot: 4.0e4, gear_ratio: 5}
      platform: P
    - type: RRR
      actuated: 1
      base: B2
      crank: {length: 0.25, E: 200.0e9, area: 1.2e-3, inertia: 4.0e-7}
      bar: {length: 0.3, E: 200.0e9, area: 3.0e-4, inertia: 2.5e-9}
      drive: {k_rot: 4.0e4, gear_ratio: 5}
      platform: P
workspace:
  y: {start: -0.3, stop: 0.3, points: 61}
  z: {start: 0.05, stop: 0.55, points: 51}
  branch: "-+"
  near_singular_condition: 100.0
wrench: {fy: 200.0, fz: -300.0}
# the specification of the stiffness indices: every force with |f| <= 360 N may deflect P by at
# most 2.0e-4 m (example value); a point platform has no moment or rotation to specify
spec: {force: 360.0, max_deflection: 2.0e-4}
