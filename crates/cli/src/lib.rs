//! The command-line tools of sidenotch: the verbs of `sidenotch` and the design search
//! `sidenotch-design`, as a library the two thin binaries call. Parse, call the library
//! crates, print; exit codes 0 success, 2 bad input (one line naming the file and field),
//! 1 internal failure.

pub mod app;
pub mod args;
pub mod calibrate;
pub mod compare;
pub mod completions;
pub mod config_out;
pub mod design;
pub mod diagnose;
pub mod error;
pub mod export;
pub mod figures;
pub mod files;
pub mod fit;
pub mod import;
pub mod info;
pub mod manpages;
pub mod progress;
pub mod quantity;
pub mod report;
pub mod simulate;
pub mod sweep;
pub mod synth;
