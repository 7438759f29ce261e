//! `notch_set = { theta0_deg = [θ0_1, …, θ0_n] }`: per-notch rest angles (docs/model.md §10 B3).
//! Beam j rests at θ0_j with zero strain (`κ0,j = θ0_j / L_j`), as `initial_set` does with
//! one value for every notch; the values are given distal first, one per notch, each in
//! [−10°, 10°]. `fit` and `diagnose` treat them as n parameters `theta0_deg[j]`, pinned to
//! the data's zero-tension readings of θ_j where there are some.

use std::borrow::Cow;

use super::{Effect, EffectEntry, Param, number};
use crate::error::{ModelError, Result};
use crate::model::ModelSpec;

/// Stress-free rest angle of each beam.
#[derive(Debug, Clone, PartialEq)]
pub struct NotchSet {
    /// Rest angle of every notch, distal first \[deg\].
    pub theta0_deg: Vec<f64>,
}

/// Allowed range of each rest angle \[deg\].
pub const RANGE_DEG: (f64, f64) = (-10.0, 10.0);
/// Range searched when fitted \[deg\].
pub const FIT_RANGE_DEG: (f64, f64) = (-4.0, 6.0);
/// Typical rest angles without zero-tension readings \[deg\] (a shape-set or a bent
/// stock; with readings, the readings decide): docs/effects.md.
pub const TYPICAL_DEG: (f64, f64) = (-2.0, 3.0);

pub(crate) const ENTRY: EffectEntry = EffectEntry {
    name: "notch_set",
    summary: "each beam j rests bent by its own theta0_deg[j] (per-notch stress-free angles, distal first)",
    signature: "the tube is bent at zero tension, by different amounts at different notches, and each notch's curve is offset by its own angle",
    make: &|n| {
        Box::new(NotchSet {
            theta0_deg: vec![0.0; n],
        })
    },
    needs: super::Needs::Nothing,
};

/// `theta0_deg[j]` → j (1-based).
fn index(name: &str) -> Option<usize> {
    let rest = name.strip_prefix("theta0_deg[")?.strip_suffix(']')?;
    rest.parse().ok().filter(|&j| j >= 1)
}

impl Effect for NotchSet {
    fn name(&self) -> &'static str {
        ENTRY.name
    }

    fn params(&self) -> Vec<Param> {
        self.theta0_deg
            .iter()
            .enumerate()
            .map(|(j, &v)| Param {
                name: Cow::Owned(format!("theta0_deg[{}]", j + 1)),
                value: v,
                min: RANGE_DEG.0,
                max: RANGE_DEG.1,
                fit_range: FIT_RANGE_DEG,
                typical: TYPICAL_DEG,
                doc: "stress-free bend of beam j, degrees",
            })
            .collect()
    }

    fn set_param(&mut self, name: &str, value: f64) -> bool {
        match index(name).and_then(|j| self.theta0_deg.get_mut(j - 1)) {
            Some(v) => {
                *v = value;
                true
            }
            None => false,
        }
    }

    fn apply(&self, spec: &mut ModelSpec) -> Result<()> {
        if self.theta0_deg.len() != spec.notches.len() {
            return Err(ModelError::config(
                &spec.source,
                "effects.notch_set.theta0_deg",
                format!(
                    "{} values for {} notches: give one rest angle per notch, distal first",
                    self.theta0_deg.len(),
                    spec.notches.len()
                ),
            ));
        }
        spec.rest_keys.push("effects.notch_set.theta0_deg");
        for (n, t) in spec.notches.iter_mut().zip(&self.theta0_deg) {
            n.kappa0_per_mm += t.to_radians() / n.beam_length_mm;
        }
        Ok(())
    }

    fn box_clone(&self) -> Box<dyn Effect> {
        Box::new(self.clone())
    }

    fn read_table(&mut self, file: &str, field: &str, table: &toml::Table) -> Result<()> {
        let key = format!("{field}.theta0_deg");
        for k in table.keys() {
            if k != "theta0_deg" {
                return Err(ModelError::config(
                    file,
                    format!("{field}.{k}"),
                    "unknown parameter; expected theta0_deg",
                ));
            }
        }
        let v = table.get("theta0_deg").ok_or_else(|| {
            ModelError::config(
                file,
                &key,
                "missing (one rest angle per notch in degrees, distal first)",
            )
        })?;
        let list = v.as_array().ok_or_else(|| {
            ModelError::config(
                file,
                &key,
                format!(
                    "must be a list of {} angles in degrees, distal first, e.g. [1.5, 2.0, …]",
                    self.theta0_deg.len()
                ),
            )
        })?;
        // One angle per notch and each in range: checked with the instrument (`apply`,
        // `InstrumentBuilder::build`).
        self.theta0_deg = list
            .iter()
            .enumerate()
            .map(|(j, item)| number(file, &format!("{key}[{}]", j + 1), item))
            .collect::<Result<_>>()?;
        Ok(())
    }

    fn to_table(&self) -> toml::Table {
        let mut t = toml::Table::new();
        t.insert(
            "theta0_deg".into(),
            toml::Value::Array(self.theta0_deg.iter().map(|&v| toml::Value::Float(v)).collect()),
        );
        t
    }
}

#[cfg(test)]
mod tests {
    use crate::effects::from_toml;

    fn table(text: &str) -> toml::Value {
        toml::from_str::<toml::Table>(text).unwrap()["x"].clone()
    }

    #[test]
    fn reads_one_angle_per_notch_and_names_the_key() {
        let e = from_toml("c.toml", "notch_set", &table("x = { theta0_deg = [1.1, 3.1, 2] }"), 3).unwrap();
        assert_eq!(e.params().len(), 3);
        assert_eq!(e.params()[2].value, 2.0);
        assert_eq!(e.params()[1].name, "theta0_deg[2]");
        let refusal = |text: &str| {
            crate::effects::tests::refusal_with(from_toml("c.toml", "notch_set", &table(text), 3).unwrap(), 3)
        };
        let bad = refusal("x = { theta0_deg = [1.1, 3.1] }");
        assert!(bad.starts_with("c.toml: effects.notch_set.theta0_deg: 2 values for 3 notches"), "{bad}");
        let bad = refusal("x = { theta0_deg = [1, 12, 0] }");
        assert!(bad.contains("effects.notch_set.theta0_deg[2]: 12 is outside"), "{bad}");
        let bad = from_toml("c.toml", "notch_set", &table("x = { theta0_deg = 2 }"), 3)
            .unwrap_err()
            .to_string();
        assert!(bad.contains("must be a list of 3 angles"), "{bad}");
        let mut e = e;
        assert!(e.set_param("theta0_deg[3]", -1.0));
        assert!(!e.set_param("theta0_deg[4]", -1.0));
        assert!(!e.set_param("theta0_deg[0]", -1.0));
        let back = from_toml("c.toml", "notch_set", &toml::Value::Table(e.to_table()), 3).unwrap();
        assert_eq!(back.params(), e.params());
    }
}
