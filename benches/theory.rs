//! Benchmarks of the theory module: the full 30-Γ profile library at n = 64, one right-hand side
//! of the Kirchhoff method of lines (O(n) by the rotated-frame tridiagonal solve) and one ROS2
//! time step (fresh finite-difference Jacobian + LU, and with a reused factorisation) for
//! n = 64 … 1024.
//!
//! Run: `cd /work/dev/theory && CARGO_TARGET_DIR=/work/main/target cargo bench --bench theory`

use buckle::theory::kirchhoff::RunOptions;
use buckle::theory::kirchhoff::grid::{Discretisation, Workspace};
use buckle::theory::kirchhoff::ros2::{OdeSystem, Ros2};
use buckle::theory::sweep::{default_gammas, profile_library};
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

#[divan::bench(sample_count = 10)]
fn sweep_30_gamma_n64(bencher: Bencher) {
    let gammas = default_gammas().expect("Γc");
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

/// A step with a fresh Jacobian (n right-hand sides, O(n²)) and LU (O(n³)).
#[divan::bench(args = SIZES, sample_count = 5, sample_size = 1)]
fn time_step_fresh_jacobian(bencher: Bencher, n: usize) {
    let mut sys = Sys(Discretisation::new(n, 1000.0), Workspace::new(n));
    let y = buckled_shape(n);
    let mut f = vec![0.0; n];
    sys.rhs(&y, &mut f);
    let mut ros = Ros2::new(n, 1e-3);
    bencher.bench_local(|| {
        ros.invalidate_jacobian();
        ros.step(&mut sys, &y, &f, 1e-6).expect("step")
    });
}

/// A step reusing Jacobian and factorisation (2 right-hand sides + 2 triangular solves).
#[divan::bench(args = SIZES)]
fn time_step_reused_factorisation(bencher: Bencher, n: usize) {
    let mut sys = Sys(Discretisation::new(n, 1000.0), Workspace::new(n));
    let y = buckled_shape(n);
    let mut f = vec![0.0; n];
    sys.rhs(&y, &mut f);
    let mut ros = Ros2::new(n, 1e-3);
    ros.max_jacobian_age = usize::MAX;
    ros.step(&mut sys, &y, &f, 1e-6).expect("step");
    bencher.bench_local(|| ros.step(&mut sys, &y, &f, 1e-6).expect("step"));
}
