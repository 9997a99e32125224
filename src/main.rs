//! `buckle`: thin entry point; all logic lives in the library (`buckle::cli`, `buckle::paper`).

/// Every allocation is counted per thread so the run record can show each step's peak memory.
/// The binary chooses its allocator; the library forces none on its users.
#[global_allocator]
static ALLOCATOR: buckle::workflow::memory::TrackingAllocator =
    buckle::workflow::memory::TrackingAllocator;

fn main() {
    std::process::exit(buckle::cli::main(buckle::paper::app(), std::env::args_os()));
}
