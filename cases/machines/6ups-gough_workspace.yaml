# The Gough-Stewart platform of 6ups-gough.yaml (example values; see that file) mapped over a slice
# of its pose space: x from -0.3 to 0.3 m against the turn rz about the vertical from -90 to 90 deg,
# at y = 0, z = 0.6 m, rx = ry = 0.  At rz = +-90 deg the force matrix A loses rank (the platform
# gains an infinitesimal screw motion about the vertical: the quarter-turn singularity Fichter (1986)
# found for such 6-6 platforms): the map draws those rows grey (refused as singular); cond(A) and
# the deflections rise towards them.
name: Gough-Stewart platform (6-UPS, 6-6), slice x-rz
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
workspace:
  x: {start: -0.3, stop: 0.3, points: 21}
  y: 0.0
  z: 0.6
  rx_deg: 0.0
  ry_deg: 0.0
  rz_deg: {start: -90.0, stop: 90.0, points: 37}
wrench: {fx: 200.0, fy: 100.0, fz: -800.0, mx: 10.0, my: -5.0, mz: 20.0}
