//! End-to-end runs of the command-line tool, timed as a user sees them: the process from
//! start to exit, output written (issue: `sidenotch simulate --forces 0:2:0.0002`, 10 001
//! tensions, in at most 0.1 s with CSV and with JSON). `cargo bench -p sidenotch-cli
//! --bench end_to_end` writes `results/bench.md` (section "output").

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Instant;

/// Runs of each case; the median is reported, with the fastest and slowest.
const RUNS: usize = 15;

struct Case {
    what: &'static str,
    args: &'static [&'static str],
}

const CASES: &[Case] = &[
    Case {
        what: "CSV table file, CSV on stdout",
        args: &["--print", "csv", "--no-plot"],
    },
    Case {
        what: "JSON table file, JSON on stdout (compact)",
        args: &["--json", "--no-plot"],
    },
    Case {
        what: "CSV table file, JSON on stdout (`--print json`)",
        args: &["--print", "json", "--no-plot"],
    },
    Case {
        what: "JSON table file and stdout, `--pretty`",
        args: &["--json", "--pretty", "--no-plot"],
    },
    Case {
        what: "CSV table file and stdout, the figure drawn (SVG + PNG)",
        args: &["--print", "csv"],
    },
];

/// One run: wall time \[s\] and bytes printed.
fn run(exe: &str, dir: &Path, config: &Path, extra: &[&str]) -> (f64, u64) {
    let out = dir.join("out");
    let _ = std::fs::remove_dir_all(&out);
    let stdout = std::fs::File::create(dir.join("stdout")).expect("a file for stdout");
    let t = Instant::now();
    let status = Command::new(exe)
        .arg("simulate")
        .arg("--config")
        .arg(config)
        .args(["--forces", "0:2:0.0002", "--out"])
        .arg(&out)
        .args(extra)
        .stdout(stdout)
        .stderr(Stdio::null())
        .status()
        .expect("the binary runs");
    let secs = t.elapsed().as_secs_f64();
    assert!(status.success(), "simulate {extra:?} failed");
    let bytes = std::fs::metadata(dir.join("stdout")).map_or(0, |m| m.len());
    (secs, bytes)
}

fn main() {
    let exe = env!("CARGO_BIN_EXE_sidenotch");
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let config = root.join("configs/sample-1.toml");
    let tmp = tempfile::tempdir().expect("a temporary folder");
    let mut body = String::from("## Output: `simulate` end to end\n\n");
    body += &format!(
        "Machine: {}. Command: `cargo bench -p sidenotch-cli --bench end_to_end`: `sidenotch simulate --config configs/sample-1.toml --forces 0:2:0.0002` (10 001 tensions, one loading path, every state) as a process from start to exit, standard output to a file, {RUNS} runs of each (median, fastest–slowest). The tables are formatted in blocks on every core and written as they are made.\n\n",
        sidenotch_bench::machine()
    );
    body += "| case | median | fastest–slowest | printed |\n|---|---|---|---|\n";
    for case in CASES {
        let mut times: Vec<f64> = Vec::with_capacity(RUNS);
        let mut bytes = 0;
        for _ in 0..RUNS {
            let (t, b) = run(exe, tmp.path(), &config, case.args);
            times.push(t);
            bytes = b;
        }
        times.sort_by(f64::total_cmp);
        let line = format!(
            "| {} | {:.3} s | {:.3}–{:.3} s | {:.1} MB |\n",
            case.what,
            times[RUNS / 2],
            times[0],
            times[RUNS - 1],
            bytes as f64 / 1e6
        );
        print!("{line}");
        body += &line;
    }
    body += "\nTarget (issue 15): at most 0.1 s with CSV and with JSON.\n";
    sidenotch_bench::write_section(env!("CARGO_MANIFEST_DIR"), "output", &body);
}
