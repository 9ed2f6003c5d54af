# Example 4 of Rezaei & Akbarzadeh (2013), Section 6.4: the circle of Examples 2-3 with its
# centre shifted by 0.2 m in y (so centre (0.2, 0.30) m, radius 0.15 m), phi = pi/20 = 9 deg,
# W = [500 N, 500 N, 0].  Reachable all round (bar 1 keeps 0.35 m of margin at y = 0.35 m).
name: Example 4 - shifted circle, phi = 9 deg, fy = fz = 500 N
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
trajectory:
  circle: {centre: [0.2, 0.30], radius: 0.15, points: 72}
  phi_deg: 9.0
  # the paper's Figures 12/14/16 magnify 10^3.8; there the deformation is < 1 % of the circle and
  # cannot be seen, so the plots choose their own factor (trajectory.magnification sets one)
wrench: {fy: 500.0, fz: 500.0, mx: 0.0}
reference:
  source: "Rezaei & Akbarzadeh 2013, Section 6.4 (maxima printed in the text)"
  maxima: {dy: 7.902e-7, dz: 7.598e-7, dphi_deg: -2.13e-4}
