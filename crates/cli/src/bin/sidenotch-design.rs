//! `sidenotch-design --target 180deg --lumen 12mm`: design a side-notched tube instrument.
//!
//! A thin binary over `sidenotch_cli::design`. Exit codes: 0 success, 2 bad input or an
//! infeasible request (one line naming the option or the constraint and by how much),
//! 1 internal failure.

fn main() {
    std::process::exit(sidenotch_cli::error::main_with_exit_code(
        "sidenotch-design",
        sidenotch_cli::design::run,
    ));
}
