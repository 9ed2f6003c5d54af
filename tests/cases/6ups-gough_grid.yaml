# A 3D grid of positions of the Gough-Stewart platform of 6ups-gough.yaml (example values; see
# that file) at one orientation (rz = 10 deg): x, y from -0.1 to 0.1 m, z from 0.5 to 0.7 m, with a
# deflection limit that bounds the largest regular sphere and cube (tests/test_spatial_global_indices.py).
name: Gough-Stewart platform (6-UPS, 6-6), 3D grid of positions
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
  x: {start: -0.1, stop: 0.1, points: 3}
  y: {start: -0.1, stop: 0.1, points: 3}
  z: {start: 0.5, stop: 0.7, points: 3}
  rx_deg: 0.0
  ry_deg: 0.0
  rz_deg: 10.0
wrench: {fx: 200.0, fy: 100.0, fz: -800.0, mx: 10.0, my: -5.0, mz: 20.0}
spec: {force: 800.0, moment: 20.0, max_deflection: 1.2e-05}
