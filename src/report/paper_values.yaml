# The numbers Kurjahn et al. report, as printed, with where in the paper they are printed
# (../shared/paper/self-buckling-paper.tex). The report's numbers table reads them from here
# (src/report/paper_values.rs); no paper value is written in code.
# `plus_minus` is the paper's "±" as printed; what statistic it denotes is said in `reads_as`.
# The stand-in (data/synthetic.yaml) reads the "±" of B, η and f the same way: half the
# inter-quartile range of the population, the statistic of the paper's box plots. `n` is the
# sample behind a printed median, where the paper gives it (for the verdict's standard error).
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
bending_filaments:
  value: 35
  where: "Figure 2b caption: N = 35 individuals of K. animale and O. lutea"
bending_tests_min:
  value: 2
  where: "Figure 2b caption: each tested 2−10 times"
bending_tests_max:
  value: 10
  where: "Figure 2b caption: each tested 2−10 times"
velocity_min_um_s:
  value: 1
  where: "Results, Buckling measurements: characteristic range of observed velocities (1−3 µm/s)"
velocity_max_um_s:
  value: 3
  where: "Results, Buckling measurements: characteristic range of observed velocities (1−3 µm/s)"
bead_chain_beads: [21, 127, 201]
bead_chain_beads_where: "Figure S6a caption: chains of 21, 127 and 201 particles"
claim_friction_isotropic:
  value: 1.0
  reads_as: "median of η(profile fit)/(f/v0): \"f/v over η ... nearly identical values\""
  where: "Discussion: f/v over η in Fig. 4b, nearly identical values over about two decades"
claim_profile_centred:
  value: 1.0
  reads_as: "median f of the profile fits over the logistic f"
  where: "Discussion: the distributions derived from individual profile fits are centered around this median"
claim_lc_at_length_peak:
  value: 0.0
  reads_as: "(Lc − peak of the length distribution)/ΔLc"
  where: "Discussion: the distribution of Lc aligns well with the peak of natural length distributions"
species:
  oscillatoria_lutea:
    bending_modulus_1e16_Jm:
      value: 1.4
      plus_minus: 0.4
      reads_as: half the inter-quartile range of the filaments
      n: 18
      where: "Results, Bending measurements: B = 1.4 ± 0.4 e-16 J m"
    critical_length_um:
      value: 161
      plus_minus: 35
      reads_as: the logistic width ΔLc
      n: 388
      where: "Results, Buckling measurements: Lc ± ΔLc = 161 ± 35 µm"
    friction_nNs_per_um2:
      value: 0.6
      plus_minus: 0.4
      reads_as: half the inter-quartile range of the ensemble
      n: 388
      where: "Results, Buckling measurements: η = 0.6 ± 0.4 nN s/µm²"
    active_force_nN_per_um:
      value: 1.0
      plus_minus: 0.6
      reads_as: the spread of f across the ensemble (half the inter-quartile range)
      n: 388
      where: "Buckling theory: f ∼ 1.0 ± 0.6 nN/µm for both species"
    collision_events:
      value: 388
      where: "Figure 3b caption: totally N = 388 events"
  kamptonema_animale:
    bending_modulus_1e16_Jm:
      value: 1.0
      plus_minus: 0.3
      reads_as: half the inter-quartile range of the filaments
      n: 17
      where: "Results, Bending measurements: B = 1.0 ± 0.3 e-16 J m"
    critical_length_um:
      value: 148
      plus_minus: 18
      reads_as: the logistic width ΔLc
      n: 280
      where: "Results, Buckling measurements: 148 ± 18 µm"
    friction_nNs_per_um2:
      value: 0.8
      plus_minus: 0.6
      reads_as: half the inter-quartile range of the ensemble
      n: 280
      where: "Results, Buckling measurements: η = 0.8 ± 0.6 nN s/µm²"
    active_force_nN_per_um:
      value: 1.0
      plus_minus: 0.6
      reads_as: the spread of f across the ensemble (half the inter-quartile range)
      n: 280
      where: "Buckling theory: f ∼ 1.0 ± 0.6 nN/µm for both species"
    collision_events:
      value: 280
      where: "Figure 3c caption: totally N = 280 events"
