//! The bead chain at the paper's scale (Lc = 62.37σ) and its hard cases, through the library:
//! the implicit integrator against the explicit reference, the numerical threshold against the
//! analytic Lc, and the configurations where an integrator is most likely to fail (a head-on
//! symmetric start, a chain at exactly Lc, very stiff bending, the shortest chains, a bead
//! wedged against both walls).

use buckle::simulate::Vec2;
use buckle::simulate::runs::{
    CollisionModel, PAPER_LC_SIGMA, collide, sweep_beads, threshold_sweep,
};
use buckle::simulate::scene::{IntegratorKind, ObservableSpec, Scene};
use buckle::simulate::{Integrator, run_scene};

/// Γc from the theory module (the paper's 30.5722, Sekimoto et al. 1995).
fn gamma_c() -> f64 {
    buckle::theory::critical::critical_gamma().expect("critical Γ")
}

fn min_angle(r: &buckle::simulate::runs::CollisionRun) -> f64 {
    r.front_mid_end_angle
        .value
        .iter()
        .copied()
        .fold(180.0, f64::min)
}

#[test]
fn at_the_paper_scale_the_long_chain_buckles_and_a_short_one_does_not() {
    let model = CollisionModel::paper_default(gamma_c());
    assert_eq!(model.lc_sigma, PAPER_LC_SIGMA);
    let long = collide(&model, 201, None).unwrap();
    let short = collide(&model, 100, None).unwrap();
    assert!((long.length_ratio - 1.60).abs() < 0.01);
    assert!((short.length_ratio - 0.79).abs() < 0.01);
    assert!(min_angle(&long) < 150.0, "201 beads: {}", min_angle(&long));
    assert!(
        min_angle(&short) > 170.0,
        "100 beads: {}",
        min_angle(&short)
    );
    assert_eq!(long.unstable, Some(true));
    assert_eq!(short.unstable, Some(false));
    // The implicit run costs a few thousand steps where the explicit one needs ~10⁹.
    assert!(
        long.explicit_steps > 1e5 * long.steps as f64,
        "{}",
        long.steps
    );
}

#[test]
fn the_numerical_threshold_is_bracketed_within_one_bead_and_two_percent_of_lc() {
    // Independent value: the analytic Lc = (Γc B/f)^{1/3} = 62.37σ of the paper's caption.
    let model = CollisionModel::sweep_default(gamma_c());
    let sweep = threshold_sweep(&model, &sweep_beads(&model, 0.95, 1.05)).unwrap();
    assert!((sweep.analytic_lc_sigma - 62.37).abs() < 1e-3);
    let [lo, hi] = sweep
        .bracket_sigma
        .expect("a stable chain next to an unstable one");
    assert!((hi - lo - 0.5).abs() < 1e-12, "one bead apart: {lo}..{hi}");
    assert!(sweep.monotone, "stability must change once along the grid");
    let rel = sweep.relative_difference.unwrap();
    let rel_zero = sweep.growth_zero_relative_difference.unwrap();
    assert!(rel.abs() < 0.02, "bracket midpoint off by {rel}");
    assert!(rel_zero.abs() < 0.02, "growth zero off by {rel_zero}");
}

#[test]
fn implicit_default_agrees_with_explicit_at_a_quarter_of_the_stability_bound() {
    // The accuracy study's scene (figure S6's long chain scaled to Lc = 10σ, where explicit
    // stepping is cheap): the implicit default must stay within 0.5° of explicit Euler at
    // dt = bound/4 at every sample of the whole run, through contact, buckling and rotation.
    let mut model = CollisionModel::sweep_default(gamma_c());
    model.lc_sigma = 10.0;
    model.duration_lc_transits = 4.0;
    let angle = |m: &CollisionModel| {
        let scene = m.scene(33, vec![ObservableSpec::FrontMidEndAngle], 200);
        let out = run_scene(&scene).unwrap();
        (out.observations.front_mid_end_angle.unwrap(), out.steps)
    };
    let (implicit, steps_i) = angle(&model);
    let explicit_model = CollisionModel {
        integrator: IntegratorKind::Explicit,
        stability_margin: 0.25,
        ..model.clone()
    };
    let (explicit, steps_e) = angle(&explicit_model);
    assert_eq!(implicit.time.len(), explicit.time.len());
    let worst = implicit
        .value
        .iter()
        .zip(&explicit.value)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    let swing = 180.0 - explicit.value.iter().copied().fold(180.0, f64::min);
    assert!(swing > 45.0, "the scene must buckle to be a test: {swing}");
    assert!(worst < 0.5, "largest difference {worst}°");
    assert!(steps_i * 100 < steps_e, "{steps_i} vs {steps_e}");
}

#[test]
fn a_head_on_start_stays_exactly_symmetric_and_only_the_offset_buckles_it() {
    let mut model = CollisionModel::paper_default(gamma_c());
    model.duration_lc_transits = 2.0;
    model.offset_sigma = 0.0;
    let head_on = collide(&model, 201, None).unwrap();
    assert!(
        head_on
            .front_mid_end_angle
            .value
            .iter()
            .all(|a| *a == 180.0),
        "mirror symmetry must hold to the last bit"
    );
    assert!(!head_on.buckled && head_on.growth_rate.is_none());
    model.offset_sigma = 1.0;
    let off = collide(&model, 201, None).unwrap();
    assert!(off.buckled, "max deviation {}", off.max_deviation_deg);
}

#[test]
fn a_chain_at_exactly_the_analytic_lc_is_marginal() {
    // Lc = 62σ exactly, a 125-bead chain of L = 62σ: the continuum theory puts it on the
    // threshold, so its growth rate must be small against those 5 % to either side, and its
    // deviation stays in the linear regime over the run.
    let mut model = CollisionModel::sweep_default(gamma_c());
    model.lc_sigma = 62.0;
    let at = collide(&model, 125, None).unwrap();
    let below = collide(&model, 119, None).unwrap();
    let above = collide(&model, 131, None).unwrap();
    let (g, gb, ga) = (
        at.growth_rate.unwrap(),
        below.growth_rate.unwrap(),
        above.growth_rate.unwrap(),
    );
    assert!(gb < 0.0 && ga > 0.0, "{gb} {ga}");
    assert!(g.abs() < 0.2 * gb.abs().min(ga), "{g} vs {gb}, {ga}");
    assert!(at.max_deviation_deg < model.threshold_deg);
}

#[test]
fn a_hundredfold_stiffer_bending_stays_stable_and_barely_costs_steps() {
    // κ_b × 100 shrinks the explicit bound a hundredfold; the implicit step count of the
    // 21-bead chain of figure S6 must barely change, and the chain stay straight and finite.
    let model = CollisionModel::paper_default(gamma_c());
    let stiff = CollisionModel {
        lc_sigma: model.lc_sigma * 100f64.cbrt(),
        ..model.clone()
    };
    assert!((stiff.kappa_b() / model.kappa_b() - 100.0).abs() < 1e-9);
    let soft = collide(&model, 21, None).unwrap();
    let hard = collide(&stiff, 21, None).unwrap();
    assert!(
        (soft.explicit_bound / hard.explicit_bound - 100.0).abs() < 5.0,
        "{} vs {}",
        soft.explicit_bound,
        hard.explicit_bound
    );
    assert!(
        (hard.steps as f64) < 1.2 * soft.steps as f64,
        "{} vs {} steps",
        hard.steps,
        soft.steps
    );
    assert!(
        hard.front_mid_end_angle
            .value
            .iter()
            .all(|a| a.is_finite() && *a > 179.9)
    );
}

/// The head's positions over a run of `yaml` with `integrator` set.
fn head_path(yaml: &str, integrator: &str) -> Vec<[f64; 2]> {
    let scene =
        Scene::from_yaml(&yaml.replace("run: {", &format!("run: {{integrator: {integrator}, ")))
            .unwrap();
    let out = run_scene(&scene).unwrap();
    out.observations
        .trajectories
        .unwrap()
        .frames
        .iter()
        .map(|f| f[0])
        .collect()
}

#[test]
fn two_and_three_bead_chains_agree_between_the_integrators() {
    for beads in [2, 3] {
        let yaml = format!(
            "chain: {{beads: {beads}, head: [2.0, 0.3], heading_deg: 175}}
effects: {{bonds: {{k_bond: 20000}}, bending: {{kappa_b: 300}}, propulsion: {{active_force: 1}},
          obstacle: {{v_trap: {{angle_deg: 90}}}}, friction: isotropic}}
run: {{duration: 6.0}}
observe: [trajectories: {{frames: 13}}]"
        );
        let implicit = head_path(&yaml, "implicit");
        let explicit = head_path(&yaml, "explicit");
        let worst = implicit
            .iter()
            .zip(&explicit)
            .map(|(a, b)| ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt())
            .fold(0.0, f64::max);
        assert!(worst < 2e-3, "{beads} beads: head paths differ by {worst}σ");
        // The head ends held in the apex region.
        let end = implicit.last().unwrap();
        assert!(end[0].hypot(end[1]) < 1.0, "{end:?}");
    }
}

#[test]
fn a_bead_wedged_against_both_walls_rests_where_the_two_contacts_balance_propulsion() {
    // Closed form: a 2-bead chain pushed along the axis of a 90° trap. Only the head touches
    // (the second bead is ≈ 0.85σ from each wall, beyond the WCA cutoff 2^{1/6}/2 ≈ 0.56σ), and
    // each wall pushes along its normal, at 45° to the axis: 2 f(r) cos 45° = 2F_a, so the
    // WCA force at the head's wall distance r is f(r) = √2 F_a, and the head rests at √2·r
    // from the apex. r is found by bisection of the WCA force (monotone on (0, r_c)).
    let wca = buckle::simulate::effects::Wca::new(1.0, 0.5);
    let force = |r: f64| wca.force_over_r(r * r) * r;
    let (mut lo, mut hi) = (0.3, wca.cutoff());
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if force(mid) > 2f64.sqrt() {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let rest = 2f64.sqrt() * 0.5 * (lo + hi);
    for integrator in ["implicit", "explicit"] {
        let scene = Scene::from_yaml(&format!(
            "chain: {{beads: 2, head: [1.5, 0], heading_deg: 180}}
effects: {{bonds: {{k_bond: 20000}}, propulsion: {{active_force: 1}},
          obstacle: {{v_trap: {{angle_deg: 90}}}}, friction: isotropic}}
run: {{duration: 20.0, integrator: {integrator}}}"
        ))
        .unwrap();
        let mut it = Integrator::new(&scene).unwrap();
        it.run(&scene).unwrap();
        let head: Vec2 = it.positions()[0];
        assert!(
            (head.x - rest).abs() < 1e-6 && head.y.abs() < 1e-12,
            "{integrator}: head at {head:?}, closed form ({rest}, 0)"
        );
    }
}
