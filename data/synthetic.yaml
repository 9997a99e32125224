# Synthetic stand-in for the self-buckling dataset (doi:10.17617/3.QYENUE), which cannot be
# downloaded on a machine without network. `buckle synthesize` reads this file and writes
# data/manifest.yaml, data/calibration.csv, data/<species>/{bending,buckling,lengths}.csv,
# data/<species>/events_truth.json (bead-chain buckling events, tracked) and data/truth.json,
# deterministically from `seed`. The frames of the tracked events are rendered by the workflow
# (step `frames`), never committed.
#
# The generator does not assume the analysis' answers. Its inputs are the physics of single
# filaments (B, tangential friction η, free gliding speed v0, friction anisotropy, length);
# what the paper *finds* — the critical length Lc ± ΔLc, f = Γc B/Lc³, "f/v ≈ η", Lc near the
# peak of the length distribution — are outputs the analysis has to recover.
#
# Spreads. The paper's "±" on B, f and η is read as half the inter-quartile range of the
# population (median ± (q3 − q1)/2), the statistic its box plots show (Figs. 2b, 3d): for a
# lognormal, half-IQR = median·sinh(0.6745 σ), so σ = asinh(half-IQR/median)/0.6745. The
# numbers table reports the same statistic (src/report/paper_values.yaml, `reads_as`).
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
    # Each observation buckles when L exceeds the theory's (Γc B_i/f)^(1/3), f = η v0 (Paper,
    # "Buckling measurements" and Eq. Lc): the threshold depends on v0 as the paper's
    # two-regressor model says, and its distribution is not the logistic the regression fits.
    threshold: {}
    # Paper, Results: "previous buckling behavior is not readily repeated". ASSUMED strength:
    # Gaussian-copula correlation 0.8 between a filament's ln η on repeated visits.
    observation_scatter:
      copula_rho: 0.8
    velocity:
      # Paper, Methods: v0 = mean head displacement over up to six snapshots. ASSUMED 5 %.
      measurement_sd_rel: 0.05

  lengths:
    # Paper, SI Fig. S4: natural length distributions, "very broad", peaked near Lc.
    growth_distribution: {}

  tracked_events:
    # Paper, "Profile analysis": contours were tracked "from the moment of impact until parts
    # other than the head made contact with the confining walls", which "narrows down the
    # available data substantially". ASSUMED: 12 % of buckled events are tracked.
    tracked_fraction: 0.12
    bead_chain:
      # Methods, last paragraph, and Fig. S6: beads σ apart by σ/2, B = σκ_b/2, f = 2F_a/σ.
      # The paper's scale is ≈ 125 beads per Lc; here every filament gets 101 beads (its own
      # spacing), up to L/Lc = 9.
      beads: 101
      # Transverse over tangential friction (Paper, Discussion: "friction is mainly
      # isotropic"): 1. A test sets 2 and checks that figure 4b's relation detects it.
      friction_anisotropy: 1.0
      k_bond: 2.0e4                    # as figure S6 (src/simulate/runs.rs)
      tolerance: 1.0e-4                # σ, the implicit integrator's default
      # Paper, Fig. S6: "hits the obstacle slightly off-center". ASSUMED range of the lateral
      # offset (µm; the channel funnels the filament into the trap) and of the angle of
      # incidence (Paper: "no ... dependence ... on the angle of incidence").
      offset_um: [0.5, 3.0]
      incidence_deg: 5
      # Methods, "Numerics and fitting": the library spans "just above the critical length up
      # to L/Lc ~ 9"; just above Γc buckling is too slow to track (ASSUMED 1.1 Γc).
      gamma_over_critical: [1.1, 729]
    tracking:
      # Methods, "Buckling experiments": "time intervals of either 1 s, 10 s and 30 s".
      frame_intervals_s: [1, 10, 30]
      min_frames: 8                    # ASSUMED: enough frames to fit a time series
      max_frames: 40                   # ASSUMED
      # Methods, "Image analysis": regions of interest "from 50 s before to 50 s after the
      # collision", so frames before contact are in every series. ASSUMED 1–3 of them.
      pre_contact_frames: [1, 3]
      # A 90° trap: the neck touches a wall once the head has turned by ≈ 45°.
      max_head_angle_deg: 80
      clipped_fraction: 0.3            # ASSUMED: the tail leaves the region early on
      outlier_fraction: 0.25           # ASSUMED: one frame shifted by a stage jolt
      outlier_shift_um: [5, 15]
    imaging:
      # Methods, "Buckling experiments": 6x or 10x, 4096 px CMOS (Dalsa Genie Nano XL, 4.5 µm
      # pixels): 0.75 µm per pixel at 6x.
      pixel_size_um: 0.75
      filament_width_um: 4.0           # Paper: chambers ≈ 5 µm, "slightly larger" than it
      psf_sigma_um: 0.8                # ASSUMED: NA ≈ 0.2 bright field
      background_electrons: 900        # ASSUMED: shot noise 3 % of the background
      electrons_per_level: 5           # 8-bit frames, background ≈ 180 grey levels
      filament_contrast: 0.5           # ASSUMED
      background_gradient: 0.2         # ASSUMED: uneven illumination across a frame
      wall_contrast: 0.25              # ASSUMED: the PDMS wall's edge
      margin_um: 15

species:
  - id: oscillatoria_lutea
    name: Oscillatoria lutea
    strain: SAG 1459-3                 # Paper, Methods "Cell cultivation"
    bending_modulus:
      median_Jm: 1.4e-16               # Paper, Results: B = 1.4 ± 0.4e-16 J·m
      log_sd: 0.418                    # half-IQR 0.4: asinh(0.4/1.4)/0.6745
    friction:
      # Paper, Results: η = 0.6 ± 0.4 nN·s/µm² (O. lutea): the tangential friction of free
      # gliding, v0 = f/η. With B and v0 below it gives Lc ≈ 161 µm — an output.
      median_nNs_per_um2: 0.6
      log_sd: 0.927                    # half-IQR 0.4: asinh(0.4/0.6)/0.6745
    bending:
      filaments: 18                    # Paper, Fig. 2b: N = 35 over both species (18 + 17 ASSUMED)
      tests: [2, 10]                   # Paper, Fig. 2b: "each tested 2−10 times"
    collisions:
      events: 388                      # Paper, Fig. 3b: N = 388 events
      # ASSUMED: broad lengths so that both outcomes are well sampled; Paper Fig. 3b shows
      # lengths up to beyond 2 Lc.
      length_um: {median: 185, log_sd: 0.55, min_um: 40, max_um: 600}
      # Paper, Results: v0 within 1–3 µm/s. ASSUMED range within it.
      velocity_um_s: [1.0, 2.4]
      repeat_probability: 0.45         # ASSUMED: "frequently observed N times"
      max_observations: 8              # ASSUMED
    lengths:
      count: 1000                      # ASSUMED census size
      # An independent input: the paper shows the peak only in a graph (SI Fig. S4) and
      # finds it near Lc; that finding is checked against the recovered Lc, not built in.
      mode_um: 150                     # ASSUMED
      log_sd: 0.6                      # ASSUMED: "very broad"
      min_um: 10
      max_um: 1500

  - id: kamptonema_animale
    name: Kamptonema animale
    strain: SAG 1459-6                 # Paper, Methods "Cell cultivation"
    bending_modulus:
      median_Jm: 1.0e-16               # Paper, Results: B = 1.0 ± 0.3e-16 J·m
      log_sd: 0.438                    # half-IQR 0.3: asinh(0.3/1.0)/0.6745
    friction:
      median_nNs_per_um2: 0.8          # Paper, Results: η = 0.8 ± 0.6 nN·s/µm² (K. animale)
      log_sd: 1.028                    # half-IQR 0.6: asinh(0.6/0.8)/0.6745
    bending:
      filaments: 17
      tests: [2, 10]
    collisions:
      events: 280                      # Paper, Fig. 3c: N = 280 events
      length_um: {median: 165, log_sd: 0.5, min_um: 40, max_um: 600}
      # ASSUMED, within 1–3 µm/s; Paper, Results: "we hardly observed short and fast
      # filaments of K. animale".
      velocity_um_s: [1.0, 1.4]
      repeat_probability: 0.45
      max_observations: 8
    lengths:
      count: 1000
      mode_um: 150                     # ASSUMED, independent (see O. lutea)
      log_sd: 0.6
      min_um: 10
      max_um: 1500
