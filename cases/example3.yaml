# Example 3 of Rezaei & Akbarzadeh (2013), Section 6.3: stiffness in y along the circle of
# Example 2 with fy = 500 N only.
# The paper prints no centre or radius for its circle (Figure 11).  We take the circle through
# Example 1's tool position (y = 0.15 m, z = 0.30 m) that is symmetric about the z axis:
# centre (0, 0.30) m, radius 0.15 m.  All of it is reachable with margin (the nearest bar comes
# within 0.4 m of its reach limit) and far from singular (cond(A) < 10).
name: Example 3 - circle, fy = 500 N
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
  circle: {centre: [0.0, 0.30], radius: 0.15, points: 72}
  phi_deg: 0.0
  # the paper's Figures 12/14/16 magnify 10^3.8; there the deformation is < 1 % of the circle and
  # cannot be seen, so the plots choose their own factor (trajectory.magnification sets one)
wrench: {fy: 500.0, fz: 0.0, mx: 0.0}
reference:
  source: "Rezaei & Akbarzadeh 2013, Section 6.3 (maxima printed in the text)"
  maxima: {dy: 6.9223e-7, dz: 0.3e-7, dphi_deg: -1.9336e-4}
