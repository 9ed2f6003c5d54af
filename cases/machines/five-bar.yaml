# A symmetric five-bar (2-RRR) with a point platform, of the kind whose stiffness Gosselin (1990,
# "Stiffness mapping for parallel manipulators", IEEE T-RA 6(3)) maps: actuated revolutes at
# (+/-0.15, 0) m, cranks of 0.25 m and bars of 0.3 m, the two bars pinned to each other at the
# tool point P.  The cranks bend (steel, A = 1200 mm^2, I = 4e-7 m^4), the bars are steel rods
# of 300 mm^2 pinned at both ends, the drives servo motors of 4e4 N m/rad through a 5:1 gear
# (1e6 N m/rad at the crank) -- example values.  Branch "-+": both elbows outwards.  A point
# platform has 2 DOF: the pose is {y, z} (no phi), the wrench {fy, fz} (no moment).
name: Five-bar 2-RRR, symmetric, bending cranks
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
pose: {y: 0.02, z: 0.35, branch: "-+"}
wrench: {fy: 200.0, fz: -300.0}
