# A biglide (2-PRR) with a point platform: two parallel vertical rails at y = +/-0.2 m, each
# slider driven by a ball screw (the paper's drive: lead 10 mm, gear ratio 2, k_tor 3e4 N m/rad,
# 2.96e9 N/m at the nut), a steel bar of 0.35 m and 300 mm^2 from each slider down to the tool
# point P, where the two bars are pinned to each other (example values).  Branch "++": both
# sliders above P.  A point platform has 2 DOF: the pose is {y, z} (no phi), the wrench
# {fy, fz} (no moment).
name: Biglide 2-PRR, parallel rails, ball screws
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
pose: {y: 0.02, z: 0.0, branch: "++"}
wrench: {fy: 200.0, fz: -300.0}
