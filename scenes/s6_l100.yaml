# Figure S6, the long chain (L = 100σ = 1.60 L_c, Γ ≈ 4.1 Γ_c) hitting a 90° V-trap slightly
# off-centre. The paper uses L_c = 62.37σ (201 beads, ≈10⁸ steps per L_c/v₀); this scene keeps
# L/L_c but scales every length by 10/62.37 (L_c = 10σ, 33 beads), so it runs in seconds.
# κ_b = 4 F_a L_c³/(Γ_c σ²) = 4·1·10³/30.5722; analytic L_c = (Γ_c B/f)^{1/3} with B = σκ_b/2,
# f = 2F_a/σ. For the paper's bead count set beads: 201, kappa_b: 31743.918 (slow).
chain:
  beads: 33
  sigma: 1.0
  head: [2.0, 0.1]      # 0.1σ off the trap axis: the deterministic symmetry breaking
  heading_deg: 180
effects:
  bonds: {k_bond: 2000}
  bending: {kappa_b: 130.83782}
  propulsion: {active_force: 1.0}
  obstacle:
    v_trap: {angle_deg: 90, apex: [0, 0], axis_deg: 0, epsilon: 1.0}
  friction: isotropic
run:
  duration: 80          # 8 L_c/v₀
  stability_margin: 0.5
  samples: 200
seed: 1
observe:
  - trajectories: {frames: 9}
  - front_mid_end_angle
  - head_force
  - contact_times
