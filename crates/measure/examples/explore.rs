//! Diagnose synthetic data with one hidden effect, for every effect of the library.
use sidenotch_measure::{DiagnoseSettings, SynthSettings, compare, diagnose, synth};
use sidenotch_model::{Instrument, samples};
use std::path::Path;
use std::time::Instant;

fn main() {
    let which = std::env::args().nth(1).unwrap_or_else(|| "sample-2".into());
    let (base_text, fmax) = match which.as_str() {
        "tip" => (
            std::fs::read_to_string("configs/examples/tip-first.toml").unwrap(),
            2.0,
        ),
        s => (
            samples::SAMPLES
                .iter()
                .find(|x| x.0 == s)
                .unwrap()
                .1
                .to_string(),
            samples::SAMPLES.iter().find(|x| x.0 == s).unwrap().2,
        ),
    };
    let hidden: Vec<(&str, &str)> = vec![
        ("none", ""),
        ("friction", "friction = { mu = 0.3 }"),
        ("hysteresis", "hysteresis = {}"),
        ("depth_offset", "depth_offset = { dg_mm = 0.03 }"),
        ("initial_set", "initial_set = { theta0_deg = 2.0 }"),
        ("insert_stiffness", "insert_stiffness = { ei_nmm2 = 20.0 }"),
        ("wire_offset", "wire_offset = { dw_mm = 0.3 }"),
        ("tip_load", "tip_load = { force_n = 0.1 }"),
    ];
    // Base: friction 0.3 + hysteresis unless hidden.
    let strip = |t: &str| {
        let mut out = String::new();
        for l in t.lines() {
            if l.starts_with("friction") || l.starts_with("hysteresis") {
                continue;
            }
            out += l;
            out.push('\n');
        }
        out
    };
    for (name, line) in hidden {
        let mut base_effects = vec!["friction = { mu = 0.3 }", "hysteresis = {}"];
        let mut truth_effects = base_effects.clone();
        if name == "friction" || name == "hysteresis" {
            base_effects.retain(|l| !l.starts_with(name));
        } else if !line.is_empty() {
            truth_effects.push(line);
        }
        let mk = |eff: &[&str]| {
            let t = strip(&base_text) + &eff.join("\n") + "\n";
            Instrument::from_toml_str(&t, "x.toml", Path::new("configs/examples"), "x").unwrap()
        };
        let truth = mk(&truth_effects);
        let base = mk(&base_effects);
        let forces: Vec<f64> = (0..=20).map(|k| fmax * k as f64 / 20.0).collect();
        let data = synth(
            &truth,
            &SynthSettings {
                forces,
                unload: true,
                trials: 5,
                noise_mm: 0.06,
                noise_deg: 1.5,
                seed: 42,
                per_notch: false,
            },
        )
        .unwrap();
        let floor = compare(&truth, &data).unwrap();
        let t = Instant::now();
        let d = diagnose(&base, &data, &DiagnoseSettings::default()).unwrap();
        let el = t.elapsed().as_secs_f64();
        println!(
            "== hidden {name}: truth pos RMSE {:.4} mm ang {:.2}; base {:.4} mm; {:.2}s, {} evals",
            floor.metrics.all.position_rmse_mm.unwrap(),
            floor.metrics.all.angle_rmse_deg.unwrap(),
            d.baseline.metrics.all.position_rmse_mm.unwrap(),
            el,
            d.evaluations
        );
        for c in &d.candidates {
            println!(
                "   {:18} dBIC {:10.1} pos {:.4} {:?} {}",
                c.effect,
                c.delta_bic,
                c.metrics.all.position_rmse_mm.unwrap(),
                c.params,
                if c.at_bound.is_empty() {
                    ""
                } else {
                    "AT BOUND"
                }
            );
        }
        println!("   verdict: {}", d.verdict);
    }
}
