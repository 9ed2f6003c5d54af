# The cubic hexapod: six UPS legs along six edges of a cube of edge L = 0.5 m -- those that touch
# neither end of one diagonal, the ground z axis -- so that the legs are pairwise orthogonal
# (Geng & Haynes 1994; Jafari & McInroy 2003).  The cube's centre is the ground origin and the
# home pose of P; each leg runs from its edge's lower vertex pushed out by L/2 to 0.15 L short of
# its upper vertex (0.675 m).  At the cube's centre, in these axes, its stiffness has the closed
# form K = k diag(2, 2, 2, L^2/2, L^2/2, 2 L^2), k = 1 / (1/k_drive + l / (E A)) each leg's
# (tested: tests/test_spatial_machines.py).  Drives 2e7 N/m, steel tube legs 40 x 4 mm --
# example values.
name: cubic hexapod (6-UPS), at the cube centre
machine:
  name: 6-UPS cubic
  platform:
    points: {A1: [0.053033008589, -0.377629668679, 0.101036297108], A2: [-0.053033008589, -0.377629668679, 0.101036297108], A3: [-0.300520382004, 0.234742767017, 0.101036297108], A4: [-0.353553390593, 0.142886901662, 0.101036297108], A5: [0.300520382004, 0.234742767017, 0.101036297108], A6: [0.353553390593, 0.142886901662, 0.101036297108]}
  ground:
    points: {B1: [0.53033008589, -0.102062072616, -0.288675134595], B2: [-0.53033008589, -0.102062072616, -0.288675134595], B3: [0.176776695297, 0.51031036308, -0.288675134595], B4: [-0.353553390593, -0.408248290464, -0.288675134595], B5: [-0.176776695297, 0.51031036308, -0.288675134595], B6: [0.353553390593, -0.408248290464, -0.288675134595]}
  legs:
    - {type: UPS, actuated: 2, base: B1, platform: A1, drive: {k: 2.0e7},
       bar: {E: 210.0e9, G: 81.0e9, section: {shape: tube, d: 0.04, t: 0.004}}}
    - {type: UPS, actuated: 2, base: B2, platform: A2, drive: {k: 2.0e7},
       bar: {E: 210.0e9, G: 81.0e9, section: {shape: tube, d: 0.04, t: 0.004}}}
    - {type: UPS, actuated: 2, base: B3, platform: A3, drive: {k: 2.0e7},
       bar: {E: 210.0e9, G: 81.0e9, section: {shape: tube, d: 0.04, t: 0.004}}}
    - {type: UPS, actuated: 2, base: B4, platform: A4, drive: {k: 2.0e7},
       bar: {E: 210.0e9, G: 81.0e9, section: {shape: tube, d: 0.04, t: 0.004}}}
    - {type: UPS, actuated: 2, base: B5, platform: A5, drive: {k: 2.0e7},
       bar: {E: 210.0e9, G: 81.0e9, section: {shape: tube, d: 0.04, t: 0.004}}}
    - {type: UPS, actuated: 2, base: B6, platform: A6, drive: {k: 2.0e7},
       bar: {E: 210.0e9, G: 81.0e9, section: {shape: tube, d: 0.04, t: 0.004}}}
pose: {x: 0.0, y: 0.0, z: 0.0, rx_deg: 0.0, ry_deg: 0.0, rz_deg: 0.0}
wrench: {fx: 100.0, fy: -50.0, fz: -500.0, mx: 5.0, my: -2.0, mz: 10.0}
# Masses (example values, for --modes and the self-weight deflection): the platform an aluminium
# disc of radius 0.4 m and 20 mm (2700 kg/m^3: m = 27.1 kg, J = m (3 r^2 + t^2) / 12 about x and
# y, m r^2 / 2 about z, about its centre 0.1 m above P in the plane of its joints); the legs'
# steel tubes 7850 kg/m^3 (the FE model only: the analytic model's legs are massless).
masses:
  platform: {m: 27.1, J: [1.09, 1.09, 2.17], com: [0.0, 0.0, 0.101036297108]}
  bar_density: 7850.0
