# A Gough-Stewart platform of the common 6-6 kind: base joints in pairs 20 deg apart on a circle
# of radius 0.5 m, platform joints in pairs 30 deg apart on one of 0.3 m, turned 60 deg, each leg
# joining a base joint to the nearer platform joint of the next pair -- example values in the
# range of machining hexapods (no one published machine's numbers).  Ball-screw legs (lead 5 mm,
# direct drive, a servo of 500 N m/rad: (2 pi / 0.005)^2 500 = 7.9e8 N/m along the leg) of
# steel tube 50 x 5 mm.
name: Gough-Stewart platform (6-UPS, 6-6)
machine:
  name: 6-UPS Gough-Stewart
  platform:
    points: {A1: [0.212132034356, -0.212132034356, 0], A2: [0.212132034356, 0.212132034356, 0], A3: [0.0776457135308, 0.289777747887, 0], A4: [-0.289777747887, 0.0776457135308, 0], A5: [-0.289777747887, -0.0776457135308, 0], A6: [0.0776457135308, -0.289777747887, 0]}
  ground:
    points: {B1: [0.492403876506, -0.0868240888335, 0], B2: [0.492403876506, 0.0868240888335, 0], B3: [-0.171010071663, 0.469846310393, 0], B4: [-0.321393804843, 0.383022221559, 0], B5: [-0.321393804843, -0.383022221559, 0], B6: [-0.171010071663, -0.469846310393, 0]}
  legs:
    - {type: UPS, actuated: 2, base: B1, platform: A1, drive: {lead: 0.005, gear_ratio: 1, k_tor: 500.0},
       bar: {E: 210.0e9, G: 81.0e9, section: {shape: tube, d: 0.05, t: 0.005}}}
    - {type: UPS, actuated: 2, base: B2, platform: A2, drive: {lead: 0.005, gear_ratio: 1, k_tor: 500.0},
       bar: {E: 210.0e9, G: 81.0e9, section: {shape: tube, d: 0.05, t: 0.005}}}
    - {type: UPS, actuated: 2, base: B3, platform: A3, drive: {lead: 0.005, gear_ratio: 1, k_tor: 500.0},
       bar: {E: 210.0e9, G: 81.0e9, section: {shape: tube, d: 0.05, t: 0.005}}}
    - {type: UPS, actuated: 2, base: B4, platform: A4, drive: {lead: 0.005, gear_ratio: 1, k_tor: 500.0},
       bar: {E: 210.0e9, G: 81.0e9, section: {shape: tube, d: 0.05, t: 0.005}}}
    - {type: UPS, actuated: 2, base: B5, platform: A5, drive: {lead: 0.005, gear_ratio: 1, k_tor: 500.0},
       bar: {E: 210.0e9, G: 81.0e9, section: {shape: tube, d: 0.05, t: 0.005}}}
    - {type: UPS, actuated: 2, base: B6, platform: A6, drive: {lead: 0.005, gear_ratio: 1, k_tor: 500.0},
       bar: {E: 210.0e9, G: 81.0e9, section: {shape: tube, d: 0.05, t: 0.005}}}
pose: {x: 0.02, y: -0.01, z: 0.6, rx_deg: 3.0, ry_deg: -2.0, rz_deg: 5.0}
wrench: {fx: 200.0, fy: 100.0, fz: -800.0, mx: 10.0, my: -5.0, mz: 20.0}
# Masses (example values, for --modes and the self-weight deflection): the platform an aluminium
# disc of radius 0.32 m and 30 mm (2700 kg/m^3: m = 26.1 kg, J = m (3 r^2 + t^2) / 12 about x
# and y, m r^2 / 2 about z, about its centre 15 mm above P); a spindle of 15 kg hanging 0.1 m
# below P (J about its own centre); the legs' steel tubes 7850 kg/m^3 (the FE model only: the
# analytic model's legs are massless).
masses:
  platform: {m: 26.1, J: [0.669, 0.669, 1.33], com: [0.0, 0.0, 0.015]}
  spindle: {m: 15.0, J: [0.15, 0.15, 0.02], at: [0.0, 0.0, -0.1]}
  bar_density: 7850.0
