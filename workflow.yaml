# The pipeline of Kurjahn et al., "Quantifying gliding forces of filamentous cyanobacteria by
# self-buckling", declared. Kinds are Rust types in src/steps/ and src/panels/ (registered in
# src/paper.rs); `buckle dag` draws the graph.
# `per: species` fans a step out over the species of data/manifest.yaml.
seed: 1
data: data
steps:
  # Methods, "Critical length": the smallest root of the hypergeometric force condition.
  - id: critical_gamma
    kind: critical_activity
    params: {roots: 3}

  # The generator's truth (synthetic stand-in only), to show beside every estimate.
  - id: truth
    kind: synthetic_truth

  # Methods, "Bending measurements": pipette spring constant from droplet weights (fig. S1a).
  - id: calibration
    kind: pipette_calibration

  # B = Δx³/48 · dP/dd per ramp, median per filament, quartiles per species (figs. 2, S1).
  - id: bending
    kind: bending_moduli
    per: species
    needs: [calibration]

  # The two-sample test behind "p = 6.87e-3" (fig. 2b).
  - id: bending_comparison
    kind: bending_comparison
    needs: [bending]

  # Where the paper's p = 6.87e-3 falls among generator replicates of the bending scene
  # (synthetic stand-in only; no seed is chosen to match it).
  - id: bending_p_replicates
    kind: bending_p_replicates
    params: {replicates: 200}

  # Eq. (logistic) with weights 1/N: L_c ± ΔL_c (figs. 3b–d).
  - id: logistic
    kind: buckling_logistic
    per: species
    params: {bootstrap: 200, bin_width_um: 20}

  # L_c(v₀) = (η v₀ / (Γc B))^(-1/3): the friction η (figs. 3e–g).
  - id: velocity_logistic
    kind: velocity_logistic
    per: species
    needs: [critical_gamma, bending]
    params: {bootstrap: 200}

  # f = Γc B / L_c³ over the ensemble.
  - id: active_force
    kind: active_force
    per: species
    needs: [critical_gamma, bending, logistic]

  # Methods, "Numerics and fitting": Eq. (kirchhoff) by the method of lines, n = 64, for 30 Γ
  # from just above Γc to L/Lc ≈ 9 (figure S5; the library the profile fits interpolate).
  - id: kirchhoff_sweep
    kind: kirchhoff_sweep
    needs: [critical_gamma]
    params: {count: 30, first_over_critical: 1.05, length_ratio_max: 9.0}

  # The library again with tangential friction ε·η⊥, for the profile fits' friction-ratio
  # refits; none by default (the paper's model is isotropic). Ask with
  # --set 'kirchhoff_anisotropic.friction_ratios=[0.35, 0.5, 0.71, 1.41]'.
  - id: kirchhoff_anisotropic
    kind: kirchhoff_anisotropic
    needs: [kirchhoff_sweep]
    params: {friction_ratios: []}

  # Accuracy costs time: method-of-lines error vs wall time over n and tolerance.
  - id: kirchhoff_accuracy
    kind: kirchhoff_accuracy

  # Figure S6 at the paper's scale (Lc = 62.37σ; 21, 127, 201 beads): bead chains hitting a
  # V-trap (short ones stagnate, long ones buckle), integrated implicitly ...
  - id: bead_chain_runs
    kind: bead_chain_runs
    needs: [critical_gamma]
    params: {lc_sigma: 62.37, integrator: implicit}
  # ... the length sweep (every bead, 0.9–1.1 Lc) that brackets the numerical threshold
  # against the analytic Lc ...
  - id: bead_chain_sweep
    kind: bead_chain_sweep
    needs: [critical_gamma]
    params: {lc_sigma: 62.37, integrator: implicit, from_lc: 0.9, to_lc: 1.1}
  # ... and accuracy vs wall time of both integrators (explicit over dt, implicit over
  # tolerance) on a scaled collision where the explicit reference is cheap.
  - id: bead_chain_accuracy
    kind: bead_chain_accuracy
    needs: [critical_gamma]

  # Methods, "Image analysis of buckling events": the tracked events' micrographs — rendered
  # from data/<id>/events_truth.json for the synthetic stand-in (cached, never committed);
  # a species with real images in data/<id>/frames/ renders nothing ...
  - id: frames
    kind: render_frames
    per: species
  # ... and their sub-pixel midlines: the contour table of the fits (contours.csv where a
  # species has no frames); scored against the generator's midlines where there are some.
  - id: midlines
    kind: midlines
    per: species
    needs: [frames]
    params: {point_spacing_um: 2.0}

  # Methods, "Numerics and fitting": contours fitted against the profile library, giving f and
  # η per event with the species median B (figures 4, S3); skipped where no contours. With
  # libraries in kirchhoff_anisotropic, every event is also refitted at each friction ratio.
  - id: profile_fits
    kind: profile_fits
    per: species
    needs: [kirchhoff_sweep, kirchhoff_anisotropic, bending, midlines]
    params: {bootstrap: 20}

  # Accuracy costs time: fit error against synthetic truth vs wall time over library density.
  - id: profile_fit_accuracy
    kind: profile_fit_accuracy

# --- panels ---
  # One step per figure panel; the step id is the panel id, so `buckle run fig3b` computes only
  # what panel 3b draws. Kinds are in src/panels/ (one per paper figure).
  - id: fig1a
    kind: fig1_panel
    needs: [critical_gamma, kirchhoff_sweep, logistic/kamptonema_animale]
    params: {panel: 1a, species: [kamptonema_animale]}
  - id: fig1b
    kind: fig1_panel
    needs: [critical_gamma, kirchhoff_sweep, logistic/oscillatoria_lutea]
    params: {panel: 1b, species: [oscillatoria_lutea]}
  - id: fig1c
    kind: fig1_panel
    params: {panel: 1c}
  - id: fig1d
    kind: fig1_panel
    params: {panel: 1d}

  - id: fig2a
    kind: fig2_panel
    needs: [bending/kamptonema_animale]
    params: {panel: 2a, species: [kamptonema_animale]}
  - id: fig2b
    kind: fig2_panel
    needs: [bending, bending_comparison]
    params: {panel: 2b}

  - id: fig3a
    kind: fig3_panel
    needs: [critical_gamma, kirchhoff_sweep, logistic/kamptonema_animale]
    params: {panel: 3a, species: [kamptonema_animale]}
  - id: fig3b
    kind: fig3_panel
    needs: [logistic/oscillatoria_lutea]
    params: {panel: 3b, species: [oscillatoria_lutea]}
  - id: fig3c
    kind: fig3_panel
    needs: [logistic/kamptonema_animale]
    params: {panel: 3c, species: [kamptonema_animale]}
  - id: fig3d
    kind: fig3_panel
    needs: [logistic]
    params: {panel: 3d}
  - id: fig3e
    kind: fig3_panel
    needs: [velocity_logistic/oscillatoria_lutea]
    params: {panel: 3e, species: [oscillatoria_lutea]}
  - id: fig3f
    kind: fig3_panel
    needs: [velocity_logistic/kamptonema_animale]
    params: {panel: 3f, species: [kamptonema_animale]}
  - id: fig3g
    kind: fig3_panel
    needs: [logistic, velocity_logistic]
    params: {panel: 3g}

  - id: fig4a
    kind: fig4_panel
    needs: [profile_fits/oscillatoria_lutea, midlines/oscillatoria_lutea]
    params: {panel: 4a, species: [oscillatoria_lutea]}
  - id: fig4b
    kind: fig4_panel
    needs: [profile_fits]
    params: {panel: 4b, species: [oscillatoria_lutea]}
  - id: fig4c
    kind: fig4_panel
    needs: [profile_fits/oscillatoria_lutea, logistic/oscillatoria_lutea, active_force/oscillatoria_lutea, velocity_logistic/oscillatoria_lutea]
    params: {panel: 4c, species: [oscillatoria_lutea]}
  - id: fig4d
    kind: fig4_panel
    needs: [profile_fits/kamptonema_animale, logistic/kamptonema_animale, active_force/kamptonema_animale, velocity_logistic/kamptonema_animale]
    params: {panel: 4d, species: [kamptonema_animale]}

  - id: figS1a
    kind: figs1_panel
    needs: [calibration]
    params: {panel: S1a}
  - id: figS1b
    kind: figs1_panel
    needs: [bending/kamptonema_animale]
    params: {panel: S1b, species: [kamptonema_animale]}
  - id: figS1c
    kind: figs1_panel
    needs: [bending/kamptonema_animale]
    params: {panel: S1c, species: [kamptonema_animale]}
  - id: figS1d
    kind: figs1_panel
    needs: [bending/kamptonema_animale]
    params: {panel: S1d, species: [kamptonema_animale]}

  - id: figS2
    kind: figs2_panel
    needs: [critical_gamma, kirchhoff_sweep, logistic]
    params: {panel: S2}

  - id: figS3a
    kind: figs3_panel
    needs: [profile_fits]
    params: {panel: S3a}
  - id: figS3b
    kind: figs3_panel
    needs: [profile_fits]
    params: {panel: S3b}

  - id: figS4
    kind: figs4_panel
    needs: [logistic]
    params: {panel: S4, species: [kamptonema_animale, oscillatoria_lutea]}

  - id: figS5a
    kind: figs5_panel
    needs: [critical_gamma, kirchhoff_sweep]
    params: {panel: S5a}
  - id: figS5b
    kind: figs5_panel
    needs: [critical_gamma, kirchhoff_sweep]
    params: {panel: S5b}
  - id: figS5c
    kind: figs5_panel
    needs: [critical_gamma, kirchhoff_sweep]
    params: {panel: S5c}
  - id: figS5d
    kind: figs5_panel
    needs: [critical_gamma, kirchhoff_sweep]
    params: {panel: S5d}

  - id: figS6a
    kind: figs6_panel
    needs: [bead_chain_runs]
    params: {panel: S6a}
  - id: figS6b
    kind: figs6_panel
    needs: [bead_chain_runs]
    params: {panel: S6b}
  - id: figS6c
    kind: figs6_panel
    params: {panel: S6c}

# --- every species' own panels ---
  # Each species of the manifest (the paper's two and any a lab adds by data only) gets a
  # report section `species-<id>` with panels of the kinds of 3b/3c, 3e/3f, 3d and 4c/4d;
  # the label makes `buckle run species-<id>` draw them and compute only what they need.
  - id: species_buckling_frequency
    kind: species_panel
    per: species
    needs: [logistic]
    panels: ["species-{species}"]
    params: {panel: buckling_frequency}
  - id: species_velocity_length
    kind: species_panel
    per: species
    needs: [velocity_logistic]
    panels: ["species-{species}"]
    params: {panel: velocity_length}
  - id: species_critical_length
    kind: species_panel
    per: species
    needs: [logistic]
    panels: ["species-{species}"]
    params: {panel: critical_length}
  - id: species_profile_fits
    kind: species_panel
    per: species
    needs: [profile_fits, logistic, active_force, velocity_logistic]
    panels: ["species-{species}"]
    params: {panel: profile_fits}
