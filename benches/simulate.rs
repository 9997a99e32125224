//! Bead-chain cost for figure S6 at the paper's scale (201 beads, Lc = 62.37σ, 6 Lc/v₀):
//!
//! - `implicit_s6_run`: wall time of the whole run with the implicit integrator (default
//!   tolerance), start to end.
//! - `explicit_s6_per_step`: the explicit Euler–Maruyama reference, timed per step on the same
//!   chain in contact with the trap. The whole explicit run takes hours (≈ 8·10⁸ steps at its
//!   stability bound ≈ 10⁻⁶), so it is not run: its wall time to the end of the run is this
//!   per-step time × the step count printed before the benchmarks (duration / (margin × bound)),
//!   an extrapolation, said so in the README.
//! - throughput (bead-steps per second) of the explicit step with the four effects of the
//!   paper's runs, and with self-avoidance and thermal noise added, to show that effects left
//!   out of a scene cost nothing; and of the implicit step.
//! - the bending effect's turning angles: `atan2` of 1024 (cross, dot) pairs of a bent chain,
//!   four lanes at a time (`libm4::atan2`, libm's bits) against libm one by one.
//!
//! Run: `cargo bench --bench simulate`

use buckle::libm4::atan2::atan2_4;
use buckle::simulate::runs::CollisionModel;
use buckle::simulate::scene::{
    IntegratorKind, ObservableSpec, Scene, SelfAvoidanceSpec, ThermalNoiseSpec,
};
use buckle::simulate::{Integrator, run_scene};
use divan::counter::ItemsCount;

const BEADS: usize = 201;
const STEPS: u64 = 2_000;
const GAMMA_C: f64 = 30.5722;

fn main() {
    let implicit = paper_scene(IntegratorKind::Implicit);
    let explicit = paper_scene(IntegratorKind::Explicit);
    match (run_scene(&implicit), Integrator::new(&explicit)) {
        (Ok(out), Ok(it)) => {
            let explicit_steps = (explicit.run.duration / it.dt()).round();
            println!(
                "figure S6, {BEADS} beads, {:.1} σ/v₀: implicit {} steps (tolerance {:e}); \
                 explicit {explicit_steps:.3e} steps of dt = {:.3e} (bound {:.3e}). Explicit \
                 wall time to the end = explicit_s6_per_step × {explicit_steps:.3e}.",
                implicit.run.duration,
                out.steps,
                implicit.run.tolerance,
                it.dt(),
                it.stability_bound()
            );
        }
        (Err(e), _) | (_, Err(e)) => panic!("bench scene invalid: {e}"),
    }
    divan::main();
}

/// The 201-bead chain of figure S6 at the paper's scale, as the workflow runs it.
fn paper_scene(integrator: IntegratorKind) -> Scene {
    let model = CollisionModel {
        integrator,
        ..CollisionModel::paper_default(GAMMA_C)
    };
    model.scene(BEADS, vec![ObservableSpec::FrontMidEndAngle], 200)
}

/// The chain in contact with the trap, so the obstacle forces are live.
fn in_contact(scene: &Scene) -> Integrator {
    let mut scene = scene.clone();
    scene.chain.head = [0.8, 0.1];
    match Integrator::new(&scene) {
        Ok(it) => it,
        Err(e) => panic!("bench scene invalid: {e}"),
    }
}

fn steps(bencher: divan::Bencher, scene: Scene, n: u64) {
    bencher
        .counter(ItemsCount::new(BEADS * n as usize))
        .with_inputs(|| in_contact(&scene))
        .bench_local_values(|mut it| {
            for _ in 0..n {
                if let Err(e) = it.step() {
                    panic!("{e}");
                }
            }
            it
        });
}

#[divan::bench(sample_count = 5, sample_size = 1)]
fn implicit_s6_run(bencher: divan::Bencher) {
    let scene = paper_scene(IntegratorKind::Implicit);
    bencher.bench_local(|| match run_scene(&scene) {
        Ok(out) => out.steps,
        Err(e) => panic!("{e}"),
    });
}

/// One explicit step (the counter is bead-steps; divide the time by `STEPS` for one step).
#[divan::bench]
fn explicit_s6_per_step(bencher: divan::Bencher) {
    steps(bencher, paper_scene(IntegratorKind::Explicit), STEPS);
}

#[divan::bench]
fn explicit_plus_self_avoidance_and_thermal_noise(bencher: divan::Bencher) {
    let mut scene = paper_scene(IntegratorKind::Explicit);
    scene.effects.self_avoidance = Some(SelfAvoidanceSpec { epsilon: 1.0 });
    scene.effects.thermal_noise = Some(ThermalNoiseSpec { kt: 0.01 });
    steps(bencher, scene, STEPS);
}

/// Adaptive implicit steps on the chain held in the trap (cost per step, not per run).
#[divan::bench]
fn implicit_per_step(bencher: divan::Bencher) {
    steps(bencher, paper_scene(IntegratorKind::Implicit), 200);
}

/// (b₁ × b₂, b₁ · b₂) of consecutive bonds of a bent chain of bond length ½, turns up to
/// ±0.3 rad: both of the vector code's paths (its polynomial below |ψ| ≈ 1/16, its table above).
fn joints_1024() -> Vec<(f64, f64)> {
    (0..1024)
        .map(|i| {
            let turn = 0.3 * (0.21 * i as f64).sin();
            (0.25 * turn.sin(), 0.25 * turn.cos())
        })
        .collect()
}

#[divan::bench]
fn turning_angles_1024_libm(bencher: divan::Bencher) {
    let j = joints_1024();
    bencher.bench_local(|| {
        divan::black_box(&j)
            .iter()
            .map(|&(y, x)| y.atan2(x))
            .sum::<f64>()
    });
}

#[divan::bench]
fn turning_angles_1024_four_lanes(bencher: divan::Bencher) {
    let j = joints_1024();
    bencher.bench_local(|| {
        divan::black_box(&j)
            .chunks_exact(4)
            .map(|q| {
                atan2_4(
                    [q[0].0, q[1].0, q[2].0, q[3].0],
                    [q[0].1, q[1].1, q[2].1, q[3].1],
                )
                .iter()
                .sum::<f64>()
            })
            .sum::<f64>()
    });
}
