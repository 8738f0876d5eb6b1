# Verification: Griffiths & Lane (1999), Geotechnique 49(3), Example 1 (../shared/REFERENCES.md):
# homogeneous 2:1 slope (26.57 deg), H = 10 m, crest width 1.2 H, base width 3.2 H, no
# foundation layer; gamma = 20 kN/m3, c' = 10 kPa, phi' = 20 deg, psi = 0, E = 1e5 kPa,
# nu = 0.3. FE SSR F = 1.35-1.40, Bishop-Morgenstern charts 1.38. Dry: no infiltration.
scene:
  name: griffiths_lane_ex1
  description: "Griffiths & Lane (1999) Example 1: 2:1 slope without foundation, c/(gamma H) = 0.05."

stages: {infiltration: false, stability: true, runout: false}

section:
  x_left: 0.0
  x_right: 32.0
  # the toe sits on the base at x = 0 (the layer pinches out there)
  surface: [[0.0, 0.0], [20.0, 10.0], [32.0, 10.0]]
  layers:
    - {name: slope, material: gl_soil, bottom: [[0.0, 0.0], [32.0, 0.0]]}

boundaries:
  - {name: face, side: surface, condition: {type: no_flow}}
  - {name: back, side: right, condition: {type: no_flow}}
  - {name: base, side: base, condition: {type: no_flow}}

materials:
  gl_soil:
    # hydraulic properties are irrelevant to this dry case but every material carries them
    hydraulic: {model: van_genuchten, K_s: 1.0e-6, theta_s: 0.4, theta_r: 0.0, alpha: 1.0, n: 2.0}
    # gamma = 20 kN/m3 dry: dry_density = 20e3 / 9.81 = 2038.7 kg/m3
    mechanical: {cohesion: 1.0e+4, friction_angle: 20.0, dilation_angle: 0.0, youngs_modulus: 1.0e+8, poisson_ratio: 0.3, dry_density: 2038.7}

time:
  end: 1.0

mesh:
  size: 1.0
  surface_size: 0.5
  surface_band: 3.0
