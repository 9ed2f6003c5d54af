# The Gough-Stewart platform of 6ups-gough.yaml with the two-force-leg assumption relaxed
# (docs/spatial-machines.md, "The assumption study"): every joint a bearing of its own stiffness,
# and every spherical joint 20 mm off its leg's axis on a steel lever, so the legs bend.  Example
# values, no one product's: the bushings those of a preloaded ball-joint or cross-roller bearing
# in the range catalogues give (3e8 to 4e8 N/m, 5e4 N m/rad), the lever a solid steel bar 20 x 20 mm.
# A Gough-Stewart platform of the common 6-6 kind: base joints in pairs 20 deg apart on a circle
# of radius 0.5 m, platform joints in pairs 30 deg apart on one of 0.3 m, turned 60 deg, each leg
# joining a base joint to the nearer platform joint of the next pair -- example values in the
# range of machining hexapods (no one published machine's numbers).  Ball-screw legs (lead 5 mm,
# direct drive, a servo of 500 N m/rad: (2 pi / 0.005)^2 500 = 7.9e8 N/m along the leg) of
# steel tube 50 x 5 mm.
name: Gough-Stewart platform (6-UPS, 6-6), assumption study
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
detail:
  joints:
    universal: {k_trans: 4.0e8, k_rot: 5.0e4}   # N/m, N m/rad: the cross's bearings
    spherical: {k_trans: 3.0e8, k_rot: 5.0e4}   # the ball joint's
  offsets:
    spherical: [0.0, 0.0, 0.02]    # m, platform frame: the ball 20 mm above the bar's end
    lever: {E: 210.0e9, area: 4.0e-4, Iy: 1.333e-8, Iz: 1.333e-8, J: 2.25e-8}
