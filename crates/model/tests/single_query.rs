//! One force from rest (`PathSettings::prove_single_queries`, docs/model.md §5): a single
//! loading query ends its trace at the query when the state there is proven the only
//! equilibrium at its tension. The state must be the full trace's, bit for bit, and the
//! proof's assumptions must hold on every config the project ships.

use sidenotch_model::internals::{Chain, monotone_laws, prove_unique_state, uniqueness_applies};
use sidenotch_model::{Instrument, Model, PathSettings, Phase, Solver, samples};

/// The four samples, the regression configs and the example configs.
fn models() -> Vec<(String, Model)> {
    let mut out: Vec<(String, Model)> = samples::SAMPLES
        .iter()
        .map(|(name, _, _)| {
            let inst = samples::instrument(name).expect("sample");
            (name.to_string(), inst.model().clone())
        })
        .collect();
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    for dir in [
        root.join("tests/regressions"),
        root.join("../../configs/examples"),
    ] {
        let mut files: Vec<_> = std::fs::read_dir(&dir)
            .expect("config dir")
            .map(|e| e.expect("entry").path())
            .filter(|p| p.extension().is_some_and(|x| x == "toml"))
            .collect();
        files.sort();
        for f in files {
            let inst = Instrument::load(&f).expect("config loads");
            out.push((f.display().to_string(), inst.model().clone()));
        }
    }
    out
}

fn full_trace() -> PathSettings {
    PathSettings {
        prove_single_queries: false,
        ..PathSettings::default()
    }
}

/// A query on a new solver, with the early end and without it: the same state to the last
/// bit (or the same error), at tensions spread over each config's path; within the
/// corrector's tolerance only where the whole path was traced again (a loop or a turn
/// back further on, path/retrace.rs: its steps differ from the first trace's).
#[test]
fn a_single_query_gives_the_state_of_the_full_trace_bit_for_bit() {
    let mut proven = 0usize;
    let mut tolerance_only = 0usize;
    for (name, model) in models() {
        let mut whole = Solver::with_settings(&model, full_trace()).expect("settings");
        let path = whole.loading_path().expect("traces");
        let (top, traced_again) = (path.max_tension(), path.counts().traced_twice);
        let chain = Chain::loading(&model, Phase::Load);
        for k in 1..=24 {
            let f = top * k as f64 / 25.0;
            let early = Solver::new(&model).loading(f);
            // A curve of one tension is the same single query.
            let one = Solver::new(&model).loading_curve(&[f]);
            assert_eq!(
                format!("{:?}", one.map(|mut v| v.pop())),
                format!("{:?}", early.as_ref().map(|s| Some(s.clone()))),
                "{name} at {f} N"
            );
            let full = Solver::with_settings(&model, full_trace())
                .expect("settings")
                .loading(f);
            match (&early, &full) {
                (Ok(a), Ok(b)) if !traced_again => assert_eq!(a, b, "{name} at {f} N"),
                (Ok(a), Ok(b)) => {
                    tolerance_only += 1;
                    assert_eq!(
                        a.multiple_equilibria, b.multiple_equilibria,
                        "{name} at {f} N"
                    );
                    assert_eq!(a.closed_notches(), b.closed_notches(), "{name} at {f} N");
                    for (x, y) in a.notches.iter().zip(&b.notches) {
                        assert!((x.theta_rad - y.theta_rad).abs() < 1e-9, "{name} at {f} N");
                    }
                }
                (Err(a), Err(b)) => assert_eq!(a.to_string(), b.to_string(), "{name} at {f} N"),
                (a, b) => panic!("{name} at {f} N: {a:?} against {b:?}"),
            }
            if let Ok(s) = &full
                && uniqueness_applies(&chain)
            {
                let p = prove_unique_state(&chain, s);
                // A state the full path sees crossed again is never proven unique.
                assert!(!(p.unique && s.multiple_equilibria), "{name} at {f} N");
                proven += usize::from(p.unique);
            }
        }
    }
    // The early end is taken on many of these queries (the samples alone: 62, 30, 70
    // and 89 % of their tensions, docs/performance.md). Only a config traced twice may
    // differ in the last bits: at the default steps one regression config (a loop) is.
    assert!(proven > 100, "{proven}");
    assert!(tolerance_only <= 24, "{tolerance_only}");
}

/// The proof rests on β_j(θ) and M_beam,j(θ) not decreasing on [θ_rest, θ_max]; each
/// model checks that once at `MONOTONE_CHECK_POINTS` angles per notch. On every shipped
/// config the check says what a scan of 4097 angles says, and it holds on all but one
/// (a regression config with teeth tall enough that its wrap angle peaks before closure).
#[test]
fn the_order_check_agrees_with_a_fine_scan_on_the_shipped_configs() {
    let mut falls = Vec::new();
    for (name, model) in models() {
        let chain = Chain::loading(&model, Phase::Load);
        let fine = model.notches.iter().enumerate().all(|(j, nm)| {
            let (lo, hi) = (nm.theta_rest, nm.theta_max);
            let mut last = (f64::NEG_INFINITY, f64::NEG_INFINITY);
            (0..=4096).all(|k| {
                let t = lo + (hi - lo) * k as f64 / 4096.0;
                let ((b, db), (m, dm)) = (chain.wrap(j, t), chain.beam_moment(j, t));
                let ok = db >= 0.0 && dm >= 0.0 && b >= last.0 && m >= last.1;
                last = (b, m);
                ok
            })
        });
        assert_eq!(monotone_laws(&model), fine, "{name}");
        if !fine {
            falls.push(name);
        }
    }
    assert_eq!(falls.len(), 1, "{falls:?}");
    assert!(falls[0].ends_with("tracer-stops-early.toml"), "{falls:?}");
}

/// What the proof does not cover it refuses: unloading, the paper's unsigned wrap angle,
/// an external load.
#[test]
fn the_proof_applies_only_where_the_chain_is_ordered() {
    let inst = samples::instrument("sample-1").expect("sample");
    let model = inst.model();
    assert!(uniqueness_applies(&Chain::loading(model, Phase::Load)));
    assert!(!uniqueness_applies(&Chain::loading(model, Phase::Unload)));
    let text = samples::SAMPLE_1;
    let unsigned = format!("{text}\n[model]\nbeta = \"unsigned\"\n");
    let with = |t: &str| {
        Instrument::from_toml_str(t, "test.toml", std::path::Path::new("."), "test")
            .expect("config")
    };
    let u = with(&unsigned);
    assert!(!uniqueness_applies(&Chain::loading(u.model(), Phase::Load)));
    let loaded = text.replace(
        "hysteresis = {}",
        "hysteresis = {}\ntip_load = { force_n = 0.05 }",
    );
    assert_ne!(loaded, text);
    let l = with(&loaded);
    assert!(!uniqueness_applies(&Chain::loading(l.model(), Phase::Load)));
}

/// A state moved off its equilibrium by more than the proof's windows is not proven: the
/// proof finds the sign of φ wrong on one side (it checks where the root is, not only
/// that it is alone).
#[test]
fn a_state_moved_off_its_equilibrium_is_not_proven() {
    let inst = samples::instrument("sample-4").expect("sample");
    let model = inst.model();
    let chain = Chain::loading(model, Phase::Load);
    let s = Solver::with_settings(model, full_trace())
        .expect("settings")
        .loading(1.0)
        .expect("solves");
    let p = prove_unique_state(&chain, &s);
    assert!(p.unique, "{p:?}");
    assert!(p.window_rad <= sidenotch_model::internals::SAME_STATE_RAD);
    let open = s
        .notches
        .iter()
        .position(|n| !n.closed)
        .expect("an open notch");
    for d in [1e-5, -1e-5] {
        let mut moved = s.clone();
        moved.notches[open].theta_rad += d;
        assert!(!prove_unique_state(&chain, &moved).unique, "{d}");
    }
    // And at another tip tension.
    let mut pulled = s.clone();
    pulled.f_app1_n *= 1.0 + 1e-4;
    assert!(!prove_unique_state(&chain, &pulled).unique);
}

/// An independent look at the same question: φ_j of every section, with the state's own
/// distal angles, scanned at 2000 angles. Where the proof holds, the scan finds one sign
/// change in every open section and none in a closed one; and the proof holds on nearly
/// every state where the scan finds that (it gives up only where its work bound is spent).
#[test]
fn the_proof_agrees_with_a_scan_of_every_section() {
    let (mut agree, mut scan_only) = (0usize, 0usize);
    for (name, _, f_max) in samples::SAMPLES {
        let inst = samples::instrument(name).expect("sample");
        let model = inst.model();
        let chain = Chain::loading(model, Phase::Load);
        let forces: Vec<f64> = (1..=60).map(|k| f_max * k as f64 / 60.0).collect();
        let states = Solver::new(model).loading_curve(&forces).expect("solves");
        for s in &states {
            let proven = prove_unique_state(&chain, s).unique;
            let theta: Vec<f64> = s.notches.iter().map(|n| n.theta_rad).collect();
            // Eqs. (25)–(27), (35)–(38) from the tip, section by section.
            let (mut m_prev, mut tension) = (s.f_app1_n * model.notches[0].lever_mm, s.f_app1_n);
            let mut alone = true;
            for (j, nm) in model.notches.iter().enumerate() {
                let phi = |t: f64| {
                    let (b, _) = chain.wrap(j, t);
                    let e = (chain.sign_mu() * b).exp();
                    m_prev + tension * e * b * chain.tooth_lever(j) - chain.beam_moment(j, t).0
                };
                let (lo, hi) = (nm.theta_rest, nm.theta_max);
                let mut changes = 0;
                let mut before = phi(lo) > 0.0;
                for k in 1..=2000 {
                    let now = phi(lo + (hi - lo) * k as f64 / 2000.0) > 0.0;
                    changes += usize::from(now != before);
                    before = now;
                }
                alone &= changes == usize::from(!s.notches[j].closed);
                let (b, _) = chain.wrap(j, theta[j]);
                let e = (chain.sign_mu() * b).exp();
                m_prev += tension * e * b * chain.tooth_lever(j);
                tension *= e;
            }
            if proven {
                assert!(
                    alone,
                    "{name} at {} N: proven, but the scan finds another root",
                    s.force_n
                );
                agree += 1;
            } else if alone {
                scan_only += 1;
            }
        }
    }
    assert!(agree >= 100, "{agree}");
    assert!(scan_only * 20 <= agree, "{scan_only} of {agree}");
}
