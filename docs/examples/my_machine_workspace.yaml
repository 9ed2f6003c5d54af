name: Workspace of my 2PRR-RRR at phi = 0
machine:
  name: 2PRR-RRR
  platform:
    points: {A1: [-0.08, 0.0], A2: [0.08, 0.0], A3: [0.05, 0.07]}
  ground:
    points: {G: [0.0, -0.30], B3: [0.40, 0.40]}
  legs:
    - type: PRR
      name: left slider
      actuated: 1
      rail: {origin: G, direction: [1.0, 0.0]}
      offset: [0.0, 0.03]
      bar: {length: 0.35, E: 200.0e9, area: {start: 4.0e-4, end: 2.0e-4}, count: 2}
      drive: {lead: 0.01, gear_ratio: 2, k_tor: 3.0e4}
      platform: A1
    - type: PRR
      name: right slider
      actuated: 1
      rail: {origin: G, direction: [1.0, 0.0]}
      offset: [0.0, 0.03]
      bar: {length: 0.35, E: 200.0e9, area: {start: 4.0e-4, end: 2.0e-4}, count: 2}
      drive: {lead: 0.01, gear_ratio: 2, k_tor: 3.0e4}
      platform: A2
    - type: RRR
      name: arm
      actuated: 1
      base: B3
      crank: {length: 0.30, E: 200.0e9, area: 1.5e-3, inertia: 2.0e-6}
      bar: {length: 0.30, E: 200.0e9, area: 3.0e-4}
      drive: {k_rot: 4.0e4, gear_ratio: 10}
      platform: A3
workspace:
  y: {start: -0.3, stop: 0.5, points: 81}
  z: {start: -0.3, stop: 0.1, points: 41}
  phi_deg: 0.0
  branch: "+-+"
wrench: {fy: 300.0, fz: -500.0, mx: 5.0}
spec: {force: 500.0, moment: 5.0, max_deflection: 2.0e-5}
