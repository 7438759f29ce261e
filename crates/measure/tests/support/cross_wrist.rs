#![allow(dead_code)] // shared by the test and the example, each using a part

//! The cross-wrist study of issue 10 (docs/model.md, "Calibrate once, predict the next
//! wrist"): three wrists cut from one tube stock (OD 1.62 / ID 1.4 mm, 4–5 notches),
//! simulated with the fiber law (r_c = 1.4), a plateau scale and friction of the stock, and
//! rest angles of their own; calibrate the stock's parameters on one wrist with the paper's
//! law and with the fiber law, and predict the other two with each calibration (their rest
//! angles set from their own zero-tension readings).

use sidenotch_measure::{FitSettings, Measurements, ParamRef, SynthSettings, compare, fit, synth};
use sidenotch_model::{Instrument, Solver};

/// The stock: preset scaled by 1.1, μ = 0.2, r_c = 1.4, hysteresis.
const STOCK: &str =
    "[material]\nkind = \"superelastic\"\npreset = \"niti-annealed\"\nplateau_scale = 1.1\n";

/// A wrist: name, notches as (depth, opening, tooth) \[mm\], rest angles \[deg\].
pub type Wrist = (&'static str, &'static [(f64, f64, f64)], &'static [f64]);

/// The three wrists of the stock.
pub const WRISTS: [Wrist; 3] = [
    (
        "wrist-A",
        &[
            (1.40, 0.9, 1.6),
            (1.40, 0.9, 0.8),
            (1.40, 0.9, 0.8),
            (1.40, 0.9, 0.8),
            (1.40, 0.9, 0.8),
        ],
        &[1.1, 2.4, 3.1, 1.8, 2.2],
    ),
    (
        "wrist-B",
        &[
            (1.46, 1.0, 1.8),
            (1.43, 1.0, 0.9),
            (1.39, 1.0, 0.9),
            (1.35, 1.0, 0.9),
        ],
        &[2.6, 1.3, 2.0, 2.9],
    ),
    (
        "wrist-C",
        &[
            (1.36, 0.8, 1.4),
            (1.36, 0.8, 0.7),
            (1.36, 0.8, 0.7),
            (1.33, 0.8, 0.7),
            (1.33, 0.8, 0.7),
        ],
        &[1.6, 3.0, 1.2, 2.5, 1.9],
    ),
];

/// The config of a wrist: `law` "paper" or "fiber" (with `r_c`), `rest` angles or none.
pub fn config(
    notches: &[(f64, f64, f64)],
    law: &str,
    r_c: f64,
    mu: f64,
    rest: Option<&[f64]>,
) -> String {
    let mut s = String::from("[tube]\nouter_diameter_mm = 1.62\ninner_diameter_mm = 1.4\n");
    for (g, l, h) in notches {
        s += &format!("[[notches]]\ndepth_mm = {g}\nbeam_length_mm = {l}\ntooth_height_mm = {h}\n");
    }
    s += STOCK;
    if law == "fiber" {
        s += &format!("compression_ratio = {r_c}\n[model]\nsection_law = \"fiber\"\n");
    }
    s += &format!("[effects]\nfriction = {{ mu = {mu} }}\nhysteresis = {{}}\n");
    if let Some(r) = rest {
        let v: Vec<String> = r.iter().map(|a| a.to_string()).collect();
        s += &format!("notch_set = {{ theta0_deg = [{}] }}\n", v.join(", "));
    }
    s
}

pub fn instrument(text: &str, name: &str) -> Instrument {
    Instrument::from_toml_str(text, name, std::path::Path::new("."), name).expect("valid config")
}

/// The synthetic bench data of a wrist: loading to the tension that bends the truth to
/// 75 % of its closure angle Θ_max, and back, 21 tensions, 5 trials, 0.03 mm / 0.3° noise,
/// per-notch angles too.
pub fn bench_data(truth: &Instrument, seed: u64) -> Measurements {
    let model = truth.model();
    let reach = Solver::new(model)
        .force_to_reach(0.75 * model.theta_max_total())
        .expect("solves")
        .expect("reaches 75 % of Θ_max");
    let fmax = reach.force_n;
    synth(
        truth,
        &SynthSettings {
            forces: (0..=20).map(|k| fmax * k as f64 / 20.0).collect(),
            unload: true,
            trials: 5,
            noise_mm: 0.03,
            noise_deg: 0.3,
            seed,
            per_notch: true,
            ..Default::default()
        },
    )
    .expect("synthesizes")
}

/// One calibration: the fitted shared values and the prediction errors.
pub struct Calibration {
    /// Section law.
    pub law: &'static str,
    /// Fitted (name, value, standard error).
    pub shared: Vec<(String, f64, Option<f64>)>,
    /// Per wrist: (name, angle RMSE %, position RMSE mm), the calibration wrist first.
    pub errors: Vec<(String, f64, f64)>,
}

/// Calibrate on wrist `on` with `law` and predict every wrist.
pub fn calibrate(law: &'static str, on: usize, data: &[Measurements]) -> Calibration {
    let (name, notches, _) = WRISTS[on];
    let start = instrument(
        &config(notches, law, 1.0, 0.3, Some(&vec![0.0; notches.len()])),
        name,
    );
    let mut names = vec![
        "friction.mu",
        "material.plateau_scale",
        "notch_set.theta0_deg",
    ];
    if law == "fiber" {
        names.push("material.compression_ratio");
    }
    let params: Vec<ParamRef> = names
        .iter()
        .flat_map(|n| ParamRef::parse_list(&start, n).expect("known parameter"))
        .collect();
    let noise = sidenotch_measure::noise::estimate(&data[on]);
    let r = fit(&start, &data[on], &noise, &params, FitSettings::default()).expect("fits");
    let shared: Vec<(String, f64, Option<f64>)> = r
        .params
        .iter()
        .filter(|p| !p.pinned)
        .map(|p| (p.name.clone(), p.value, p.std_error))
        .collect();
    let get = |n: &str| shared.iter().find(|s| s.0 == n).map(|s| s.1);
    let mu = get("friction.mu").expect("fitted");
    let scale = get("material.plateau_scale").expect("fitted");
    let r_c = get("material.compression_ratio").unwrap_or(1.0);
    let errors = WRISTS
        .iter()
        .zip(data)
        .map(|((name, notches, _), d)| {
            // The rest angles come from this wrist's own zero-tension readings.
            let rest: Vec<f64> = sidenotch_measure::rest::zero_tension_angles(d, notches.len())
                .iter()
                .map(|r| r.expect("zero-tension reading").0)
                .collect();
            let text = config(notches, law, r_c, mu, Some(&rest))
                .replace("plateau_scale = 1.1", &format!("plateau_scale = {scale}"));
            let c = compare(&instrument(&text, name), d).expect("compares");
            (
                name.to_string(),
                c.metrics.all.angle_rmse_pct.unwrap_or(f64::NAN),
                c.metrics.all.position_rmse_mm.unwrap_or(f64::NAN),
            )
        })
        .collect();
    Calibration {
        law,
        shared,
        errors,
    }
}

/// The three wrists' bench data (seeded).
pub fn all_data() -> Vec<Measurements> {
    WRISTS
        .iter()
        .enumerate()
        .map(|(k, (name, notches, rest))| {
            bench_data(
                &instrument(&config(notches, "fiber", 1.4, 0.2, Some(rest)), name),
                101 + k as u64,
            )
        })
        .collect()
}
