  # A third species with its own truth, appended to data/synthetic.yaml by tests/paper.rs:
  # a lab adding a species adds data only.
  - id: phormidium_testum
    name: Phormidium testum
    strain: TEST 0000-1
    bending_modulus:
      median_Jm: 2.0e-16
      log_sd: 0.25
    friction:
      median_nNs_per_um2: 0.5
      log_sd: 0.6
    bending:
      filaments: 8
      tests: [2, 6]
    collisions:
      events: 200
      length_um: {median: 210, log_sd: 0.5, min_um: 40, max_um: 600}
      velocity_um_s: [1.5, 3.0]
      repeat_probability: 0.4
      max_observations: 6
    lengths:
      count: 300
      mode_um: 190
      log_sd: 0.5
      min_um: 10
      max_um: 1500
