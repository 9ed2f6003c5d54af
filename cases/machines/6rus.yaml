# A 6-RUS: six motors in pairs 30 deg apart on a circle of radius 0.4 m, their axes horizontal and
# tangential, cranks of 0.2 m (zero: pointing outwards) that bend and twist, rods of 0.45 m to
# platform joints in pairs 40 deg apart on a circle of 0.2 m -- example values of the kind of the
# Hexa and the 6-RUS pick-and-place robots.  Motors 2e4 N m/rad through a 5:1 gear (5e5 N m/rad
# at the crank); steel rectangular cranks 30 x 50 mm, tube rods 25 x 2.5 mm.  Branch "+-+-+-".
name: 6-RUS
machine:
  name: 6-RUS
  platform:
    points: {A1: [0.187938524157, -0.0684040286651, 0], A2: [0.187938524157, 0.0684040286651, 0], A3: [-0.0347296355334, 0.196961550602, 0], A4: [-0.153208888624, 0.128557521937, 0], A5: [-0.153208888624, -0.128557521937, 0], A6: [-0.0347296355334, -0.196961550602, 0]}
  ground:
    points: {B1: [0.386370330516, -0.103527618041, 0], B2: [0.386370330516, 0.103527618041, 0], B3: [-0.103527618041, 0.386370330516, 0], B4: [-0.282842712475, 0.282842712475, 0], B5: [-0.282842712475, -0.282842712475, 0], B6: [-0.103527618041, -0.386370330516, 0]}
  legs:
    - type: RUS
      actuated: 1
      base: B1
      crank: {length: 0.2, axis: [0.258819045103, 0.965925826289, -0], zero: [0.965925826289, -0.258819045103, 0], E: 210.0e9, G: 81.0e9,
              section: {shape: rectangle, b: 0.03, h: 0.05}}
      bar: {length: 0.45, E: 210.0e9, G: 81.0e9, section: {shape: tube, d: 0.025, t: 0.0025}}
      drive: {k_rot: 2.0e4, gear_ratio: 5}
      platform: A1
    - type: RUS
      actuated: 1
      base: B2
      crank: {length: 0.2, axis: [-0.258819045103, 0.965925826289, 0], zero: [0.965925826289, 0.258819045103, 0], E: 210.0e9, G: 81.0e9,
              section: {shape: rectangle, b: 0.03, h: 0.05}}
      bar: {length: 0.45, E: 210.0e9, G: 81.0e9, section: {shape: tube, d: 0.025, t: 0.0025}}
      drive: {k_rot: 2.0e4, gear_ratio: 5}
      platform: A2
    - type: RUS
      actuated: 1
      base: B3
      crank: {length: 0.2, axis: [-0.965925826289, -0.258819045103, 0], zero: [-0.258819045103, 0.965925826289, 0], E: 210.0e9, G: 81.0e9,
              section: {shape: rectangle, b: 0.03, h: 0.05}}
      bar: {length: 0.45, E: 210.0e9, G: 81.0e9, section: {shape: tube, d: 0.025, t: 0.0025}}
      drive: {k_rot: 2.0e4, gear_ratio: 5}
      platform: A3
    - type: RUS
      actuated: 1
      base: B4
      crank: {length: 0.2, axis: [-0.707106781187, -0.707106781187, 0], zero: [-0.707106781187, 0.707106781187, 0], E: 210.0e9, G: 81.0e9,
              section: {shape: rectangle, b: 0.03, h: 0.05}}
      bar: {length: 0.45, E: 210.0e9, G: 81.0e9, section: {shape: tube, d: 0.025, t: 0.0025}}
      drive: {k_rot: 2.0e4, gear_ratio: 5}
      platform: A4
    - type: RUS
      actuated: 1
      base: B5
      crank: {length: 0.2, axis: [0.707106781187, -0.707106781187, 0], zero: [-0.707106781187, -0.707106781187, 0], E: 210.0e9, G: 81.0e9,
              section: {shape: rectangle, b: 0.03, h: 0.05}}
      bar: {length: 0.45, E: 210.0e9, G: 81.0e9, section: {shape: tube, d: 0.025, t: 0.0025}}
      drive: {k_rot: 2.0e4, gear_ratio: 5}
      platform: A5
    - type: RUS
      actuated: 1
      base: B6
      crank: {length: 0.2, axis: [0.965925826289, -0.258819045103, 0], zero: [-0.258819045103, -0.965925826289, 0], E: 210.0e9, G: 81.0e9,
              section: {shape: rectangle, b: 0.03, h: 0.05}}
      bar: {length: 0.45, E: 210.0e9, G: 81.0e9, section: {shape: tube, d: 0.025, t: 0.0025}}
      drive: {k_rot: 2.0e4, gear_ratio: 5}
      platform: A6
pose: {x: 0.01, y: -0.02, z: 0.35, rx_deg: 2.0, ry_deg: 3.0, rz_deg: -5.0, branch: "+-+-+-"}
wrench: {fx: 50.0, fy: 80.0, fz: -300.0, mx: 3.0, my: -4.0, mz: 6.0}
# Masses (example values, for --modes and the self-weight deflection): the platform an aluminium
# disc of radius 0.22 m and 15 mm (2700 kg/m^3: m = 6.16 kg, J = m (3 r^2 + t^2) / 12 about x and
# y, m r^2 / 2 about z, about its centre at P); steel rods and cranks 7850 kg/m^3 (the FE model
# only: the analytic model's legs are massless).
masses:
  platform: {m: 6.16, J: [0.0746, 0.0746, 0.149]}
  bar_density: 7850.0
  crank_density: 7850.0
