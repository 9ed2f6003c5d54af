# The Orthoglide's layout (Chablat and Wenger, "Architecture optimization of a 3-DOF
# translational parallel mechanism for machining applications, the Orthoglide", IEEE Trans.
# Robot. Autom. 19 (2003) 403-410): three linear drives on orthogonal rails along x, y and z,
# each carrying a parallelogram to a platform that keeps its orientation.  The dimensions are
# example values (the published prototype's were not at hand): rails through -0.5 m on their
# axes, parallelograms of 0.31 m aluminium tubes (25 x 2 mm) 0.08 m apart (each cross-bar along
# the next rail's axis), platform points 0.04 m along the rails; ball screws of 20 mm lead with
# 2e3 N m/rad (k = (2 pi / 0.02)^2 2e3 = 1.97e8 N/m).  Branch "---": the sliders behind the
# platform on their rails.
# This case: a horizontal slice map over x and y at z = 0.
name: Orthoglide map
machine:
  name: Orthoglide
  platform:
    points: {A1: [0.04, 0, 0], A2: [0, 0.04, 0], A3: [0, 0, 0.04]}
  legs:
    - type: P-Pa
      actuated: 1
      rail: {origin: [-0.5, 0, 0], direction: [1, 0, 0]}
      parallelogram: {length: 0.31, cross_bar: [0, 0.08, 0], E: 70.0e9, G: 26.0e9, section: {shape: tube, d: 0.025, t: 0.002}}
      drive: {lead: 0.02, gear_ratio: 1, k_tor: 2.0e3}
      platform: A1
    - type: P-Pa
      actuated: 1
      rail: {origin: [0, -0.5, 0], direction: [0, 1, 0]}
      parallelogram: {length: 0.31, cross_bar: [0, 0, 0.08], E: 70.0e9, G: 26.0e9, section: {shape: tube, d: 0.025, t: 0.002}}
      drive: {lead: 0.02, gear_ratio: 1, k_tor: 2.0e3}
      platform: A2
    - type: P-Pa
      actuated: 1
      rail: {origin: [0, 0, -0.5], direction: [0, 0, 1]}
      parallelogram: {length: 0.31, cross_bar: [0.08, 0, 0], E: 70.0e9, G: 26.0e9, section: {shape: tube, d: 0.025, t: 0.002}}
      drive: {lead: 0.02, gear_ratio: 1, k_tor: 2.0e3}
      platform: A3
workspace:
  x: {start: -0.06, stop: 0.06, points: 5}
  y: {start: -0.06, stop: 0.06, points: 4}
  z: 0.0
  branch: "---"
# One exact element per bar and rod (constant sections: the FE is exact with one), to keep the
# map's FE model quick.
fem: {elements_per_bar: 1}
wrench: {fx: 300.0, fy: -200.0, fz: -400.0, mx: 10.0, my: -8.0, mz: 5.0}
# Masses (example values): the platform and its spindle 6 kg (J about P, platform axes).
masses:
  platform: {m: 6.0, J: [0.02, 0.02, 0.015]}
