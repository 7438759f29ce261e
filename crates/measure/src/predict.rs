//! The model at the tensions of a data set: one load history, loading by increasing
//! tension to the peak, then unloading from the peak by decreasing tension.

use sidenotch_model::{Model, Phase, Solver, State};

use crate::data::Measurements;
use crate::error::Result;

/// The model's state at every group of `data` (aligned with `data.groups`); `None` where
/// the sequential solver has no solution.
pub fn predict(model: &Model, data: &Measurements) -> Result<Vec<Option<State>>> {
    let loads: Vec<f64> = data.phase(Phase::Load).map(|g| g.force_n).collect();
    let unloads: Vec<f64> = data.phase(Phase::Unload).map(|g| g.force_n).collect();
    let peak = loads
        .iter()
        .chain(unloads.iter())
        .copied()
        .fold(0.0f64, f64::max);
    let mut series: Vec<(Phase, f64)> = loads.iter().map(|&f| (Phase::Load, f)).collect();
    // Unloading starts from the largest tension: load up to it first if it was not measured.
    let extra_peak = !unloads.is_empty() && loads.last().is_none_or(|&m| m < peak);
    if extra_peak {
        series.push((Phase::Load, peak));
    }
    series.extend(unloads.iter().map(|&f| (Phase::Unload, f)));
    let mut solver = Solver::new(model);
    let points = solver.history_phased(&series)?;
    let mut out = Vec::with_capacity(data.groups.len());
    let mut it = points.into_iter();
    for (k, g) in data.groups.iter().enumerate() {
        let mut p = it.next().expect("one point per group");
        if extra_peak && g.phase == Phase::Unload && k == loads.len() {
            p = it.next().expect("one point per group");
        }
        debug_assert_eq!(p.phase, g.phase);
        out.push(p.state);
    }
    Ok(out)
}
