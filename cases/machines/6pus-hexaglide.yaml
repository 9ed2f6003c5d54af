# A hexaglide: six sliders on six parallel horizontal rails (along x, in the plane z = 0, 0.2 m
# apart), each carrying a strut of fixed length 0.75 m up to the platform, whose joints lie on a
# circle of radius 0.15 m -- the layout of the ETH hexaglide (Honegger, Codourey & Burdet 1997),
# with example values for its dimensions.  Branch "+--++-": each slider on the side of its
# platform joint that keeps the struts spread (cond(A) = 16.8 at home, the best of the 64
# branches there).  Linear drives 5e7 N/m, steel tube struts 30 x 3 mm.
name: hexaglide (6-PUS)
machine:
  name: 6-PUS hexaglide
  platform:
    points: {A1: [-0.0513030214989, -0.140953893118, 0], A2: [-0.140953893118, -0.0513030214989, 0], A3: [0.140953893118, -0.0513030214989, 0], A4: [0.140953893118, 0.0513030214989, 0], A5: [-0.140953893118, 0.0513030214989, 0], A6: [-0.0513030214989, 0.140953893118, 0]}
  ground:
    points: {G1: [0.0, -0.5, 0.0], G2: [0.0, -0.3, 0.0], G3: [0.0, -0.1, 0.0], G4: [0.0, 0.1, 0.0], G5: [0.0, 0.3, 0.0], G6: [0.0, 0.5, 0.0]}
  legs:
    - {type: PUS, actuated: 1, rail: {origin: G1, direction: [1.0, 0.0, 0.0]}, platform: A1,
       drive: {k: 5.0e7}, bar: {length: 0.75, E: 210.0e9, G: 81.0e9, section: {shape: tube, d: 0.03, t: 0.003}}}
    - {type: PUS, actuated: 1, rail: {origin: G2, direction: [1.0, 0.0, 0.0]}, platform: A2,
       drive: {k: 5.0e7}, bar: {length: 0.75, E: 210.0e9, G: 81.0e9, section: {shape: tube, d: 0.03, t: 0.003}}}
    - {type: PUS, actuated: 1, rail: {origin: G3, direction: [1.0, 0.0, 0.0]}, platform: A3,
       drive: {k: 5.0e7}, bar: {length: 0.75, E: 210.0e9, G: 81.0e9, section: {shape: tube, d: 0.03, t: 0.003}}}
    - {type: PUS, actuated: 1, rail: {origin: G4, direction: [1.0, 0.0, 0.0]}, platform: A4,
       drive: {k: 5.0e7}, bar: {length: 0.75, E: 210.0e9, G: 81.0e9, section: {shape: tube, d: 0.03, t: 0.003}}}
    - {type: PUS, actuated: 1, rail: {origin: G5, direction: [1.0, 0.0, 0.0]}, platform: A5,
       drive: {k: 5.0e7}, bar: {length: 0.75, E: 210.0e9, G: 81.0e9, section: {shape: tube, d: 0.03, t: 0.003}}}
    - {type: PUS, actuated: 1, rail: {origin: G6, direction: [1.0, 0.0, 0.0]}, platform: A6,
       drive: {k: 5.0e7}, bar: {length: 0.75, E: 210.0e9, G: 81.0e9, section: {shape: tube, d: 0.03, t: 0.003}}}
pose: {x: 0.02, y: 0.01, z: 0.4, rx_deg: 2.0, ry_deg: -3.0, rz_deg: 4.0, branch: "+--++-"}
wrench: {fx: 300.0, fy: -100.0, fz: -600.0, mx: 5.0, my: 10.0, mz: -8.0}
# Masses (example values, for --modes and the self-weight deflection): the platform an aluminium
# disc of radius 0.16 m and 20 mm (2700 kg/m^3: m = 4.34 kg, J = m (3 r^2 + t^2) / 12 about x and
# y, m r^2 / 2 about z, about its centre at P); 3 kg on each slider; the struts' steel tubes
# 7850 kg/m^3 (the FE model only: the analytic model's legs are massless).
masses:
  platform: {m: 4.34, J: [0.0279, 0.0279, 0.0556]}
  carriages: 3.0
  bar_density: 7850.0
