# Verification: Celia, Bouloutas & Zarba (1990) van Genuchten infiltration column
# (../shared/REFERENCES.md). A 1 m column, initial psi = -10 m, top psi = -0.75 m,
# bottom psi = -10 m, 1 day. Reference: head profile at t = 1 d, front at 0.55-0.60 m depth.
scene:
  name: celia_column
  description: "Celia et al. (1990) 1D vG infiltration as a 2D column 5 cm wide."

stages: {infiltration: true, stability: false, runout: false}

section:
  x_left: 0.0
  x_right: 0.05
  surface: [[0.0, 1.0], [0.05, 1.0]]
  layers:
    - {name: column, material: celia_soil, bottom: [[0.0, 0.0], [0.05, 0.0]]}

boundaries:
  - {name: top, side: surface, condition: {type: pressure_head, value: -0.75}}
  - {name: bottom, side: base, condition: {type: pressure_head, value: -10.0}}
  - {name: walls_left, side: left, condition: {type: no_flow}}
  - {name: walls_right, side: right, condition: {type: no_flow}}

materials:
  celia_soil:
    hydraulic: {model: van_genuchten, K_s: 9.22e-5, theta_s: 0.368, theta_r: 0.102, alpha: 3.35, n: 2.0, l: 0.5}

initial: {type: pressure_head, value: -10.0}

time:
  end: 86400.0
  output_times: [43200.0]

sensors:
  depth_0p3: [0.025, 0.7]
  depth_0p55: [0.025, 0.45]

mesh:
  size: 0.0125
  surface_size: 0.0125
