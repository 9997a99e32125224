//! `buckle`: thin entry point; all logic lives in the library (`buckle::cli`, `buckle::paper`).

/// Every allocation is counted per thread so the run record can show each step's peak memory.
/// The binary chooses its allocator; the library forces none on its users.
#[global_allocator]
static ALLOCATOR: buckle::workflow::memory::TrackingAllocator =
    buckle::workflow::memory::TrackingAllocator;

fn main() {
    let code = buckle::cli::main(buckle::paper::app(), std::env::args_os());
    exit_now(code);
}

/// Exit without the C library's exit handlers, once the standard streams are flushed. Every
/// file buckle writes is complete (synced and renamed) before `cli::main` returns, and the
/// cache lock is let go of; what the handlers would still do is mimalloc's clean-up, a
/// hundred and fifty `madvise` calls returning pages of a heap the kernel is about to take
/// back whole (strace of a forced Kirchhoff sweep: the last milliseconds of the process).
fn exit_now(code: i32) -> ! {
    use std::io::Write;
    let _ = std::io::stdout().flush();
    let _ = std::io::stderr().flush();
    // SAFETY: `_exit` ends the process at once; nothing of ours runs after it.
    unsafe { libc::_exit(code) }
}

/// Transparent huge pages off for this process and its children (`git`, Slurm's commands),
/// as the binary's choice beside its allocator's. mimalloc asks for huge pages (its
/// `MIMALLOC_ALLOW_THP=0` does the same as this), so the first touch of each
/// 2 MiB of fresh heap zeroes all of it: `perf record` put a sixth of a no-op run's CPU in the
/// kernel's `folio_zero_user` under mimalloc's page set-up, for runs that use a few MB. With
/// 4 KiB pages (A/B, alternating, 60 runs each) a no-op took 8.4 ms against 9.4 ms and the
/// forced Kirchhoff sweep 26.0 ms against 27.1 ms. A cold run was no slower: 13.4, 11.4 and
/// 10.7 s against 14.6, 11.8 and 11.1 s with huge pages, in alternating pairs.
///
/// It runs from `.preinit_array`, before any constructor or allocation: the allocator's first
/// heap is set up before `main`, and when this ran in `main` its first 2 MiB had already been
/// zeroed as a huge page, half a millisecond of every start (`perf stat -r 100 buckle
/// --version`: 2.9 ms with `MIMALLOC_ALLOW_THP=0` against 3.4 ms without).
#[cfg(target_os = "linux")]
#[used]
#[unsafe(link_section = ".preinit_array")]
static SMALL_PAGES_FIRST: extern "C" fn() = small_pages;

#[cfg(target_os = "linux")]
extern "C" fn small_pages() {
    // SAFETY: PR_SET_THP_DISABLE takes integers only and touches no memory of ours; on a
    // kernel without it the call fails and nothing changes.
    unsafe {
        // the kernel reads the arguments as unsigned longs
        let (on, unused): (libc::c_ulong, libc::c_ulong) = (1, 0);
        libc::prctl(libc::PR_SET_THP_DISABLE, on, unused, unused, unused);
    }
}
