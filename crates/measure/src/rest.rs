//! Rest angles from the data (docs/model.md §10 B3): where a data set has per-notch readings
//! θ_j at zero tension, they pin the per-notch rest angles `notch_set.theta0_deg[j]`
//! instead of leaving them to the fit.

use sidenotch_model::{InstrumentBuilder, Phase};

use crate::data::{Measurements, Quantity};
use crate::params::ParamRef;

/// A parameter set from the data rather than fitted.
#[derive(Debug, Clone, PartialEq)]
pub struct Pinned {
    /// Dotted name, e.g. `notch_set.theta0_deg[2]`.
    pub name: String,
    /// Its value (the mean reading) \[deg\].
    pub value: f64,
    /// Standard error of that mean (trial spread / √trials; None from one trial) \[deg\].
    pub std_error: Option<f64>,
}

/// A mean reading and its standard error.
type Reading = (f64, Option<f64>);

/// Mean reading of θ_j \[deg\] at zero tension in loading, and its standard error, per
/// notch (None where absent).
pub fn zero_tension_angles(data: &Measurements, n: usize) -> Vec<Option<Reading>> {
    let rest = data
        .groups
        .iter()
        .find(|g| g.phase == Phase::Load && g.force_n == 0.0);
    (1..=n)
        .map(|j| {
            let g = rest?;
            let q = Quantity::ThetaJ(j);
            let mean = g.mean(q)?;
            let se = g.std(q).map(|s| s / (g.count(q) as f64).sqrt());
            Some((mean, se))
        })
        .collect()
}

/// Split `params` into those to fit and the rest angles the data pin, setting the pinned
/// ones on `inst`.
pub fn pin(
    inst: &mut InstrumentBuilder,
    data: &Measurements,
    params: &[ParamRef],
) -> (Vec<ParamRef>, Vec<Pinned>) {
    let readings = zero_tension_angles(data, inst.notches.len());
    let mut fitted = Vec::with_capacity(params.len());
    let mut pinned = Vec::new();
    for p in params {
        let reading = match p {
            ParamRef::Effect { effect, param } if *effect == "notch_set" => param
                .strip_prefix("theta0_deg[")
                .and_then(|r| r.strip_suffix(']'))
                .and_then(|j| j.parse::<usize>().ok())
                .and_then(|j| readings.get(j.wrapping_sub(1)).copied().flatten()),
            _ => None,
        };
        match reading {
            Some((v, se)) => {
                p.set(inst, v);
                pinned.push(Pinned {
                    name: p.name(),
                    value: v,
                    std_error: se,
                });
            }
            None => fitted.push(p.clone()),
        }
    }
    (fitted, pinned)
}
