# The 6-RUS of 6rus.yaml (example values; see that file) along a helix: two turns of radius 30 mm
# about the vertical through (0, 0), rising 10 mm per turn from z = 0.33 m, the platform turned
# rz = 5 deg throughout -- a drilling or thread-milling path.  Branch "+-+-+-".
name: 6-RUS, helix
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
trajectory:
  helix: {centre: [0.0, 0.0, 0.33], radius: 0.03, normal: [0, 0, 1], pitch: 0.01, turns: 2, points: 49}
  rz_deg: 5.0
  branch: "+-+-+-"
wrench: {fx: 50.0, fy: 80.0, fz: -300.0, mx: 3.0, my: -4.0, mz: 6.0}
