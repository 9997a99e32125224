//! Bead-chain throughput (bead-steps per second) for N = 201, the paper's longest chain
//! (figure S6): the four effects of the paper's runs, and the same scene with self-avoidance
//! and thermal noise added, to show that effects left out of a scene cost nothing.
//!
//! Run: `cargo bench --bench simulate`

use buckle::simulate::Integrator;
use buckle::simulate::runs::{CollisionModel, PAPER_LC_SIGMA};
use buckle::simulate::scene::{Scene, SelfAvoidanceSpec, ThermalNoiseSpec};
use divan::counter::ItemsCount;

const BEADS: usize = 201;
const STEPS: u64 = 2_000;
const GAMMA_C: f64 = 30.5722;

fn main() {
    divan::main();
}

fn paper_scene() -> Scene {
    let model = CollisionModel {
        lc_sigma: PAPER_LC_SIGMA,
        ..CollisionModel::sweep_default(GAMMA_C)
    };
    model.scene(BEADS, Vec::new(), 1)
}

/// Brings the chain into contact with the trap so the obstacle forces are live.
fn in_contact(scene: &Scene) -> Integrator {
    let mut scene = scene.clone();
    scene.chain.head = [0.8, 0.1];
    match Integrator::new(&scene) {
        Ok(it) => it,
        Err(e) => panic!("bench scene invalid: {e}"),
    }
}

fn run(bencher: divan::Bencher, scene: Scene) {
    bencher
        .counter(ItemsCount::new(BEADS * STEPS as usize))
        .with_inputs(|| in_contact(&scene))
        .bench_local_values(|mut it| {
            for _ in 0..STEPS {
                it.step();
            }
            it
        });
}

#[divan::bench]
fn bonds_bending_propulsion_obstacle(bencher: divan::Bencher) {
    run(bencher, paper_scene());
}

#[divan::bench]
fn plus_self_avoidance_and_thermal_noise(bencher: divan::Bencher) {
    let mut scene = paper_scene();
    scene.effects.self_avoidance = Some(SelfAvoidanceSpec { epsilon: 1.0 });
    scene.effects.thermal_noise = Some(ThermalNoiseSpec { kt: 0.01 });
    run(bencher, scene);
}
