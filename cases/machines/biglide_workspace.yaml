# A workspace map of the biglide of cases/machines/biglide.yaml (branch "++", both sliders
# above P) under the same wrench.  The grid runs past the reachable region (|y| up to the bars'
# reach beside the rails).  A point platform: no phi.
name: Workspace of the biglide 2-PRR
machine:
  ground:
    points: {G1: [0.2, 0.0], G2: [-0.2, 0.0]}
  legs:
    - type: PRR
      actuated: 1
      rail: {origin: G1, direction: [0.0, 1.0]}
      bar: {length: 0.35, E: 200.0e9, area: 3.0e-4, inertia: 2.5e-9}
      drive: {lead: 0.01, gear_ratio: 2, k_tor: 3.0e4}
      platform: P
    - type: PRR
      actuated: 1
      rail: {origin: G2, direction: [0.0, 1.0]}
      bar: {length: 0.35, E: 200.0e9, area: 3.0e-4, inertia: 2.5e-9}
      drive: {lead: 0.01, gear_ratio: 2, k_tor: 3.0e4}
      platform: P
workspace:
  y: {start: -0.3, stop: 0.3, points: 61}
  z: {start: -0.4, stop: 0.2, points: 61}
  branch: "++"
  near_singular_condition: 100.0
wrench: {fy: 200.0, fz: -300.0}
# the specification of the stiffness indices: every force with |f| <= 360 N may deflect P by at
# most 3.0e-6 m (example value); a point platform has no moment or rotation to specify
spec: {force: 360.0, max_deflection: 3.0e-6}
