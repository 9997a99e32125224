//! `buckle`: thin entry point; all logic lives in the library (`buckle::cli`, `buckle::paper`).

/// Every allocation is counted per thread so the run record can show each step's peak memory.
/// The binary chooses its allocator; the library forces none on its users.
#[global_allocator]
static ALLOCATOR: buckle::workflow::memory::TrackingAllocator =
    buckle::workflow::memory::TrackingAllocator;

fn main() {
    small_pages();
    std::process::exit(buckle::cli::main(buckle::paper::app(), std::env::args_os()));
}

/// Transparent huge pages off for this process and its children (`git`, Slurm's commands),
/// as the binary's choice beside its allocator's. mimalloc asks for huge pages (its
/// `MIMALLOC_ALLOW_THP=0` does the same as this), so the first touch of each
/// 2 MiB of fresh heap zeroes all of it: `perf record` put a sixth of a no-op run's CPU in the
/// kernel's `folio_zero_user` under mimalloc's page set-up, for runs that use a few MB. With
/// 4 KiB pages (A/B, alternating, 60 runs each) a no-op took 8.4 ms against 9.4 ms and the
/// forced Kirchhoff sweep 26.0 ms against 27.1 ms. A cold run was no slower: 13.4, 11.4 and
/// 10.7 s against 14.6, 11.8 and 11.1 s with huge pages, in alternating pairs.
#[cfg(target_os = "linux")]
fn small_pages() {
    // SAFETY: PR_SET_THP_DISABLE takes integers only and touches no memory of ours; on a
    // kernel without it the call fails and nothing changes.
    unsafe {
        // the kernel reads the arguments as unsigned longs
        let (on, unused): (libc::c_ulong, libc::c_ulong) = (1, 0);
        libc::prctl(libc::PR_SET_THP_DISABLE, on, unused, unused, unused);
    }
}

#[cfg(not(target_os = "linux"))]
fn small_pages() {}
