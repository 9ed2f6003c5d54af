# The workspace at a steep platform angle, phi = 75 deg: near y = -0.28 m the lines of action of
# the two bars and of chain 3 meet in one point (a parallel singularity, cond(A) -> inf).  The
# map shows the singular strip, the near-singular region around it (cond(A) > 100, hatched)
# and how the deflection grows towards it.
name: Workspace at phi = 75 deg, near a parallel singularity
robot:
  a: 0.5
  platform: {h1: 0.1, h2: 0.1, h3: 0.1732}
  offsets: {d1: 0.15, d2: 0.15, d3: 0.1}
  bars:
    length: 0.8
    count: 2
    E: 200.0e9
    area: {start: 0.00356, end: 0.001632}   # per bar, m^2, linear from R to A/B (Eq. 16-17)
    model: tapered
  drives: {lead: 0.01, gear_ratio: 2, k_tor: 3.0e4}
workspace:
  y: {start: -0.4, stop: 0.5, points: 61}
  z: {start: 0.0, stop: 0.6, points: 7}
  phi_deg: 75.0
  near_singular_condition: 100.0
wrench: {fy: 500.0, fz: 500.0, mx: 0.0}
