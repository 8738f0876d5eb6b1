# A second slope, to show that a new slope is "edit YAML, run": a natural hillside 4 m high at
# 38 deg, 1.5 m of residual silty sand on weathered bedrock, no drainage layer. Illustrative
# parameters (typical values for a residual silty sand; Carsel & Parrish 1988 sandy loam class
# for the hydraulics), not a benchmark. Units SI; x horizontal, y up.
scene:
  name: steep_bedrock
  description: "Residual silty sand (1.5 m) on weathered bedrock, 38 deg, 4 m high; 20 mm/h for 12 h."

section:
  x_left: 0.0
  x_right: 12.0
  # run of the slope: 4 / tan(38 deg) = 5.12 m
  surface: [[0.0, 2.0], [3.0, 2.0], [8.12, 6.0], [12.0, 6.0]]
  layers:
    - {name: soil, material: silty_sand, bottom: [[0.0, 0.5], [3.0, 0.5], [8.12, 4.5], [12.0, 4.5]]}
    - {name: bedrock, material: weathered_rock, bottom: [[0.0, -1.0], [12.0, -1.0]], mesh_size: 0.35}

boundaries:
  - {name: ground, side: surface, condition: {type: rainfall}}
  # water leaving the soil layer at the toe face; the rock's faces are sealed
  - {name: toe_face, side: left, layers: [soil], condition: {type: seepage_face}}
  - {name: rock_left, side: left, layers: [bedrock], condition: {type: no_flow}}
  - {name: right_side, side: right, condition: {type: no_flow}}
  - {name: rock_base, side: base, condition: {type: no_flow}}

materials:
  silty_sand:
    hydraulic: {model: van_genuchten, K_s: 1.2e-5, theta_s: 0.41, theta_r: 0.065, alpha: 7.5, n: 1.89, l: 0.5}
    mechanical: {cohesion: 4.0e+3, friction_angle: 32.0, dilation_angle: 0.0, youngs_modulus: 2.0e+7, poisson_ratio: 0.3, dry_density: 1550.0}
    grain: {particle_density: 2650.0, porosity: 0.41, diameter: 2.0e-4}
  weathered_rock:
    hydraulic: {model: van_genuchten, K_s: 1.0e-7, theta_s: 0.15, theta_r: 0.01, alpha: 1.0, n: 1.5, l: 0.5}
    mechanical: {cohesion: 2.0e+5, friction_angle: 40.0, dilation_angle: 0.0, youngs_modulus: 1.0e+9, poisson_ratio: 0.25, dry_density: 2300.0}

# 20 mm/h = 5.556e-6 m/s during 12 h after a dry day
rainfall:
  - {start: 0.0, end: 43200.0, intensity: 5.5556e-6}

initial: {type: hydrostatic, water_table: 0.0}

time:
  end: 86400.0
  output_times: [10800.0, 21600.0, 43200.0]

sensors:
  mid_slope: [5.5, 3.2]
  crest: [10.0, 5.5]

mesh:
  size: 0.25
  surface_size: 0.1
  surface_band: 1.0
