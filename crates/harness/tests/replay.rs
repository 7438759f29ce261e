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
        for target in ["config", "measurements", "curve", "units", "gcode"] {
            sidenotch_harness::run(target, &data);
        }
    }

    #[test]
    fn random_text_near_the_formats_never_breaks_a_reader(
        lines in proptest::collection::vec("[a-z_]{0,12}( = |,|:)[-0-9.eE+]{0,8}(mm|N|deg|x|,|\\.)?", 0..20)
    ) {
        let text = lines.join("\n");
        for target in ["config", "measurements", "curve", "units", "gcode"] {
            sidenotch_harness::run(target, text.as_bytes());
        }
    }

    #[test]
    fn the_solver_meets_its_invariants_on_random_valid_instruments(data in proptest::collection::vec(any::<u8>(), 16..96)) {
        sidenotch_harness::solver(&data);
    }
}
