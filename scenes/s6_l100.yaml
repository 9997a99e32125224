# Figure S6 at the paper's scale, the long chain: 201 beads (L = 100σ = 1.60 L_c, Γ ≈ 4.1 Γ_c)
# gliding into a 90° V-trap 1σ off-centre. κ_b = 4 F_a L_c³/(Γ_c σ²) with L_c = 62.37σ;
# analytic L_c = (Γ_c B/f)^{1/3} with B = σκ_b/2, f = 2F_a/σ. The implicit integrator takes a
# few thousand adaptive steps (under a second); `integrator: explicit` is the Euler–Maruyama
# reference, whose stability bound (≈ 1e-6, set by bending) makes this run ≈ 8·10⁸ steps.
chain:
  beads: 201
  sigma: 1.0
  head: [3.0, 1.0]      # 1σ off the trap axis: the deterministic symmetry breaking
  heading_deg: 180
effects:
  bonds: {k_bond: 20000}
  bending: {kappa_b: 31743.918}
  propulsion: {active_force: 1.0}
  obstacle:
    v_trap: {angle_deg: 90, apex: [0, 0], axis_deg: 0, epsilon: 1.0}
  friction: isotropic
run:
  duration: 374.22      # 6 L_c/v₀; the head leaves the apex at t ≈ 60
  integrator: implicit
  tolerance: 1.0e-4     # σ, local error per step
  samples: 200
seed: 1
observe:
  - trajectories: {frames: 9}
  - front_mid_end_angle
  - head_force
  - head_apex_distance
  - contact_times
