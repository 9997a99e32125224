//! CPU time of the calling thread, for per-step times that count only a step's own work.

/// Seconds of CPU time the calling thread has used (POSIX `CLOCK_THREAD_CPUTIME_ID`; 0 where the
/// clock is unavailable).
pub fn thread_cpu_s() -> f64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid, writable timespec; the call only writes into it.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    if rc == 0 {
        ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::thread_cpu_s;

    #[test]
    fn busy_work_costs_cpu_and_sleeping_does_not() {
        let t0 = thread_cpu_s();
        let mut x = 0u64;
        for i in 0..20_000_000u64 {
            x = x.wrapping_mul(6364136223846793005).wrapping_add(i);
        }
        std::hint::black_box(x);
        let busy = thread_cpu_s() - t0;
        assert!(busy > 1e-3, "busy loop used {busy} s");
        let t1 = thread_cpu_s();
        std::thread::sleep(std::time::Duration::from_millis(50));
        assert!(thread_cpu_s() - t1 < 0.02, "sleep is not CPU");
    }
}
