//! Golden outputs of the paper's four samples over their measured load ranges, loading
//! and unloading (`results/golden/`), compared cell by cell with a tolerance, and byte for
//! byte (the paper's law is the default and stays unchanged).
//! Regenerate with `SIDENOTCH_BLESS=1 cargo test --test golden` after a deliberate change.

mod common;

use common::{root, sidenotch, stdout};

/// Absolute tolerance on every number (deg, mm, N), plus a relative part.
const ABS: f64 = 1e-6;
const REL: f64 = 1e-9;

/// (sample, forces) as measured in the paper (Sec. 3.3), ~21 forces each.
pub const CASES: [(&str, &str); 4] = [
    ("sample-1", "0:2:0.1"),
    ("sample-2", "0:1.2:0.06"),
    ("sample-3", "0:4:0.2"),
    ("sample-4", "0:4:0.2"),
];

fn compare(name: &str, got: &str, want: &str) {
    let (g, w): (Vec<&str>, Vec<&str>) = (got.lines().collect(), want.lines().collect());
    assert_eq!(g.len(), w.len(), "{name}: row count");
    assert_eq!(g[0], w[0], "{name}: header");
    let header: Vec<&str> = w[0].split(',').collect();
    for (r, (gl, wl)) in g.iter().zip(&w).enumerate().skip(1) {
        let (gc, wc): (Vec<&str>, Vec<&str>) = (gl.split(',').collect(), wl.split(',').collect());
        assert_eq!(gc.len(), wc.len(), "{name} row {r}");
        for (c, (a, b)) in gc.iter().zip(&wc).enumerate() {
            match (a.parse::<f64>(), b.parse::<f64>()) {
                (Ok(x), Ok(y)) => assert!(
                    (x - y).abs() <= ABS + REL * y.abs(),
                    "{name} row {r} ({}, {}) column {}: {x} vs golden {y}",
                    wc[0],
                    wc[1],
                    header[c]
                ),
                _ => assert_eq!(a, b, "{name} row {r} column {}", header[c]),
            }
        }
    }
}

#[test]
fn samples_match_their_golden_tables() {
    let bless = std::env::var_os("SIDENOTCH_BLESS").is_some();
    let tmp = tempfile::tempdir().unwrap();
    for (name, forces) in CASES {
        let config = root().join(format!("configs/{name}.toml"));
        let out = tmp.path().join(name);
        let o = sidenotch(
            tmp.path(),
            &[
                "simulate",
                "--config",
                config.to_str().unwrap(),
                "--forces",
                forces,
                "--unload",
                "--no-plot",
                "--out",
                out.to_str().unwrap(),
            ],
        );
        assert_eq!(o.status.code(), Some(0), "{name}: {}", common::stderr(&o));
        let got = stdout(&o);
        let golden = root().join(format!("results/golden/{name}.csv"));
        if bless {
            std::fs::create_dir_all(golden.parent().unwrap()).unwrap();
            std::fs::write(&golden, &got).unwrap();
            continue;
        }
        let want = std::fs::read_to_string(&golden)
            .unwrap_or_else(|e| panic!("{}: {e}", golden.display()));
        compare(name, &got, &want);
        // The paper's law is the default: its outputs stay the same to the last digit.
        assert!(got == want, "{name}: not byte for byte the golden table");
    }
}
