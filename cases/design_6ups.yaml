# A design study of the Gough-Stewart platform of cases/machines/6ups-gough.yaml (example values,
# no one published machine's): which leg tube and which platform joint circle give the stiffest
# platform for its moving mass over a slice of its workspace?  Each design is the base case below
# with every leg's steel tube set (outer diameter d, wall d / 10: one parameter through the six
# legs' key paths, machine.legs[*]) and the platform joints moved to a circle of the design's
# radius (radius_of: each joint keeps its angle about z and its z); its map, x from -0.2 to 0.2 m
# against the turn rz from -30 to 30 deg at z = 0.6 m, runs through both models, and its row holds
# the spatial global stiffness indices (min/mean/max of k_trans_min, k_rot_min, ... over the map),
# the moving mass (platform, spindle and the six tubes, as long as the legs) and the FE - analytic
# gap.  What it answers (9 designs, about 20 s with --workers 1): the tube decides the translational
# stiffness and the mass (min k_trans_min over the map 2.6e7 -> 1.04e8 N/m, 50 -> 88 kg from d = 30
# to 70 mm); the platform circle decides the rotational stiffness almost for free (min k_rot_min
# grows about as r^2: x 4.3 from r = 0.2 to 0.4 m, the mass within 1.2 kg) while k_trans_min peaks
# near r = 0.3 m (4 % lower at 0.4 m): the Pareto front of mass against k_trans_min keeps r = 0.3
# and 0.4 m of each tube; the best k_rot_min is the widest circle on the thickest tube.
# python -m compare cases/design_6ups.yaml --out out/design_6ups --workers 1   (docs/design-studies.md)
name: Design of a 6-UPS Gough-Stewart platform -- leg tube diameter, platform radius against moving mass
study: design
base:
  name: Gough-Stewart platform (6-UPS, 6-6) over the slice x-rz at z = 0.6 m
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
    x: {start: -0.2, stop: 0.2, points: 5}
    y: 0.0
    z: 0.6
    rx_deg: 0.0
    ry_deg: 0.0
    rz_deg: {start: -30.0, stop: 30.0, points: 5}
  wrench: {fx: 200.0, fy: 100.0, fz: -800.0, mx: 10.0, my: -5.0, mz: 20.0}
  masses:
    platform: {m: 26.1, J: [0.669, 0.669, 1.33], com: [0.0, 0.0, 0.015]}
    spindle: {m: 15.0, J: [0.15, 0.15, 0.02], at: [0.0, 0.0, -0.1]}
    bar_density: 7850.0           # steel, kg/m^3
parameters:
  tube_d:                         # every leg's tube: outer diameter d, wall t = d / 10 (m)
    keys:
      - machine.legs[*].bar.section.d
      - {key: "machine.legs[*].bar.section.t", times: 0.1}
    min: 0.03
    max: 0.07
    points: 3
  platform_radius:                # the platform joints' circle (the base case's: 0.3 m)
    keys:
      - {radius_of: machine.platform.points}
    values: [0.2, 0.3, 0.4]
sampling: {method: grid}
models: [analytic, fem]
objectives:
  min_k_trans_min_fem: max        # the worst translational stiffness over the map (N/m)
  min_k_rot_min_fem: max          # the worst rotational stiffness over the map (N m/rad)
  moving_mass_kg: min
pareto: [moving_mass_kg, min_k_trans_min_fem]
