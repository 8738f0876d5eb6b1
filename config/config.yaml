# Default scene (issue 12: a real case that fails). Ruedlingen (canton Schaffhausen, Switzerland) artificial-rainfall landslide experiment, March
# 2009, as a 2D section along the fall line. Units SI (m, s, Pa, kg/m3, m/s), angles in degrees;
# x horizontal (toe at the left, upslope to the right), y vertical up.
#
# Sources (cited below by their key):
#  [G21]  MDPI Geosciences 2021, 11(2), 73, section 3.1 "The Ruedlingen Full Scale Experiment"
#         (https://www.mdpi.com/2076-3263/11/2/73; read through a mirror of the page): slope
#         ~38 deg, instrumented strip 35 m long x 7.5 m wide; March 2009 artificial rainfall of
#         on average 20 mm/h on the upper ~one third and 7 mm/h on the lower part; shallow
#         failure after 15 h, in the upper part of the strip, in a surficial layer of low to
#         medium plasticity silty sand (ML, PI ~10 %); a surficial, nearly planar failure ~17 m
#         long and ~7 m wide, parallel to the ground surface and to the soil-bedrock interface,
#         more than 1 m deep at most; fissured Molasse bedrock (sandstone and marlstone).
#  [S21]  Sitarenios, Casini, Askarinejad & Springman (2021), "Hydro-mechanical analysis of a
#         surficial landslide triggered by artificial rainfall: the Ruedlingen field experiment",
#         Geotechnique 71(2):96-109 (abstract, research.tudelft.nl): failure 15 h after rainfall
#         initiation in a colluvium silty sand of low plasticity; rainfall as a surface flux;
#         boundary conditions for the soil-bedrock interaction; water exfiltration from bedrock
#         fissures identified as the main trigger (pore pressure rising along the interface).
#  [A11]  Akca, Gruen, Askarinejad & Springman (2011), "Photogrammetric monitoring of an
#         artificially generated landslide", Gi4DM, Antalya: autumn 2008 and spring 2009
#         experiments, the second mobilising about 130 m3.
#  [SP12] Springman et al. (2012), "Lessons learnt from field tests in some potentially unstable
#         slopes in Switzerland", Acta Geotechnica Slovenica (abstract only reached: no numbers
#         taken from it).
#  [CP88] Carsel & Parrish (1988), Water Resources Research 24(5):755-769, class-average van
#         Genuchten parameters (sandy loam), used where no site value was reachable.
# The site's own retention curves (Askarinejad et al. 2010, UNSAT Barcelona) and triaxial
# strength parameters ([S21]'s calibration) were not reachable here: the hydraulic and
# strength parameters below are CHOICES, each said so.
scene:
  name: ruedlingen
  description: >
    Ruedlingen 2009 sprinkling experiment (Springman, Askarinejad et al., ETH Zurich): 38 deg
    forested slope, ~1.2 m of silty-sand colluvium over fissured sandstone/marlstone, 20 mm/h on
    the upper third and 7 mm/h below, bedrock exfiltration under the upper third; observed
    failure after 15 h, ~17 m long, >1 m deep, ~130 m3.

# The whole chain: rain -> F_S(t) -> failure and failed mass -> transition -> SPH per rheology
# -> interFoam cross-check of the sliding phase -> report.
stages: {infiltration: true, stability: true, runout: true}

section:
  # The 35 m instrumented strip [G21] at 38 deg [G21]: horizontal run 35 cos 38 = 27.580 m,
  # rise 35 sin 38 = 21.548 m, from (10, 0) to (37.580, 21.548).
  # CHOICE (ends of the section, not part of the experiment): a 10 m flat bench at the foot (the
  # runout bed of the failed mass; the real slope continues down to the Rhine) and a 3 m flat
  # crest above the strip (a ground intersection for the scarp clear of the right side).
  # CHOICE (soil thickness): 1.5 m measured vertically everywhere = 1.18 m normal to the 38 deg
  # slope, within the published 1-1.5 m, and the observed slip depth "more than 1 m" [G21].
  # Only the soil is meshed; its base is the soil-bedrock contact ([S21] also treats the
  # bedrock through boundary conditions on the interface).
  x_left: 0.0
  x_right: 40.58
  surface: [[0.0, 0.0], [10.0, 0.0], [37.58, 21.548], [40.58, 21.548]]
  layers:
    - {name: colluvium, material: silty_sand, bottom: [[0.0, -1.5], [10.0, -1.5], [37.58, 20.048], [40.58, 20.048]]}

boundaries:
  # The upper third of the strip [G21]: 35/3 = 11.667 m along the slope from its top, i.e.
  # horizontally 9.193 m: x in [28.387, 37.58]. The rainfall schedule below is the lower part's
  # 7 mm/h [G21]; the upper third gets rain_factor 20/7 = 2.857 (20 mm/h [G21]).
  - {name: bench, side: surface, x_range: [0.0, 10.0], condition: {type: rainfall, rain_factor: 0.0}}
  - {name: lower_slope, side: surface, x_range: [10.0, 28.387], condition: {type: rainfall, rain_factor: 1.0}}
  - {name: upper_slope, side: surface, x_range: [28.387, 37.58], condition: {type: rainfall, rain_factor: 2.857}}
  # CHOICE: the crest and the bench lie outside the sprinkled strip: no rain (factor 0).
  - {name: crest, side: surface, x_range: [37.58, 40.58], condition: {type: rainfall, rain_factor: 0.0}}
  # CHOICE (bedrock exfiltration, [S21]'s trigger): a prescribed inflow through the soil-bedrock
  # contact under the upper third, where the heavy sprinkling recharges the fissured bedrock,
  # of rain_factor x 7 mm/h per unit length of contact while the sprinklers run. rain_factor
  # 1.0 (7 mm/h of exfiltration, i.e. ~35 % of the 20 mm/h sprinkled above it) is an order of
  # magnitude, not a measurement: [S21]'s exfiltration rates were not reachable.
  - {name: contact_upper, side: base, x_range: [28.387, 37.58], condition: {type: inflow, rain_factor: 1.0}}
  # CHOICE: elsewhere the bedrock matrix is taken as impermeable against the colluvium
  # (no flow), except under the bench (outside the experiment; free drainage, so that the water
  # leaving the strip does not build a water table at the foot of the model).
  - {name: contact_lower, side: base, x_range: [10.0, 28.387], condition: {type: no_flow}}
  - {name: contact_crest, side: base, x_range: [37.58, 40.58], condition: {type: no_flow}}
  - {name: contact_bench, side: base, x_range: [0.0, 10.0], condition: {type: free_drainage}}
  # CHOICE: water reaching the foot of the bench leaves through a seepage face; the upslope end
  # of the section is sealed.
  - {name: foot, side: left, condition: {type: seepage_face}}
  - {name: upslope, side: right, condition: {type: no_flow}}

materials:
  silty_sand:
    description: >
      Colluvium, silty sand of low plasticity (ML, PI ~10 %) [G21, S21]. Hydraulic parameters:
      CHOICE, Carsel & Parrish (1988) sandy-loam class averages [CP88]. Strength: CHOICE.
    hydraulic:
      model: van_genuchten
      # CHOICE [CP88] sandy loam: K_s = 106.1 cm/d = 1.228e-5 m/s (44 mm/h: above the 20 mm/h
      # sprinkled, so the rain infiltrates), theta_s 0.41, theta_r 0.065, alpha 0.075 1/cm,
      # n 1.89, Mualem l = 0.5.
      K_s: 1.228e-5
      theta_s: 0.41
      theta_r: 0.065
      alpha: 7.5
      n: 1.89
      l: 0.5
    mechanical:
      # CHOICE: phi' = 32 deg, a typical critical-state angle of a low-plasticity silty sand
      # (the site's triaxial value was not reachable); dilation 0.
      # CHOICE (calibrated once, see below): c' = 5 kPa, an apparent cohesion for the root
      # reinforcement of the forest (forested slope [G21]); with c' = 0 a 38 deg slope could not
      # stand at phi' = 32 deg. Calibrated to the initial state only: with c' = 3 kPa the SSR
      # gave F_S = 1.006 at t = 0 (the slope just standing before any rain: not the site, which
      # stood through the autumn 2008 sprinkling [A11]) and failure 48 min into the rain; 5 kPa
      # adds ~0.17 (1 kPa per 11.9 kPa of slope-parallel shear at the contact). Not tuned to the
      # 15 h. Infinite-slope check at the contact (vertical depth 1.5 m): slope-parallel seepage
      # at full depth F = (5 + tan 32 x 8.8) / 14.0 = 0.75.
      cohesion: 5.0e+3
      friction_angle: 32.0
      dilation_angle: 0.0
      # CHOICE: E = 10 MPa, nu = 0.3 (loose colluvium; SSR factors of safety barely depend on them).
      youngs_modulus: 1.0e+7
      poisson_ratio: 0.3
      # CHOICE: dry density from the porosity theta_s = 0.41 and a grain density of 2650:
      # (1 - 0.41) x 2650 = 1564 kg/m3.
      dry_density: 1564.0
    grain:
      # CHOICE: porosity = theta_s; d_p = 0.2 mm (a silty fine sand, not given).
      particle_density: 2650.0
      porosity: 0.41
      diameter: 2.0e-4

# 7 mm/h = 1.9444e-6 m/s [G21] from the start of the sprinkling until the end of the model
# (the experiment stopped at the failure, 15 h [G21]); the upper third x 2.857 = 20 mm/h.
rainfall:
  - {start: 0.0, end: 64800.0, intensity: 1.9444e-6}

# CHOICE (initial state; not reached in the sources): a uniform suction of 1 m of water
# (~10 kPa; theta = 0.122, S_e = 0.16 in this soil), of the order of a forest soil in early
# spring after a dry spell.
initial: {type: pressure_head, value: -1.0}

time:
  end: 64800.0            # 18 h: past the observed failure at 15 h [G21]
  output_times: [21600.0, 43200.0]

sensors:
  upper_contact: [33.0, 16.6]     # 0.13 m above the contact in the upper third
  upper_mid: [33.0, 17.2]
  lower_contact: [20.0, 6.45]     # 0.13 m above the contact in the lower part

# About 5 to 6 elements across the 1.2 m of soil.
mesh:
  size: 0.25
  surface_size: 0.25

infiltration: {dt_max: 300.0}
stability:
  suction_stress: effective_saturation
  # CHOICE (run time, docs/stability.md "F_S(t)"): fields every 15 min and the F_S = 1 crossing
  # bracketed to 5 min (against a reported failure time given to the hour).
  field_interval: 900.0
  time_tolerance: 300.0
  scan_times: 8
  reported_failures:
    - {label: "experiment (15 h after the start of the rain)", time: 54000.0}
runout:
  rheologies: [saturation_power_law, bingham_biviscous]
  # CHOICE (convergence, issue 14): particles 0.1 m apart (2411 for the 25.5 m2 failed mass), the
  # coarsest spacing studied at which the median front travel is converged within 2 %. With the pressure floor of the laws of
  # I at its default (runout.pressure_floor 0: rho_b g dx / 2, the weight of half a particle layer)
  # the 1 % front at 0.2 / 0.15 / 0.1 / 0.075 m is 167.2 / 139.7 / 118.3 / 121.1 m for the
  # saturation law and 273.1 / 225.8 / 228.7 / 223.9 m for Bingham; four runs with the particles
  # moved by 1 um spread by 3.1 / 3.3 % at 0.1 m (13 % for the saturation law at 0.15 m), and the
  # median at 0.1 m (120.6 m) is -1.3 % from the one at 0.075 m (122.3 m; benchmarks/results/ruedlingen_sph_spacing.json,
  # ruedlingen_sph_perturb.json, ruedlingen_sph_perturb_dx0.075.json; sph/README.md "Pressure
  # floor"). It costs 2-4x the run time of 0.15 m (119 / 206 s against 35 / 61 s for the two laws).
  # For the saturation law only the tip (the 1 % front) converges: the medians of the 5 % front
  # (95.0 / 105.1 m) move by +9.7 % and of the peak kinetic energy by +3.4 % from 0.1 to 0.075 m
  # (the report prints them; sph/README.md, "The viscosity cap of the power law", compares the
  # harmonic pair, with which the bulk converges and the tip does not).
  # end_time is a cap: both laws stop by kinetic energy at 11-17 s; the transition's estimate is 34 s.
  particle_spacing: 0.1
  end_time: 40.0
  # CHOICE (not converged, issue 14): the power law's viscosity cap stays at the schema's
  # 1e3 Pa s, at which the spacing and perturbation studies were made. At 0.1 m the medians of four
  # runs with the particles moved by 1 um give a 1 % front of 120.6 / 120.0 / 102.2 / 120.5 m and a
  # peak kinetic energy of 3.02 / 2.74 / 2.18 / 2.56 MJ/m at caps of 1e3 / 1e4 / 1e5 / 1e6 Pa s
  # (benchmarks/results/ruedlingen_sph_perturb_cap_dx0.1.json; the report prints them). The cause
  # is the SPH's pair viscosity mu_i + mu_j at the edge of a plug at the cap; with the harmonic pair
  # (slidechain-sph viscosity_mean harmonic; transition.VISCOSITY_MEAN, not shipped until the
  # spacing studies are rerun with it) the answer stops moving from 1e5 Pa s (sph/README.md, "The
  # viscosity cap of the power law"). The cap does not clip the Bingham law, whose own bound is
  # M mu_B = 1e4 Pa s (eq. 17).
  viscosity_cap: 1.0e+3
  # CHOICE (issue 14, the schema's default written out): the pressure floor of the laws of I in
  # the SPH is the weight of half a particle layer, rho_b g dx / 2 (906 Pa at 0.1 m); interFoam keeps
  # 10 Pa (slidechain/runout/transition.py, PRESSURE_FLOOR). A value > 0 (Pa) is used by both.
  pressure_floor: 0.0
  # CHOICE: the paper's bed, the rheology's shear through the Navier slip length (0.009 m, the
  # schema's default). A Coulomb bed of the silty sand's 32 deg (bed_friction_angle: 32) stops the
  # mass within ~10 s near the slope foot (1 % front 37.5 / 43.9 / 51.9 / 59.7 m at 0.2 / 0.15 /
  # 0.1 / 0.075 m, saturation law), but does not converge in spacing either (sph/README.md, "Bed
  # friction"; benchmarks/results/ruedlingen_sph_spacing_bed32.json).
  bed_friction_angle: 0.0
  # CHOICE (run time): interFoam, cells 0.5 m (31 s per law), cross-checks the sliding phase only,
  # the first 3 s (the mass reaches the foot of the slope at ~2.5 s); its mesh covers the section,
  # not the bench the SPH extends. Converged only at finer cells (issue 14): 0.5 / 0.25 / 0.18 /
  # 0.125 / 0.09 / 0.065 m give a kinetic energy at 3 s of 2.23 / 2.70 / 3.02 / 3.29 / 3.38 / 3.43
  # MJ/m and a centroid travel of 13.6 / 15.2 / 15.9 / 16.3 / 16.5 / 16.5 m (the last halving:
  # +1.6 % and -0.03 %, the front -2.8 %), at 23 / 105 / 191 / 445 / 1059 / 2549 s of wall time per
  # law (benchmarks/results/interfoam_runout_resolution_ruedlingen.json; the report prints them):
  # the shipped 0.5 m is 35 % below the finest in kinetic energy and 17 % in centroid travel.
  interfoam_cell_size: 0.5
  interfoam_end_time: 3.0
