# Synthetic stand-in for the self-buckling dataset (doi:10.17617/3.QYENUE), which cannot be
# downloaded on a machine without network. `buckle synthesize` reads this file and writes
# data/manifest.yaml, data/calibration.csv, data/<species>/{bending,buckling,lengths}.csv and
# data/truth.json, deterministically from `seed`.
#
# "Paper" below = Kurjahn et al., "Quantifying gliding forces of filamentous cyanobacteria by
# self-buckling" (shared/paper/self-buckling-paper.tex). Values marked ASSUMED are not given
# in the paper; they are chosen to be physically plausible and are documented here.
#
# Each scene names the effects it simulates; an effect left out is not simulated at all.

dataset: self-buckling
seed: 1
stands_in_for: "doi:10.17617/3.QYENUE"   # Paper, "Data availability"
generator: data/synthetic.yaml

pipette:
  # Paper, Methods "Bending measurements": "spring constant 9.5±0.3 nN/µm".
  spring_constant_nN_per_um: 9.5
  # Same sentence; Methods: the error "is given by the standard deviation after independent
  # subsequent calibration measurements", so each droplet calibration scatters by this much.
  calibration_sd_nN_per_um: 0.3

scenes:
  calibration:
    # Paper, Methods / SI Fig. S1a: weight of an evaporating water droplet hanging at the
    # nozzle vs. pipette deflection (procedure of Backholm & Bäumchen, Nat. Protoc. 2019).
    droplet_evaporation:
      droplets: 5                      # ASSUMED: independent calibrations
      initial_weight_nN: [600, 1000]   # ASSUMED: 60–100 µg droplets, deflections ≈ 60–100 µm
      lifetime_s: [120, 200]           # ASSUMED: diffusion-limited lifetime of a ~0.3 mm droplet
      recorded_fraction: 0.8           # ASSUMED: the last 20 % are too small to image
      samples: 40                      # ASSUMED
    pipette_noise:
      deflection_sd_um: 0.2            # ASSUMED: nozzle tracking at low magnification

  bending:
    beam_elasticity:
      # Paper, Methods: pillars of base diameter 35 µm at 80 µm pitch. A straight filament
      # resting on two cylinders touches each where its tangent is parallel to the line of
      # centres, i.e. at the centres' abscissae, so for small deflection the span is the
      # pitch, Δx = 80 µm. The clear gap 80 − 35 = 45 µm is only the limit reached when the
      # filament wraps the pillars by 90°; the contact points move inward by R·sin θ with the
      # end slope θ = 3d/Δx (≈ 2 µm per pillar at d = 3 µm). The generator uses the paper's
      # linear model B = Δx³/48 · dP/dd with the constant Δx written in span_um.
      span_um: 80
      # Paper, Results: base actuated at ±5 µm/s; SI Fig. S1b: three speeds (values not
      # given; ASSUMED 2.5, 5, 10 µm/s).
      speeds_um_s: [2.5, 5.0, 10.0]
      base_travel_um: [4.0, 8.0]       # ASSUMED: filament deflections of ≈ 2–4 µm
      sample_rate_hz: 10               # Paper: recorded at 40 fps; every 4th frame is kept
    pipette_noise:
      deflection_sd_um: 0.05           # ASSUMED: sub-pixel nozzle tracking at 20×
    image_noise:
      deflection_sd_um: 0.05           # ASSUMED: sub-pixel filament tracking at 20×

  collisions:
    # Paper, Methods "Buckling experiments": V-shaped traps (90°) in 20 µm and 40 µm channels;
    # no dependence on trap shape was observed.
    obstacles: [v_trap_90deg_20um, v_trap_90deg_40um]
    # Each filament its own critical length, logistic across the population (Paper Eq. 1,
    # Methods "Logistic regression"); buckles when L exceeds it.
    threshold: {}
    # Paper, Results: "previous buckling behavior is not readily repeated". ASSUMED strength:
    # Gaussian-copula correlation 0.8 between a filament's thresholds on repeated visits.
    observation_scatter:
      copula_rho: 0.8
    velocity:
      # Paper, Methods: v0 = mean head displacement over up to six snapshots. ASSUMED 5 %.
      measurement_sd_rel: 0.05

  lengths:
    # Paper, SI Fig. S4: natural length distributions, "very broad", peaked near Lc.
    growth_distribution: {}

  contours:
    # Paper, "Profile analysis": contours were tracked "from the moment of impact until parts
    # other than the head made contact with the confining walls", which "narrows down the
    # available data substantially". ASSUMED: 12 % of buckled events stay clear (a few dozen
    # per species, as in Figs. 4c, 4d).
    tracked_fraction: 0.12
    kirchhoff_buckling:
      # Paper, Methods "Numerics and fitting": the library spans "just above the critical
      # length up to L/Lc ~ 9"; events outside cannot be fitted against it.
      min_gamma_over_critical: 1.1
      max_length_ratio: 9.0
    imaging:
      # Paper, Methods "Buckling experiments": "time intervals of either 1 s, 10 s and 30 s".
      frame_intervals_s: [1, 10, 30]
      min_frames: 8                    # ASSUMED: enough frames to fit a time series
      localisation_noise_um: 0.5       # ASSUMED: sub-pixel U-Net mid-lines at 6–10x
      point_spacing_um: 2.0            # issue 6: "sample points along it every ~2 µm"

species:
  - id: oscillatoria_lutea
    name: Oscillatoria lutea
    strain: SAG 1459-3                 # Paper, Methods "Cell cultivation"
    bending_modulus:
      median_Jm: 1.4e-16               # Paper, Results: B = 1.4 ± 0.4e-16 J·m
      log_sd: 0.28                     # ln-σ so that the spread ≈ ±0.4e-16 (0.4/1.4)
    bending:
      filaments: 18                    # Paper, Fig. 2b: N = 35 over both species (18 + 17 ASSUMED)
      tests: [2, 10]                   # Paper, Fig. 2b: "each tested 2−10 times"
    collisions:
      events: 388                      # Paper, Fig. 3b: N = 388 events
      critical_length_um: 161          # Paper, Results: Lc ± ΔLc = 161 ± 35 µm
      critical_length_width_um: 35
      # ASSUMED: broad lengths so that both outcomes are well sampled; Paper Fig. 3b shows
      # lengths up to beyond 2 Lc.
      length_um: {median: 185, log_sd: 0.55, min_um: 40, max_um: 600}
      # Paper, Results: v0 within 1–3 µm/s. Range chosen so that median η = f/v0 ≈ 0.6
      # nN·s/µm² (Paper, Results: η = 0.6 ± 0.4 for O. lutea).
      velocity_um_s: [1.0, 2.4]
      repeat_probability: 0.45         # ASSUMED: "frequently observed N times"
      max_observations: 8              # ASSUMED
    lengths:
      count: 1000                      # ASSUMED census size
      mode_um: 161                     # Paper, SI Fig. S4 / Discussion: peak aligns with Lc
      log_sd: 0.6                      # ASSUMED: "very broad"
      min_um: 10
      max_um: 1500

  - id: kamptonema_animale
    name: Kamptonema animale
    strain: SAG 1459-6                 # Paper, Methods "Cell cultivation"
    bending_modulus:
      median_Jm: 1.0e-16               # Paper, Results: B = 1.0 ± 0.3e-16 J·m
      log_sd: 0.30                     # 0.3/1.0
    bending:
      filaments: 17
      tests: [2, 10]
    collisions:
      events: 280                      # Paper, Fig. 3c: N = 280 events
      critical_length_um: 148          # Paper, Results: 148 ± 18 µm
      critical_length_width_um: 18
      length_um: {median: 165, log_sd: 0.5, min_um: 40, max_um: 600}
      # Range chosen so that median η ≈ 0.8 nN·s/µm² (Paper: η = 0.8 ± 0.6 for K. animale);
      # Paper, Results: "we hardly observed short and fast filaments of K. animale".
      velocity_um_s: [1.0, 1.4]
      repeat_probability: 0.45
      max_observations: 8
    lengths:
      count: 1000
      mode_um: 148
      log_sd: 0.6
      min_um: 10
      max_um: 1500
