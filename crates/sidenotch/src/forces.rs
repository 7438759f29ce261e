//! The tensions a simulation runs at when none are given, the rows of a stroke series,
//! and the most states one run may solve and hold.

use sidenotch_model::{LoadPoint, Phase, Result, Solver, StrokePoint};

/// Most notch states (tensions × notches) one run may solve and hold.
pub const MAX_NOTCH_STATES: usize = 2_000_000;

/// 0 → the tension that closes every notch (rounded up to 1, 1.2, 1.5, 2, … × 10^k, with
/// 5 % margin), in 40 steps; a loading path that stops before full closure ends the range
/// where it ends, never at a tension the path does not reach.
pub fn default_forces(solver: &mut Solver) -> Result<Vec<f64>> {
    let path = solver.loading_path()?;
    if !path.is_complete() {
        return Ok(up_to(path.max_tension()));
    }
    let top = (0..path.len()).map(|k| path.tension(k)).fold(0.0, f64::max);
    let nice = nice_ceiling(top * 1.05);
    Ok((0..=40).map(|k| nice * k as f64 / 40.0).collect())
}

/// A stroke series as the rows of a load history (loading, the tension each stroke
/// needs): what the tables of a simulation take.
pub fn stroke_rows(solved: &[StrokePoint]) -> Vec<LoadPoint> {
    solved
        .iter()
        .map(|p| LoadPoint {
            phase: Phase::Load,
            force_n: p.state.force_n,
            state: Some(p.state.clone()),
            note: None,
        })
        .collect()
}

/// 0 → `top` in 40 steps, the last exactly `top` (`top · 40 / 40` can round one unit
/// above it: beyond a path that stops there).
fn up_to(top: f64) -> Vec<f64> {
    (0..=40)
        .map(|k| if k == 40 { top } else { top * k as f64 / 40.0 })
        .collect()
}

/// The smallest of 1, 1.2, 1.5, 2, 2.5, 3, 4, 5, 6, 8 × 10^k at or above x.
fn nice_ceiling(x: f64) -> f64 {
    if x.is_nan() || x <= 0.0 {
        return 1.0;
    }
    let e = 10f64.powf(x.log10().floor());
    for m in [1.0, 1.2, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0] {
        if m * e >= x * (1.0 - 1e-12) {
            return m * e;
        }
    }
    10.0 * e
}

#[cfg(test)]
mod tests {
    use super::*;
    use sidenotch_model::samples;

    #[test]
    fn a_range_to_where_a_path_stops_ends_exactly_there() {
        // 29.688379844458073 · 40 / 40 rounds one unit above it.
        let top = 29.688379844458073_f64;
        let naive = top * 40.0 / 40.0;
        assert!(naive > top, "the example no longer rounds up: {naive}");
        let r = up_to(top);
        assert_eq!(r.len(), 41);
        assert_eq!(r[40], top);
        assert!(r.windows(2).all(|w| w[0] < w[1]));
        assert_eq!(r[20], top * 20.0 / 40.0);
    }

    #[test]
    fn nice_ceilings() {
        for (x, want) in [
            (0.93, 1.0),
            (1.01, 1.2),
            (2.6, 3.0),
            (7.0, 8.0),
            (8.1, 10.0),
            (0.0, 1.0),
        ] {
            assert!(
                (nice_ceiling(x) - want).abs() < 1e-12,
                "{x} → {}",
                nice_ceiling(x)
            );
        }
    }

    #[test]
    fn default_range_closes_every_notch() {
        let inst = samples::instrument("sample-1").expect("sample");
        let mut solver = Solver::new(inst.model());
        let f = default_forces(&mut solver).expect("forces");
        assert_eq!(f.len(), 41);
        let last = solver.loading(*f.last().expect("forces")).expect("state");
        assert_eq!(last.closed_notches().len(), inst.notches().len());
    }
}
