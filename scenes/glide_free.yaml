# A straight active chain gliding without an obstacle: every bead moves at v = F_a/γ along
# the heading (here 0.5σ per unit time). No noise, no self-avoidance: those effects are absent
# and cost nothing. Integrated implicitly (the default); `run: {integrator: explicit}` gives the
# Euler–Maruyama reference, the same path here.
chain:
  beads: 41
  sigma: 1.0
  head: [0, 0]
  heading_deg: 0
effects:
  bonds: {k_bond: 2000}
  bending: {kappa_b: 100}
  propulsion: {active_force: 1.0}
  friction: {isotropic: {gamma: 2.0}}
run:
  duration: 10
seed: 0
observe:
  - trajectories: {frames: 3}
  - front_mid_end_angle
