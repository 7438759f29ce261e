//! `sidenotch`: model, check and design superelastic side-notched tube instruments.
//!
//! A thin binary: parse, call the library crates, print. Exit codes: 0 success,
//! 2 bad input (one line naming the file and field), 1 internal failure.

fn main() {
    std::process::exit(sidenotch_cli::error::main_with_exit_code(
        "sidenotch",
        sidenotch_cli::app::run,
    ));
}
