# The numbers Kurjahn et al. report, as printed, with where in the paper they are printed
# (../shared/paper/self-buckling-paper.tex). The report's numbers table reads them from here
# (src/report/paper_values.rs); no paper value is written in code.
# `plus_minus` is the paper's "±" as printed; what statistic it denotes is said in `reads_as`.
critical_gamma:
  value: 30.5722
  where: "Buckling theory: first non-trivial branch at Γ ≈ 30.5722 (Sekimoto et al.)"
euler_column_prefactor:
  value: 7.837
  where: "Buckling theory: Euler's heavy column, Lc = (7.837 B/f_g)^(1/3)"
pipette_k_nN_per_um:
  value: 9.5
  plus_minus: 0.3
  reads_as: standard deviation of independent calibrations
  where: "Methods, Bending measurements: spring constant 9.5 ± 0.3 nN/µm"
bending_comparison_p_value:
  value: 6.87e-3
  where: "Figure 2b caption: p-value 6.87e-3"
bead_chain_analytic_lc_sigma:
  value: 62.37
  where: "Figure S6 caption: Lc ∼ 62.37 from the analytical expression"
bead_chain_threshold_over_analytic:
  value: 1.0
  where: "Buckling theory: Lc is reproduced in particle based simulations (Fig. S6)"
species:
  oscillatoria_lutea:
    bending_modulus_1e16_Jm:
      value: 1.4
      plus_minus: 0.4
      where: "Results, Bending measurements: B = 1.4 ± 0.4 e-16 J m"
    critical_length_um:
      value: 161
      plus_minus: 35
      reads_as: the logistic width ΔLc
      where: "Results, Buckling measurements: Lc ± ΔLc = 161 ± 35 µm"
    friction_nNs_per_um2:
      value: 0.6
      plus_minus: 0.4
      where: "Results, Buckling measurements: η = 0.6 ± 0.4 nN s/µm²"
    active_force_nN_per_um:
      value: 1.0
      plus_minus: 0.6
      reads_as: the spread of f across the ensemble
      where: "Buckling theory: f ∼ 1.0 ± 0.6 nN/µm for both species"
    collision_events:
      value: 388
      where: "Figure 3b caption: totally N = 388 events"
  kamptonema_animale:
    bending_modulus_1e16_Jm:
      value: 1.0
      plus_minus: 0.3
      where: "Results, Bending measurements: B = 1.0 ± 0.3 e-16 J m"
    critical_length_um:
      value: 148
      plus_minus: 18
      reads_as: the logistic width ΔLc
      where: "Results, Buckling measurements: 148 ± 18 µm"
    friction_nNs_per_um2:
      value: 0.8
      plus_minus: 0.6
      where: "Results, Buckling measurements: η = 0.8 ± 0.6 nN s/µm²"
    active_force_nN_per_um:
      value: 1.0
      plus_minus: 0.6
      reads_as: the spread of f across the ensemble
      where: "Buckling theory: f ∼ 1.0 ± 0.6 nN/µm for both species"
    collision_events:
      value: 280
      where: "Figure 3c caption: totally N = 280 events"
