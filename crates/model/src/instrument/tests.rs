use super::*;
use crate::effects::{DepthOffset, Friction, Hysteresis, NotchSet};
use crate::{Solver, samples};

/// The paper's four samples (configs/sample-*.toml): tube OD × ID, μ, and per notch
/// (depth, beam length, tooth height) \[mm\], distal first.
type SampleRow = (&'static str, f64, f64, f64, [(f64, f64, f64); 6]);
const SAMPLES: [SampleRow; 4] = [
    (
        "sample-1",
        2.3,
        1.8,
        0.31,
        [
            (2.14, 1.14, 2.19),
            (2.14, 1.14, 0.77),
            (2.14, 1.17, 0.75),
            (2.15, 1.3, 0.79),
            (2.08, 1.29, 0.77),
            (1.97, 1.32, 0.81),
        ],
    ),
    (
        "sample-2",
        2.3,
        2.0,
        0.42,
        [
            (2.15, 1.11, 1.7),
            (2.15, 1.18, 0.67),
            (2.16, 1.18, 0.69),
            (2.13, 1.28, 0.76),
            (2.13, 1.2, 0.69),
            (2.03, 1.21, 0.76),
        ],
    ),
    (
        "sample-3",
        2.3,
        2.0,
        0.2,
        [
            (1.94, 1.06, 1.87),
            (2.02, 1.07, 0.76),
            (2.05, 1.21, 0.72),
            (2.08, 1.14, 0.74),
            (2.12, 1.23, 0.71),
            (2.14, 1.23, 0.76),
        ],
    ),
    (
        "sample-4",
        2.3,
        2.0,
        0.2,
        [
            (2.25, 1.24, 2.16),
            (2.13, 1.19, 0.74),
            (2.05, 1.24, 0.73),
            (2.01, 1.2, 0.7),
            (1.89, 1.17, 0.78),
            (1.86, 1.12, 0.74),
        ],
    ),
];

fn in_code(row: &SampleRow) -> Result<Instrument> {
    let (name, od, id, mu, notches) = row;
    Instrument::builder(
        Tube::new(*od, *id),
        notches
            .iter()
            .map(|&(g, l, h)| Notch::new(g, l, h))
            .collect(),
        MaterialChoice::niti_annealed(),
    )
    .name(*name)
    .effect(Friction { mu: *mu })
    .effect(Hysteresis {})
    .build()
}

/// Each sample built with the typed API is the instrument of its TOML: the same config
/// written back, and bit for bit the same states loading and unloading.
#[test]
fn each_sample_in_code_solves_as_its_config() {
    for row in &SAMPLES {
        let code = in_code(row).unwrap();
        let toml = samples::instrument(row.0).unwrap();
        assert_eq!(code.to_file(), toml.to_file(), "{}", row.0);
        assert_eq!(code.mu(), row.3);
        let (mut a, mut b) = (Solver::new(code.model()), Solver::new(toml.model()));
        for k in 1..=12 {
            let f = 0.25 * k as f64;
            let (sa, sb) = (a.loading(f).unwrap(), b.loading(f).unwrap());
            assert_eq!(
                sa.theta_deg().to_bits(),
                sb.theta_deg().to_bits(),
                "{} at {f} N",
                row.0
            );
            for (na, nb) in sa.notches.iter().zip(&sb.notches) {
                assert_eq!(na.theta_rad.to_bits(), nb.theta_rad.to_bits());
            }
        }
        let (ua, ub) = (
            a.unloading(3.0, 1.0).unwrap(),
            b.unloading(3.0, 1.0).unwrap(),
        );
        assert_eq!(
            ua.theta_deg().to_bits(),
            ub.theta_deg().to_bits(),
            "{}",
            row.0
        );
    }
}

fn refusal(b: InstrumentBuilder) -> String {
    b.build().unwrap_err().to_string()
}

fn sample_1() -> InstrumentBuilder {
    samples::instrument("sample-1").unwrap().to_builder()
}

/// A value made in code is checked by the same rules as a config, naming the config key
/// that holds it.
#[test]
fn values_made_in_code_are_refused_naming_their_key() {
    let mut b = sample_1().source("code");
    b.effect_mut("friction").unwrap().set_param("mu", -0.3);
    let e = refusal(b);
    assert!(
        e.starts_with("code: effects.friction.mu: -0.3 is outside"),
        "{e}"
    );

    let e = refusal(sample_1().source("code").effect(Friction { mu: 0.1 }));
    assert!(e.starts_with("code: effects.friction: given twice"), "{e}");

    let mut b = sample_1().source("code");
    b.material = MaterialChoice::preset("steel");
    let e = refusal(b);
    assert!(
        e.starts_with("code: material.preset: unknown preset `steel`"),
        "{e}"
    );

    let e = refusal(
        sample_1()
            .source("code")
            .compression(Compression::Ratio(1.4)),
    );
    assert!(
        e.starts_with("code: material.compression_ratio: needs [model] section_law = \"fiber\""),
        "{e}"
    );

    let mut b = sample_1().source("code");
    b.tube.inner_diameter_mm = 2.4;
    let e = refusal(b);
    assert!(
        e.starts_with("code: tube.inner_diameter_mm: 2.4 must be positive and below"),
        "{e}"
    );

    let e = refusal(sample_1().source("code").effect(DepthOffset { dg_mm: 0.2 }));
    assert!(
        e.starts_with("code: effects.depth_offset.dg_mm: moves notch 1"),
        "{e}"
    );

    let e = refusal(sample_1().source("code").effect(NotchSet {
        theta0_deg: vec![1.0; 5],
    }));
    assert!(
        e.starts_with("code: effects.notch_set.theta0_deg: 5 values for 6 notches"),
        "{e}"
    );

    let mut b = sample_1().source("code");
    b.material = MaterialChoice::linear(-1.0);
    b.effects.retain(|e| e.name() != "hysteresis");
    let e = refusal(b);
    assert!(
        e.starts_with("code: material.youngs_modulus_mpa: -1 must be a positive"),
        "{e}"
    );

    let e = refusal(sample_1().source("code").temperature_c(-30.0));
    assert!(
        e.starts_with("code: material.temperature_c: -30 °C moves the plateaus"),
        "{e}"
    );
}

/// An edit goes through the builder and gives a new, checked instrument; the original
/// is unchanged.
#[test]
fn an_edit_builds_a_new_instrument_and_leaves_the_old_one() {
    let inst = samples::instrument("sample-1").unwrap();
    let before = Solver::new(inst.model()).loading(1.0).unwrap().theta_deg();
    let mut b = inst.to_builder();
    for n in &mut b.notches {
        n.beam_length_mm *= 1.1;
    }
    let longer = b.build().unwrap();
    assert_eq!(inst.notches()[0].beam_length_mm, 1.14);
    assert!((longer.notches()[0].beam_length_mm - 1.254).abs() < 1e-12);
    let after = Solver::new(longer.model())
        .loading(1.0)
        .unwrap()
        .theta_deg();
    // Longer beams are less stiff in bending (at the same lever arm): more bend.
    assert!(after > before, "{after} vs {before}");
    assert_eq!(
        Solver::new(inst.model()).loading(1.0).unwrap().theta_deg(),
        before
    );
    let frictionless = inst
        .to_builder()
        .without_effects(|e| e.name() == "friction")
        .build()
        .unwrap();
    assert_eq!(frictionless.mu(), 0.0);
    assert!(frictionless.effect("friction").is_none());
}
