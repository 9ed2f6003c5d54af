# Example 1 of Rezaei & Akbarzadeh (2013) with the detailed FE model: every part the paper takes
# as rigid or ideal made compliant, to see what each assumption costs.
name: Example 1 - what each assumption costs
robot:
  a: 0.5
  platform: {h1: 0.1, h2: 0.1, h3: 0.1732}
  offsets: {d1: 0.15, d2: 0.15, d3: 0.1}
  bars:
    length: 0.8            # or b1/b2
    count: 2               # parallel bars in each double bar
    E: 200.0e9
    area: {start: 0.00356, end: 0.001632}   # per bar, m^2, linear in x from R (x=0) to A/B
    model: tapered         # tapered | mean
  drives: {lead: 0.01, gear_ratio: 2, k_tor: 3.0e4}
pose: {y: 0.15, z: 0.30, phi_deg: 20.0, branch: "++"}
wrench: {fy: 500.0, fz: 500.0, mx: 0.0}
reference:
  source: "Rezaei & Akbarzadeh 2013, Table 3"
  theoretical: {dy: 0.740e-6, dz: 0.672e-6, dphi_deg: 216.05e-6}
  fea: {dy: 0.658e-6, dz: 0.596e-6, dphi_deg: 192.28e-6}
# Relax every assumption of the paper's model (true: the documented default section, a guess
# the paper does not give; override with {E, A, I}).  The report relaxes them one at a time and
# cumulatively in the order platform, offsets, guide_rods, columns, joints.
detail:
  platform: true        # steel plate 30 mm thick, members 100 mm deep
  offsets: true         # solid steel nut blocks 100 x 100 mm
  guide_rods: true      # two 40 mm steel shafts
  columns: true         # steel box columns 300 x 300 x 20 mm, clamped at z = 0
  joints: 1.0e5         # N m/rad at R1, A, R2, B (or "clamped")
  column_base_z: 0.0
