# A workspace map of the Table 1 machine at Example 1's orientation (phi = 20 deg) under its
# wrench: where it is reachable, how well conditioned, how stiff, and how far the FE model is
# from the analytic one.  The grid runs past the reachable region on purpose, so that its
# boundary shows.  With rigid, endless rails (the paper's model) nothing depends on z: a shift
# in z moves the nuts by the same amount; 14 rows in z are enough to see that.
name: Workspace of Example 1's machine at phi = 20 deg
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
  y: {start: -0.6, stop: 0.6, points: 49}
  z: {start: -0.4, stop: 0.9, points: 14}
  phi_deg: 20.0
  near_singular_condition: 100.0
wrench: {fy: 500.0, fz: 500.0, mx: 0.0}
