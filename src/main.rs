//! `buckle`: thin entry point; all logic lives in the library (`buckle::cli`).

fn main() {
    std::process::exit(buckle::cli::main(std::env::args_os()));
}
