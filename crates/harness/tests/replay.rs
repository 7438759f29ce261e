//! The fuzz targets' regression inputs (`fuzz/regressions/<target>/`) and the committed
//! inputs of the project, replayed through the same harnesses as the fuzzer uses; then a
//! short proptest-driven campaign of random inputs through every harness, so that the
//! ordinary tests also exercise them (the long campaigns are `fuzz/run.sh`).

use std::path::{Path, PathBuf};

use proptest::prelude::*;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn files_in(dir: &Path, ext: Option<&str>) -> Vec<PathBuf> {
    let mut out = Vec::new();
    if let Ok(rd) = std::fs::read_dir(dir) {
        for e in rd.flatten() {
            let p = e.path();
            if p.is_dir() {
                out.extend(files_in(&p, ext));
            } else if ext.is_none_or(|x| p.extension().is_some_and(|e| e == x)) {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

#[test]
fn every_regression_input_of_the_fuzz_targets_passes_its_harness() {
    let dir = root().join("fuzz/regressions");
    let mut count = 0;
    for target in sidenotch_harness::TARGETS {
        for f in files_in(&dir.join(target), None) {
            let data = std::fs::read(&f).unwrap();
            assert!(sidenotch_harness::run(target, &data));
            count += 1;
        }
    }
    assert!(count >= 6, "{count} regression inputs");
    // The two newest targets have their seeds, and seeds that reach a result (so that
    // the checks of an `Ok` run, not only those of a refusal).
    for target in ["wide", "calibrate"] {
        assert!(files_in(&dir.join(target), None).len() >= 2, "{target}");
    }
    let seed = |t: &str, f: &str| std::fs::read(dir.join(t).join(f)).unwrap();
    for f in ["spreadsheet-export.bin", "phase-inferred.bin"] {
        assert!(sidenotch_harness::wide_imported(&seed("wide", f)), "{f}");
    }
    for f in [
        "hostile-header-and-mapping.bin",
        "huge-and-overflowing-numbers.bin",
    ] {
        assert!(!sidenotch_harness::wide_imported(&seed("wide", f)), "{f}");
    }
    for f in ["one-set-friction.bin", "two-sets-leave-one-out.bin"] {
        assert!(sidenotch_harness::calibrated(&seed("calibrate", f)), "{f}");
    }
    for f in ["names-with-control-characters.bin", "huge-reading.bin"] {
        assert!(!sidenotch_harness::calibrated(&seed("calibrate", f)), "{f}");
    }
}

#[test]
fn the_committed_inputs_pass_their_harnesses() {
    let r = root();
    for f in files_in(&r.join("configs"), Some("toml"))
        .into_iter()
        .chain(files_in(&r.join("tests/corpus"), Some("toml")))
    {
        sidenotch_harness::config(&std::fs::read(&f).unwrap());
    }
    for f in files_in(&r.join("tests/corpus"), Some("csv"))
        .into_iter()
        .chain(files_in(&r.join("configs"), Some("csv")))
    {
        let data = std::fs::read(&f).unwrap();
        sidenotch_harness::curve(&data);
        sidenotch_harness::measurements(&data);
    }
    for f in files_in(&r.join("docs/tutorial"), Some("csv")) {
        sidenotch_harness::measurements(&std::fs::read(&f).unwrap());
    }
    for f in files_in(&r.join("results/export"), Some("nc")) {
        sidenotch_harness::gcode(&std::fs::read(&f).unwrap());
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, failure_persistence: None, rng_seed: proptest::test_runner::RngSeed::Fixed(6), ..ProptestConfig::default() })]

    #[test]
    fn random_bytes_never_break_a_reader(data in proptest::collection::vec(any::<u8>(), 0..400)) {
        for target in ["config", "measurements", "curve", "units", "gcode", "wide"] {
            sidenotch_harness::run(target, &data);
        }
    }

    #[test]
    fn random_text_near_the_formats_never_breaks_a_reader(
        lines in proptest::collection::vec("[a-z_]{0,12}( = |,|:)[-0-9.eE+]{0,8}(mm|N|deg|x|,|\\.)?", 0..20)
    ) {
        let text = lines.join("\n");
        for target in ["config", "measurements", "curve", "units", "gcode", "wide"] {
            sidenotch_harness::run(target, text.as_bytes());
        }
    }

    #[test]
    fn the_solver_meets_its_invariants_on_random_valid_instruments(data in proptest::collection::vec(any::<u8>(), 16..96)) {
        sidenotch_harness::solver(&data);
    }

    /// One force from rest, with and without the early end of its trace: the same states
    /// (`single_query_stats` runs the same check on many more).
    #[test]
    fn single_queries_end_their_trace_early_without_changing_a_state(data in proptest::collection::vec(any::<u8>(), 64..65)) {
        sidenotch_harness::check_single_queries(&sidenotch_harness::solver_case(&data));
    }
}

/// A wide table near the format: a mapping of the keys to columns by name or position,
/// and rows of numbers, phases and junk under a header with a secret column.
fn wide_case(flags: u8, mapping: &[String], header: &[String], rows: &[Vec<String>]) -> Vec<u8> {
    let mut out = vec![flags];
    out.extend(mapping.join(",").bytes());
    out.push(b'\n');
    out.extend(header.join(",").bytes());
    for r in rows {
        out.push(b'\n');
        out.extend(r.join(",").bytes());
    }
    out
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, failure_persistence: None, rng_seed: proptest::test_runner::RngSeed::Fixed(7), ..ProptestConfig::default() })]

    /// Wide tables near the format through the importer: a refusal in one short line
    /// that never repeats the secret header cell or a cell; an import that reads back.
    #[test]
    fn random_wide_tables_import_or_refuse_in_one_line(
        flags in any::<u8>(),
        mapping in proptest::collection::vec("(trial|phase|force|theta|notch|x_O2|y_O2)=(Trial|Phase|F \\(mN\\)|T|A|B|#[1-7]|A\\.\\.B|A\\|B)", 1..5),
        rows in proptest::collection::vec(proptest::collection::vec("(-?[0-9]{1,3}(\\.[0-9]{1,3})?|load|unload|u|x|1e30[0-9]|)", 7), 0..12),
    ) {
        let secret = "zq-Secret-9";
        let header: Vec<String> = ["Trial", "Phase", "F (mN)", "T", "A", "B", secret]
            .iter().map(|s| s.to_string()).collect();
        let rows: Vec<Vec<String>> = rows
            .into_iter()
            .map(|mut r| { r[6] = format!("{secret}{}", r[6]); r })
            .collect();
        let data = wide_case(flags, &mapping, &header, &rows);
        sidenotch_harness::wide(&data);
        // The secret column is never named in a refusal.
        let (_, m, table) = sidenotch_harness::wide_input(&data);
        if let Ok(spec) = sidenotch_measure::wide::ColumnSpec::parse(&m) {
            let s = sidenotch_measure::wide::ImportSettings {
                columns: spec,
                notch_order: Some(sidenotch_measure::wide::NotchOrder::BaseFirst),
                ..Default::default()
            };
            if let Err(e) = sidenotch_measure::wide::import("w.csv", &table, &s) {
                let e = e.to_string();
                prop_assert!(!e.contains("Secret"), "{}", e);
            }
        }
    }
}

proptest! {
    // Each case fits and predicts (bounded, but a solve per group per evaluation): few
    // cases, a fixed seed.
    #![proptest_config(ProptestConfig { cases: 12, failure_persistence: None, rng_seed: proptest::test_runner::RngSeed::Fixed(8), ..ProptestConfig::default() })]

    /// Calibrations from random sets and names: finite numbers, or a one-line refusal.
    #[test]
    fn random_calibrations_hold_finite_numbers_or_refuse_in_one_line(
        // Mostly distinct instrument names (bit 6), so that most cases reach the fit.
        flags in any::<u8>().prop_map(|f| if f & 0x10 == 0 { f | 0x40 } else { f }),
        shared in proptest::sample::subsequence(vec!["friction.mu", "material.plateau_scale", "depth_offset.dg_mm", "friction.nu", "\u{1b}[2Jmaterial", "notch_set"], 1..3),
        each in proptest::sample::subsequence(vec!["notch_set", "friction.mu", "initial_set.theta0_deg", "bogus"], 0..2),
        rows in proptest::collection::vec((any::<bool>(), 1u32..4, 0u32..10, -5.0f64..150.0), 1..10),
    ) {
        let mut csv = String::from("phase,trial,force_N,quantity,notch,value\n");
        let mut seen = std::collections::BTreeSet::new();
        for (unload, t, k, v) in rows.iter().filter(|r| seen.insert((r.0, r.1, r.2))) {
            csv += &format!("{},{t},{},theta_deg,,{v}\n", if *unload { "unload" } else { "load" }, 0.1 * *k as f64);
        }
        let mut data = vec![flags];
        data.extend(format!("{}\n{}\n{csv}\n---\n{csv}\n---\n{csv}", shared.join(","), each.join(",")).bytes());
        sidenotch_harness::calibrate(&data);
    }
}
