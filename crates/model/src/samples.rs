//! The paper's four samples (Table 2), embedded so that every command has defaults.
//! The same files are `configs/sample-{1,2,3,4}.toml`.

/// Sample 1: OD 2.3 / ID 1.8, six equal notches, μ = 0.31, measured 0–2 N.
pub const SAMPLE_1: &str = include_str!("../../../configs/sample-1.toml");
/// Sample 2: OD 2.3 / ID 2.0, equal notches, μ = 0.42, measured 0–1.2 N and back.
pub const SAMPLE_2: &str = include_str!("../../../configs/sample-2.toml");
/// Sample 3: OD 2.3 / ID 2.0, increasing-size notches, μ = 0.2, measured 0–4 N.
pub const SAMPLE_3: &str = include_str!("../../../configs/sample-3.toml");
/// Sample 4: OD 2.3 / ID 2.0, decreasing-size notches (tip-first), μ = 0.2, measured 0–4 N.
pub const SAMPLE_4: &str = include_str!("../../../configs/sample-4.toml");

/// `(name, config text, largest measured tension [N])` of every sample.
pub const SAMPLES: [(&str, &str, f64); 4] = [
    ("sample-1", SAMPLE_1, 2.0),
    ("sample-2", SAMPLE_2, 1.2),
    ("sample-3", SAMPLE_3, 4.0),
    ("sample-4", SAMPLE_4, 4.0),
];

/// A sample as a validated instrument (`name` as in [`SAMPLES`]).
pub fn instrument(name: &str) -> Option<crate::Instrument> {
    SAMPLES.iter().find(|s| s.0 == name).map(|(n, text, _)| {
        crate::Instrument::from_toml_str(text, &format!("{n}.toml"), std::path::Path::new("."), n)
            .expect("embedded samples are valid")
    })
}
