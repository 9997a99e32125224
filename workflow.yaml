# The pipeline of Kurjahn et al., "Quantifying gliding forces of filamentous cyanobacteria by
# self-buckling", declared. Kinds are Rust types in src/pipeline/; `buckle dag` draws the graph.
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

  # Accuracy costs time: method-of-lines error vs wall time over n and tolerance.
  - id: kirchhoff_accuracy
    kind: kirchhoff_accuracy

  # Figure S6: bead chains hitting a V-trap (short ones stagnate, long ones buckle) ...
  - id: bead_chain_runs
    kind: bead_chain_runs
    needs: [critical_gamma]
  # ... and the length sweep that locates the numerical threshold against the analytic Lc.
  - id: bead_chain_sweep
    kind: bead_chain_sweep
    needs: [critical_gamma]
  - id: bead_chain_accuracy
    kind: bead_chain_accuracy
    needs: [critical_gamma]
