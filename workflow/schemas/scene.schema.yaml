$schema: "https://json-schema.org/draft/2020-12/schema"
title: slidechain scene
description: >
  One 2D landslide scene: a layered section, its materials, boundary conditions, rainfall,
  initial state, sensors, mesh sizes, output times and the numerical settings of every stage.
  SI units throughout (m, s, Pa, kg/m3, m/s); angles in degrees. Coordinates: x horizontal,
  y vertical UP (elevation). Keys without a default are required. Cross-key rules (materials
  defined, polylines, sensors inside, every boundary piece covered) are checked in
  slidechain/core/scene.py after this schema.
type: object
additionalProperties: false
required: [scene, section, boundaries, materials, time]

$defs:
  point:
    type: array
    description: "[x, y] in m (y is elevation, up)."
    items: {type: number, minimum: -1.0e+5, maximum: 1.0e+5}
    minItems: 2
    maxItems: 2
  polyline:
    type: array
    description: "Vertices [x, y] (m), left to right, from x_left to x_right."
    items: {$ref: "#/$defs/point"}
    minItems: 2
    maxItems: 10000
  name:
    type: string
    pattern: "^[A-Za-z][A-Za-z0-9_]{0,39}$"
    description: "Identifier: a letter, then letters, digits or underscores (at most 40)."

properties:
  scene:
    type: object
    additionalProperties: false
    required: [name]
    properties:
      name:
        type: string
        pattern: "^[a-z0-9][a-z0-9_-]{0,63}$"
        description: "Scene name; results go to results/<name>/. Lower case, digits, _ or -."
      description:
        type: string
        default: ""
        description: "Free text: what this scene is and where its data come from."

  stages:
    type: object
    additionalProperties: false
    default: {}
    description: "Which stages this scene runs. A stage that is off is not planned at all."
    properties:
      infiltration: {type: boolean, default: true, description: "Run the Richards infiltration stage."}
      stability: {type: boolean, default: true, description: "Run strength-reduction stability (needs mechanical properties)."}
      runout: {type: boolean, default: true, description: "Run propagation when stability finds a failure."}

  section:
    type: object
    additionalProperties: false
    required: [x_left, x_right, surface, layers]
    description: >
      Layered 2D section between two vertical sides. The ground surface is a polyline from
      x_left to x_right; each layer (from the top down) lies between the previous polyline and
      its own bottom polyline; the last layer's bottom is the base of the section.
    properties:
      x_left: {type: number, minimum: -1.0e+5, maximum: 1.0e+5, description: "Left side x (m)."}
      x_right: {type: number, minimum: -1.0e+5, maximum: 1.0e+5, description: "Right side x (m); > x_left."}
      surface: {$ref: "#/$defs/polyline"}
      layers:
        type: array
        minItems: 1
        maxItems: 50
        items:
          type: object
          additionalProperties: false
          required: [name, material, bottom]
          properties:
            name: {$ref: "#/$defs/name"}
            material: {$ref: "#/$defs/name"}
            bottom: {$ref: "#/$defs/polyline"}
            mesh_size:
              type: number
              exclusiveMinimum: 0
              maximum: 1000
              description: "Element size inside this layer (m); default: mesh.size."

  boundaries:
    type: array
    minItems: 1
    maxItems: 100
    description: >
      Named boundary segments with their hydraulic condition. Together they must cover the
      whole outer boundary exactly once. Mechanical fixity follows from the side: base fixed
      in x and y, left and right sides on rollers (fixed in x), surface free.
    items:
      type: object
      additionalProperties: false
      required: [name, side, condition]
      properties:
        name: {$ref: "#/$defs/name"}
        side:
          type: string
          enum: [surface, base, left, right]
          description: "Which part of the outer boundary this segment lies on."
        x_range:
          type: array
          items: {type: number}
          minItems: 2
          maxItems: 2
          description: "[x0, x1] (m) for surface/base segments; default: the whole side."
        layers:
          type: array
          items: {$ref: "#/$defs/name"}
          minItems: 1
          description: "For left/right segments: the layers whose side it is; default: all."
        condition:
          type: object
          additionalProperties: false
          required: [type]
          properties:
            type:
              type: string
              enum: [rainfall, no_flow, pressure_head, total_head, free_drainage, seepage_face, inflow]
              description: >
                rainfall: flux from the rainfall schedule (times rain_factor), switching to
                psi = 0 (ponding, excess leaves as runoff) when the soil cannot take it; no_flow;
                pressure_head (psi = value, m); total_head (psi + y = value, m); free_drainage
                (unit gradient); seepage_face (outflow at psi = 0 where saturated, else no flow);
                inflow (base, left or right only: a prescribed inflow per unit boundary length of
                rain_factor times the rainfall schedule's intensity, e.g. exfiltration from
                bedrock fed by the same rain; no ponding switch, the head there is free to rise
                above 0).
            value:
              type: number
              minimum: -1.0e+4
              maximum: 1.0e+4
              description: "Head (m) for pressure_head / total_head; not used by other types."
            rain_factor:
              type: number
              minimum: 0
              maximum: 100
              description: >
                Multiplier (-) of the rainfall schedule's intensity on this segment. rainfall:
                optional, 1 when absent (rain per unit horizontal area = rain_factor x
                intensity: rain that varies along the surface); inflow: required (inflow per
                unit boundary length = rain_factor x intensity, m/s). Other types take none.
            profile:
              type: object
              additionalProperties: false
              required: [axis, points]
              description: "Piecewise-linear head along the segment instead of a constant value (pressure_head / total_head)."
              properties:
                axis: {type: string, enum: [x, y], description: "Coordinate the profile is given against."}
                points:
                  type: array
                  minItems: 2
                  description: "[[coordinate (m), head (m)], ...] with increasing coordinates."
                  items: {$ref: "#/$defs/point"}

  materials:
    type: object
    minProperties: 1
    description: "Materials by name; every layer names one."
    propertyNames: {$ref: "#/$defs/name"}
    additionalProperties:
      type: object
      additionalProperties: false
      required: [hydraulic]
      properties:
        description: {type: string, default: "", description: "Source of the data."}
        hydraulic:
          type: object
          additionalProperties: false
          required: [model, K_s, theta_s, theta_r, alpha]
          properties:
            model:
              type: string
              enum: [van_genuchten, gardner]
              description: "van_genuchten: van Genuchten-Mualem (paper eqs. 2-5); gardner: exponential K = K_s exp(alpha psi)."
            K_s: {type: number, exclusiveMinimum: 0, maximum: 100, description: "Saturated hydraulic conductivity (m/s)."}
            theta_s: {type: number, exclusiveMinimum: 0, maximum: 1, description: "Saturated volumetric water content (-)."}
            theta_r: {type: number, minimum: 0, exclusiveMaximum: 1, description: "Residual volumetric water content (-); < theta_s."}
            alpha: {type: number, exclusiveMinimum: 0, maximum: 1000, description: "van Genuchten / Gardner alpha (1/m of pressure head)."}
            n: {type: number, exclusiveMinimum: 1, maximum: 20, default: 2.0, description: "van Genuchten n (-), > 1; m = 1 - 1/n."}
            l: {type: number, minimum: -10, maximum: 10, default: 0.5, description: "Mualem pore-connectivity l (-)."}
            specific_storage: {type: number, minimum: 0, maximum: 1, default: 0.0, description: "Specific storage (1/m) for psi > 0."}
        mechanical:
          type: object
          additionalProperties: false
          required: [cohesion, friction_angle, dry_density]
          properties:
            cohesion: {type: number, minimum: 0, maximum: 1.0e+9, description: "Effective cohesion c' (Pa)."}
            friction_angle: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 90, description: "Effective friction angle phi' (degrees)."}
            dilation_angle: {type: number, minimum: 0, exclusiveMaximum: 90, default: 0.0, description: "Dilation angle (degrees); <= friction angle."}
            youngs_modulus: {type: number, exclusiveMinimum: 0, maximum: 1.0e+12, default: 1.0e+7, description: "Young's modulus E (Pa)."}
            poisson_ratio: {type: number, minimum: 0, exclusiveMaximum: 0.5, default: 0.3, description: "Poisson ratio (-)."}
            dry_density: {type: number, exclusiveMinimum: 0, maximum: 5000, description: "Dry bulk density (kg/m3); unit weight = (dry_density + theta rho_w) g."}
        grain:
          type: object
          additionalProperties: false
          description: "Grain properties for the flowing mass (rheology, eq. 16)."
          properties:
            particle_density: {type: number, exclusiveMinimum: 0, maximum: 10000, default: 2650.0, description: "Grain density rho_p (kg/m3)."}
            porosity: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.4, description: "Porosity kappa (-) in eq. 16."}
            diameter: {type: number, exclusiveMinimum: 0, maximum: 1, default: 5.0e-4, description: "Mean grain diameter d_p (m) in the inertial number."}

  rainfall:
    type: array
    default: []
    maxItems: 10000
    description: "Piecewise-constant rainfall; gaps between intervals have no rain."
    items:
      type: object
      additionalProperties: false
      required: [start, end, intensity]
      properties:
        start: {type: number, minimum: 0, description: "Interval start (s).", maximum: 3.2e+8}
        end: {type: number, exclusiveMinimum: 0, description: "Interval end (s); > start.", maximum: 3.2e+8}
        intensity: {type: number, minimum: 0, maximum: 1.0e-2, description: "Rainfall intensity (m/s); 30 mm/h = 8.333e-6 m/s."}

  initial:
    type: object
    additionalProperties: false
    default: {type: pressure_head, value: -1.0}
    required: [type]
    description: "Initial hydraulic state."
    properties:
      type:
        type: string
        enum: [pressure_head, theta, hydrostatic]
        description: "pressure_head: uniform psi = value; theta: uniform water content = value (> theta_r in every material); hydrostatic: psi = water_table - y."
      value: {type: number, minimum: -1.0e+4, maximum: 1.0e+4, description: "psi (m) or theta (-), per type."}
      water_table: {type: number, minimum: -1.0e+5, maximum: 1.0e+5, description: "Water-table elevation y (m) for type hydrostatic."}

  time:
    type: object
    additionalProperties: false
    required: [end]
    properties:
      end: {type: number, exclusiveMinimum: 0, maximum: 3.2e+8, description: "End of the pre-failure simulation (s)."}
      output_times:
        type: array
        default: []
        items: {type: number, minimum: 0}
        maxItems: 1000
        description: "Times (s) at which infiltration fields are written; the end time is always written."

  sensors:
    type: object
    default: {}
    description: "Named sensor points {name: [x, y]} (m), inside the section."
    propertyNames: {$ref: "#/$defs/name"}
    additionalProperties: {$ref: "#/$defs/point"}

  measurements:
    type: array
    default: []
    maxItems: 100
    description: >
      Measured series at a sensor, drawn over the model's in the sensors figure and compared in
      the report (RMS over the measured times): the values inline, each with its source in the
      label.
    items:
      type: object
      additionalProperties: false
      required: [sensor, quantity, label, t, value]
      properties:
        sensor: {$ref: "#/$defs/name", description: "A key of sensors."}
        quantity: {type: string, enum: [theta, suction_kPa], description: "Volumetric water content (-) or suction (kPa; negative: pore pressure)."}
        label: {type: string, minLength: 1, maxLength: 200, description: "What and where from (e.g. 'Park (1999) Fig. 7, digitised')."}
        t: {type: array, minItems: 1, maxItems: 10000, items: {type: number, minimum: 0, maximum: 3.2e+8}, description: "Times (s) from the start of the model, non-decreasing."}
        value: {type: array, minItems: 1, maxItems: 10000, items: {type: number, minimum: -1.0e+6, maximum: 1.0e+6}, description: "Measured values, one per time."}

  mesh:
    type: object
    additionalProperties: false
    default: {}
    properties:
      size: {type: number, exclusiveMinimum: 0, maximum: 1000, default: 0.05, description: "Global element size (m)."}
      surface_size: {type: number, exclusiveMinimum: 0, maximum: 1000, default: 0.05, description: "Element size at the ground surface (m)."}
      surface_band: {type: number, minimum: 0, maximum: 1000, default: 0.0, description: "Depth below the surface (m) over which the size grows from surface_size to size."}
      algorithm:
        type: string
        enum: [frontal_delaunay, delaunay, meshadapt]
        default: frontal_delaunay
        description: "gmsh 2D algorithm (fixed, single-threaded: the same scene gives the same mesh)."
      optimize: {type: boolean, default: true, description: "Run gmsh's Laplacian smoothing passes."}

  infiltration:
    type: object
    additionalProperties: false
    default: {}
    description: "Richards solver numerics (FreeFEM)."
    properties:
      dt_initial: {type: number, exclusiveMinimum: 0, default: 1.0, description: "First time step (s).", maximum: 1.0e+6}
      dt_min: {type: number, exclusiveMinimum: 0, default: 1.0e-3, description: "Floor of the time step (s); reaching it stops the run with an error.", maximum: 1.0e+6}
      dt_max: {type: number, exclusiveMinimum: 0, default: 60.0, description: "Ceiling of the time step (s).", maximum: 1.0e+7}
      max_iterations: {type: integer, minimum: 2, maximum: 1000, default: 20, description: "Picard iterations before a step is rejected."}
      tol_head: {type: number, exclusiveMinimum: 0, default: 1.0e-5, description: "Convergence: max |delta psi| (m).", maximum: 1.0}
      tol_theta: {type: number, exclusiveMinimum: 0, default: 1.0e-9, description: "Convergence: max water-content residual (-).", maximum: 1.0}
      dt_grow: {type: number, minimum: 1, maximum: 10, default: 1.3, description: "dt factor after an easy step."}
      dt_shrink: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.5, description: "dt factor after a hard or rejected step."}
      iter_low: {type: integer, minimum: 1, default: 5, description: "Steps converging in at most this many iterations grow dt.", maximum: 1000}
      iter_high: {type: integer, minimum: 1, default: 10, description: "Steps needing more than this many iterations shrink dt.", maximum: 1000}
      mass_tolerance: {type: number, exclusiveMinimum: 0, default: 1.0e-6, description: "Cumulative relative mass-balance error above which the run fails.", maximum: 1.0}
      ponding: {type: boolean, default: true, description: "Rainfall switches to psi = 0 when the soil cannot take it (the excess is runoff)."}
      element:
        type: string
        enum: [P1]
        default: P1
        description: "Finite element of the Richards solver (P1 Lagrange, lumped storage)."

  stability:
    type: object
    additionalProperties: false
    default: {}
    description: "Strength-reduction (SSR) numerics (FreeFEM)."
    properties:
      suction_stress:
        type: string
        enum: [effective_saturation, saturation, none]
        default: effective_saturation
        description: >
          Effective stress where the pore pressure u_w < 0 (sigma' = sigma - chi u_w, tension
          positive; chi = 1 where u_w >= 0): effective_saturation = Bishop with chi = S_e
          (Lu & Likos' suction stress -S_e s); saturation = Bishop with chi = S = theta / theta_s
          (the degree of saturation; dry soil at theta_r keeps a suction stress); none = chi = 0
          in suction (only positive pore pressure counts).
      srf_initial: {type: number, exclusiveMinimum: 0, default: 0.8, description: "First strength reduction factor tried (-).", maximum: 100}
      srf_step: {type: number, exclusiveMinimum: 0, default: 0.2, description: "Bracketing step in SRF (-).", maximum: 10}
      srf_tolerance: {type: number, exclusiveMinimum: 0, default: 0.005, description: "Bisection stops when the bracket is this narrow (-).", maximum: 1.0}
      max_iterations: {type: integer, minimum: 10, maximum: 100000, default: 500, description: "Plastic iterations per SRF; not converging within them means failure (printed with every F_S)."}
      tolerance: {type: number, exclusiveMinimum: 0, default: 1.0e-4, description: "Convergence: max|dU| / max|U| per iteration (-) (Griffiths & Lane's criterion).", maximum: 1.0}
      residual_tolerance: {type: number, exclusiveMinimum: 0, maximum: 1.0, default: 1.0e-2, description: "Convergence also needs ||R|| / ||F|| below this (-)."}
      srf_min: {type: number, exclusiveMinimum: 0, maximum: 100, default: 0.2, description: "Below this SRF the slope is reported unstable as built (-)."}
      srf_max: {type: number, exclusiveMinimum: 0, maximum: 1000, default: 10.0, description: "Above this SRF the search stops: no failure found (-)."}
      predict_window: {type: integer, minimum: 0, maximum: 1000, default: 0, description: "Iterations of the early non-convergence prediction; 0 = off (faster, lower F_S)."}
      diverge_window: {type: integer, minimum: 0, maximum: 1000, default: 0, description: "Window (iterations) of the divergence test: a trial stops as not converged when the smallest unrelaxed increment max|K^-1 R|/max|U| of the last window exceeds 1.25 times that of the window before; 0 = off (the default: every failed trial runs to max_iterations; the test cut a Park wet trial that converges in 491 iterations)."}
      method: {type: string, enum: [initial_stiffness, newton], default: initial_stiffness, description: "Iteration of each trial SRF: initial_stiffness = Griffiths & Lane (elastic matrix factorised once, Aitken relaxation; failure = no convergence within max_iterations); newton = Newton-Raphson with the consistent tangent of the return mapping, a line search and load steps with cutting (failure = the load step cut below its floor; max_iterations, tolerance and residual_tolerance are not used). Newton is experimental: with the material's flow rule it holds the Griffiths & Lane tolerances, but with c' = 0 (the cohesionless slope, Park's sand) it stalls far below the collapse SRF (F_S 1.348 for 1.586; no Park wet trial converges); with flow_rule associated, newton_line_search energy and min_cohesion 50 Pa it converges there (1.620; Park wet 1.742 against Bishop 1.731 with the same floor), in seconds with newton_loading single (Park F_S(t) 18 s against 120 s); docs/stability.md, Newton."}
      flow_rule: {type: string, enum: [material, associated], default: material, description: "Plastic flow of the SSR: material = each material's dilation_angle (reduced with the SRF); associated = psi = phi at every SRF (the flow rule of limit analysis and, implicitly, of Bishop's method). With method newton and c' = 0, only associated flow with a min_cohesion converges (docs/stability.md, Newton)."}
      min_cohesion: {type: number, minimum: 0, maximum: 1.0e+5, default: 0.0, description: "Cohesion floor (Pa) of the SSR and of its Bishop cross-check: c' = max(c', min_cohesion) everywhere before the reduction. Small against gamma H it must be: on Park's 0.85 m-high lab slope 50 Pa raises the dry Bishop F from 1.063 to 1.203. It moves the apex of the yield surface off zero stress, where a c' = 0 soil has no stress to return to and Newton stalls; it raises F_S (cohesionless slope: +0.016 per 50 Pa, benchmarks/ssr_newton.py --associated). 0 = the materials' cohesion."}
      newton_line_search: {type: string, enum: [residual, energy], default: residual, description: "Line search of method newton: residual = backtracking on ||R||_2; energy = the root of the energy slope -dU . R along the step (regula falsi within 0-4 steps), valid only with flow_rule associated, where a load step minimises a convex potential (Park wet state: 12 Newton iterations against 116)."}
      newton_loading: {type: string, enum: [steps, single], default: steps, description: "Loading of each trial SRF of method newton: steps = gravity and pore pressure in load steps with cutting (failure = the step cut below its floor); single = one Newton solve at the full load from the unloaded state, the convex minimisation of the one-increment problem that has a solution only below the limit load (limit analysis), failure = its divergence (newton_divergence_factor); needs flow_rule associated and newton_line_search energy. Same F_S as steps on every verification case (1.4266, 1.3891, 1.6203) and Park wet (1.7421 against 1.7405, search start within the bisection tolerance), 60-150x faster with the compiled tangent used with associated flow (Park wet 5.3 s against 468 s; docs/stability.md, Newton, single load step)."}
      newton_divergence_factor: {type: number, minimum: 2.0, maximum: 1.0e+8, default: 1000.0, description: "newton_loading single only: the trial's solve has diverged (SRF above the collapse) once max|u| exceeds this times max(max|u| at its start, the elastic max|u|). A converged trial just below the collapse reached 62x (Griffiths & Lane Ex. 1, SRF 1.425); the F_S is the same with 100, 1000 and 10000 on every verification case (docs/stability.md)."}
      newton_single_max_iterations: {type: integer, minimum: 10, maximum: 10000, default: 200, description: "newton_loading single only: safety cap of the one Newton solve of a trial; a trial stopped there counts as not converged and is reported (summary.json newton.cap_stops, curve.csv stopped_by 6) with a warning, since there the F_S hangs on the cap. Converged verification trials took at most 132 iterations, failing ones at most 182 (divergence factor 10000; 33 on Park wet), benchmarks/results/ssr_newton_single.json."}
      srf_start: {type: string, enum: [bishop, srf_initial], default: bishop, description: "Where the SRF search starts: bishop = at the Bishop cross-check's F (computed first), step 8 srf_tolerance doubling until bracketed; srf_initial = at srf_initial with steps srf_step. Trials start from the unloaded state, so F_S does not depend on this (within srf_tolerance), only the number of trials."}
      scan_times: {type: integer, minimum: 2, maximum: 1000, default: 8, description: "Infiltration times of the coarse F_S(t) scan."}
      time_tolerance: {type: number, exclusiveMinimum: 0, default: 60.0, description: "Bisection in time stops when the F_S = 1 crossing is bracketed this tightly (s).", maximum: 1.0e+6}
      field_interval: {type: number, exclusiveMinimum: 0, maximum: 1.0e+6, default: 600.0, description: "Spacing (s) of the infiltration snapshots from which F_S(t) is evaluated (linear in time between them)."}
      state_tolerance: {type: number, minimum: 0, maximum: 1.0, default: 1.0e-3, description: "A time whose unit weight and pore pressure differ from an analysed time by less than this (relative, max norm) reuses its F_S."}
      reported_failures:
        type: array
        default: []
        maxItems: 20
        description: "Published failure times to mark on the F_S(t) figure and compare with."
        items:
          type: object
          additionalProperties: false
          required: [label, time]
          properties:
            label: {type: string, pattern: "^[^$]{1,80}$", description: "Who reported it (e.g. experiment): 1 to 80 characters, no '$' (the figure would read it as mathtext)."}
            time: {type: number, minimum: 0, maximum: 3.2e+8, description: "Failure time (s, same clock as the rainfall)."}

  runout:
    type: object
    additionalProperties: false
    default: {}
    description: "Propagation settings (SPH and OpenFOAM)."
    properties:
      rheologies:
        type: array
        default: [saturation_power_law, bingham_biviscous]
        items: {type: string, enum: [saturation_power_law, bingham_biviscous, mu_i, newtonian]}
        minItems: 1
        uniqueItems: true
        description: "Rheologies to run."
      particle_spacing: {type: number, exclusiveMinimum: 0, default: 0.01, description: "SPH initial particle spacing (m).", maximum: 10}
      end_time: {type: number, exclusiveMinimum: 0, default: 5.0, description: "Longest propagation time (s).", maximum: 1.0e+5}
      slip_length: {type: number, minimum: 0, default: 0.009, description: "Navier slip length l_s at the bed (m); paper: 0.009.", maximum: 100}
      bed_friction_angle: {type: number, minimum: 0, maximum: 60, default: 0.0, description: "SPH bed of the failed mass: 0, the rheology's shear at the wall through slip_length (the paper's); > 0, a Coulomb contact of this friction angle (deg) on free-slip walls, the rheology acting inside the mass (slidechain/runout/transition.py, sph/README.md 'Bed friction')."}
      bingham_yield_stress: {type: number, minimum: 0, default: 100.0, description: "Bingham yield stress tau_y (Pa).", maximum: 1.0e+8}
      bingham_viscosity: {type: number, exclusiveMinimum: 0, default: 1.0, description: "Bingham plastic viscosity mu_B (Pa s).", maximum: 1.0e+8}
      bingham_M: {type: number, minimum: 1, default: 1.0e+4, description: "Bi-viscous factor M (eq. 17).", maximum: 1.0e+8}
      viscosity_cap: {type: number, exclusiveMinimum: 0, default: 1.0e+3, description: "Upper bound of the apparent viscosity (Pa s) of the laws that have none of their own (saturation_power_law and mu_i: mu -> infinity as I -> 0). bingham_biviscous is bounded by M mu_B (eq. 17) and newtonian by its mu; the cap never clips those (mu_max = max(cap, their bound)).", maximum: 1.0e+9}
      pressure_floor: {type: number, minimum: 0, maximum: 1.0e+6, default: 0, description: "Floor p_min (Pa) of the normal stress sigma = max(p, p_min) of the laws of I (saturation_power_law, mu_i). 0: in the SPH the weight of half a particle layer, rho_b g dx / 2 (rho_b the failed mass's mean bulk density of eq. 16, dx the particle_spacing), which tends to 0 with the spacing; in interFoam 10 Pa (slidechain/runout/transition.py, PRESSURE_FLOOR). > 0: this value in both solvers."}
      interfoam: {type: boolean, default: true, description: "Also run the OpenFOAM interFoam cross-check of each rheology (slidechain/runout/interfoam/run.py) and the SPH-against-interFoam comparison report."}
      frame_interval: {type: number, minimum: 0, maximum: 1.0e+5, default: 0.25, description: "Interval between SPH frames (s, frames/frame_NNNNN.vtu and frames.pvd); 0: the first and the last frame only."}
      interfoam_cell_size: {type: number, minimum: 0, maximum: 100, default: 0, description: "interFoam cell size (m); 0: the SPH particle_spacing."}
      interfoam_end_time: {type: number, minimum: 0, maximum: 1.0e+5, default: 0, description: "interFoam end time (s); 0: the SPH case's end time. Shorter: the cross-check covers the sliding phase only and the report compares the SPH at that time."}

  limits:
    type: object
    additionalProperties: false
    default: {}
    description: >
      Work the scene asks for, estimated before anything runs (slidechain/core/scene.py, docs/scene.md
      "Limits"): triangles, minimum infiltration steps, field files, strength-reduction runs,
      SPH particles and interFoam cells. A scene above a bound is refused with the estimate and
      the bound (the bounds are about a day of the 2-core machine the costs were measured on).
    properties:
      allow_large:
        type: boolean
        default: false
        description: "Run a scene above the bounds anyway (a cluster, or a deliberate long run)."

  sweep:
    type: object
    additionalProperties: false
    required: [key, values]
    description: >
      A parameter study over this scene (slidechain/core/scene.py: expand_sweep): one variant scene per
      value, named <scene>_s1, <scene>_s2, ... (results/<scene>_sN/), each checked like any scene
      and run through the whole chain; results/<scene>/sweep/sweep.{json,csv,png} gather the
      failure time, the F_S minimum and the runout per rheology against the swept value. The base
      scene itself is not run.
    properties:
      key:
        type: string
        pattern: "^[a-z_]+(\\.([a-z_]+|[0-9]+))+$"
        description: "Dotted path of a number of the scene, list items by index, e.g. rainfall.0.intensity or initial.value or materials.silt.hydraulic.K_s."
      values:
        type: array
        minItems: 2
        maxItems: 10
        items: {type: number}
        description: "The values the key takes, one variant each (2 to 10)."
      label:
        type: string
        maxLength: 80
        default: ""
        description: "Axis label of the sweep plot (empty: the key)."
