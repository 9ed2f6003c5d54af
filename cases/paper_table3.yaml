# Example 1 of Rezaei & Akbarzadeh (2013): Table 1 parameters, the pose of Table 2 and the
# wrench of Eq. 28.  SI units; degrees only in keys ending _deg.
# The bars as the paper's printed Table 3 theoretical column implies: each double bar as ONE
# uniform bar of the mean area; this reproduces that column within 0.2 %.
name: Example 1 - Table 3, mean-area bars (the paper's theoretical column)
robot:
  a: 0.5
  platform: {h1: 0.1, h2: 0.1, h3: 0.1732}
  offsets: {d1: 0.15, d2: 0.15, d3: 0.1}
  bars:
    length: 0.8            # or b1/b2
    count: 2               # not applied by model: mean
    E: 200.0e9
    area: {start: 0.00356, end: 0.001632}   # per bar, m^2, linear in x from R (x=0) to A/B
    model: mean            # one uniform bar of area (A(0) + A(b)) / 2 per double bar
  drives: {lead: 0.01, gear_ratio: 2, k_tor: 3.0e4}
pose: {y: 0.15, z: 0.30, phi_deg: 20.0, branch: "++"}
wrench: {fy: 500.0, fz: 500.0, mx: 0.0}
reference:
  source: "Rezaei & Akbarzadeh 2013, Table 3"
  pose: {y: 0.15, z: 0.30, phi_deg: 20.0}
  wrench: {fy: 500.0, fz: 500.0, mx: 0.0}
  theoretical: {dy: 0.740e-6, dz: 0.672e-6, dphi_deg: 216.05e-6}
  fea: {dy: 0.658e-6, dz: 0.596e-6, dphi_deg: 192.28e-6}
