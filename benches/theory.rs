//! Benchmarks of the theory module: the workflow's 30-Γ profile library at n = 64 (Γ − Γc
//! geometric, as the `kirchhoff_sweep` step builds it), one right-hand side of the Kirchhoff
//! method of lines, one ROS2 time step with the analytic Jacobian and the O(n) banded stage
//! solve (fresh Jacobian and factorisation, and reusing them) for n = 64 … 1024, the dense
//! finite-difference reference step for comparison, the O(n) linear-mode search, and sin/cos
//! of 1024 angles four lanes at a time (`libm4::sincos`, libm's bits) against libm one by one.
//!
//! Run: `cargo bench --bench theory`

use buckle::libm4::sincos::sin_cos_4;
use buckle::theory::critical_gamma;
use buckle::theory::kirchhoff::RunOptions;
use buckle::theory::kirchhoff::grid::{Discretisation, Workspace};
use buckle::theory::kirchhoff::ros2::{BandedKirchhoff, OdeSystem, Ros2, StageSolver};
use buckle::theory::kirchhoff::stability::{linear_mode, linear_mode_dense};
use buckle::theory::sweep::{library_gammas, profile_library};
use divan::Bencher;

fn main() {
    divan::main();
}

const SIZES: [usize; 5] = [64, 128, 256, 512, 1024];

fn buckled_shape(n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| {
            let s = (i as f64 + 0.5) / n as f64;
            1.2 * (1.0 - s).powi(3) + 0.1 * (6.0 * s).sin()
        })
        .collect()
}

/// The library exactly as workflow.yaml's `kirchhoff_sweep` asks for it (count 30,
/// first_over_critical 1.05, length_ratio_max 9, default run options).
#[divan::bench(sample_count = 10)]
fn sweep_30_gamma_n64(bencher: Bencher) {
    let gammas = library_gammas(critical_gamma().expect("Γc"), 1.05, 9.0, 30);
    let options = RunOptions::default();
    bencher.bench(|| profile_library(divan::black_box(&gammas), &options).expect("sweep"));
}

#[divan::bench(args = SIZES)]
fn rhs_evaluation(bencher: Bencher, n: usize) {
    let d = Discretisation::new(n, 1000.0);
    let phi = buckled_shape(n);
    let mut out = vec![0.0; n];
    let mut ws = Workspace::new(n);
    bencher.bench_local(|| {
        d.rhs(divan::black_box(&phi), &mut out, &mut ws);
        divan::black_box(out[0])
    });
}

struct Sys(Discretisation, Workspace);
impl OdeSystem for Sys {
    fn dim(&self) -> usize {
        self.0.n
    }
    fn rhs(&mut self, y: &[f64], dy: &mut [f64]) {
        self.0.rhs(y, dy, &mut self.1);
    }
}

fn setup(n: usize) -> (Sys, Vec<f64>, Vec<f64>) {
    let mut sys = Sys(Discretisation::new(n, 1000.0), Workspace::new(n));
    let y = buckled_shape(n);
    let mut f = vec![0.0; n];
    sys.rhs(&y, &mut f);
    (sys, y, f)
}

/// One ROS2 step with a fresh analytic Jacobian and banded factorisation: O(n).
#[divan::bench(args = SIZES)]
fn time_step_fresh_jacobian(bencher: Bencher, n: usize) {
    let (mut sys, y, f) = setup(n);
    let mut ros = Ros2::with_solver(n, 1e-3, BandedKirchhoff::new(&sys.0));
    bencher.bench_local(|| {
        ros.invalidate_jacobian();
        ros.step(&mut sys, &y, &f, 1e-6).expect("step")
    });
}

/// One ROS2 step reusing Jacobian and factorisation (2 right-hand sides + 2 banded solves).
#[divan::bench(args = SIZES)]
fn time_step_reused_factorisation(bencher: Bencher, n: usize) {
    let (mut sys, y, f) = setup(n);
    let mut ros = Ros2::with_solver(n, 1e-3, BandedKirchhoff::new(&sys.0));
    ros.max_jacobian_age = usize::MAX;
    ros.step(&mut sys, &y, &f, 1e-6).expect("step");
    bencher.bench_local(|| ros.step(&mut sys, &y, &f, 1e-6).expect("step"));
}

/// The stage solve alone (banded, factorisation reused).
#[divan::bench(args = SIZES)]
fn banded_stage_solve(bencher: Bencher, n: usize) {
    let (mut sys, y, f) = setup(n);
    let mut solver = BandedKirchhoff::new(&sys.0);
    solver.freeze(&mut sys, &y, &f);
    solver.factorise(1e-6).expect("factorise");
    let mut k = vec![0.0; n];
    bencher.bench_local(|| {
        solver.solve(divan::black_box(&f), &mut k).expect("solve");
        divan::black_box(k[0])
    });
}

/// The dense reference step: finite-difference Jacobian (n right-hand sides) and LU, O(n³).
#[divan::bench(args = [64, 128, 256], sample_count = 5, sample_size = 1)]
fn time_step_dense_reference(bencher: Bencher, n: usize) {
    let (mut sys, y, f) = setup(n);
    let mut ros = Ros2::new(n, 1e-3);
    bencher.bench_local(|| {
        ros.invalidate_jacobian();
        ros.step(&mut sys, &y, &f, 1e-6).expect("step")
    });
}

/// The linear mode at Γ = 1000: O(n) banded search against the dense Schur reference.
#[divan::bench(args = [64, 256])]
fn linear_mode_banded(bencher: Bencher, n: usize) {
    let d = Discretisation::new(n, 1000.0);
    bencher.bench(|| linear_mode(divan::black_box(&d)).expect("mode"));
}

#[divan::bench(args = [64], sample_count = 10)]
fn linear_mode_dense_schur(bencher: Bencher, n: usize) {
    let d = Discretisation::new(n, 1000.0);
    bencher.bench(|| linear_mode_dense(divan::black_box(&d)).expect("mode"));
}

/// Angles as a buckling run's right-hand side sees them: a bent filament's, within ±1.6 rad.
fn angles_1024() -> Vec<f64> {
    (0..1024)
        .map(|i| 1.6 * (0.37 * i as f64).sin() * (1.0 - i as f64 / 1024.0))
        .collect()
}

#[divan::bench]
fn sin_cos_1024_libm(bencher: Bencher) {
    let x = angles_1024();
    bencher.bench_local(|| {
        let mut acc = 0.0;
        for &v in divan::black_box(&x) {
            let (s, c) = v.sin_cos();
            acc += s + c;
        }
        acc
    });
}

#[divan::bench]
fn sin_cos_1024_four_lanes(bencher: Bencher) {
    let x = angles_1024();
    bencher.bench_local(|| {
        let mut acc = 0.0;
        for q in divan::black_box(&x).chunks_exact(4) {
            let (s, c) = sin_cos_4([q[0], q[1], q[2], q[3]]);
            acc += s.iter().sum::<f64>() + c.iter().sum::<f64>();
        }
        acc
    });
}
