# Example 1 of Rezaei & Akbarzadeh (2013): Table 1 parameters, the pose of Table 2 and the
# wrench of Eq. 28.  SI units; degrees only in keys ending _deg.
name: Example 1 with the bars as printed (Eq. 15-17)
description: >
  The paper's pose and wrench with the bars as printed in Eq. 15-17: two parallel bars per
  double bar, each with the linear area law A(x) = 0.00356 - 0.00241 x.  This does NOT
  reproduce Table 3's numbers (they follow from one mean-area bar: cases/paper_table3.yaml).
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
  note: >-
    The bars as printed in Eq. 15-17 give this; cases/paper_table3.yaml (one mean-area bar per
    chain) reproduces the theoretical column within 0.2 %.
  pose: {y: 0.15, z: 0.30, phi_deg: 20.0}
  wrench: {fy: 500.0, fz: 500.0, mx: 0.0}
  theoretical: {dy: 0.740e-6, dz: 0.672e-6, dphi_deg: 216.05e-6}
  fea: {dy: 0.658e-6, dz: 0.596e-6, dphi_deg: 192.28e-6}
