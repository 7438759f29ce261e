//! The lumen envelope under loading: the largest lateral reach of the tube over every
//! state on the loading path from rest to a wire force.
//!
//! The path's stored points and the state at the force are measured (allocation-free,
//! [`sidenotch_model::lateral_range`]); the largest is then refined by Brent's method
//! along the path on either side of it, with exact equilibria (by arclength inside a
//! segment, by force on the last, partial one), so the value does not depend on where the
//! continuation happened to step and is smooth in the design (the search differentiates
//! it). States on branches that force control jumps over (snap-through) are included: the
//! tube passes near them during the jump, so the check is conservative there.

use std::cell::RefCell;

use argmin::core::{CostFunction, Executor};
use argmin::solver::brent::BrentOpt;
use serde::Serialize;
use sidenotch_model::Crossing;
use sidenotch_model::{LateralRange, LoadingProbe, Model, lateral_range};

use crate::problem::EnvelopeCriterion;

/// The envelope from rest to a force.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Envelope {
    /// Largest lateral extent of the outline at any state (max y − min y) \[mm\].
    pub extent_mm: f64,
    /// Largest y of any O2_j/O3_j at any state (the paper's criterion) \[mm\].
    pub o23_mm: f64,
    /// Tension at the state where the measure of the chosen criterion is largest \[N\].
    pub worst_force_n: f64,
    /// Union of the lateral ranges of every state measured.
    pub range: LateralRange,
}

impl Envelope {
    /// The measure of `criterion` \[mm\].
    pub fn measure(&self, criterion: EnvelopeCriterion) -> f64 {
        match criterion {
            EnvelopeCriterion::Outline => self.extent_mm,
            EnvelopeCriterion::Paper => self.o23_mm,
        }
    }
}

fn measure(r: &LateralRange, criterion: EnvelopeCriterion) -> f64 {
    match criterion {
        EnvelopeCriterion::Outline => r.extent_mm(),
        EnvelopeCriterion::Paper => r.max_y_o23_mm,
    }
}

/// A one-dimensional search along the path: inside segment k by arclength, or by force.
#[derive(Clone, Copy, PartialEq)]
enum Along {
    Segment(usize),
    Force,
}

struct Line<'p, 'a, 'm> {
    probe: &'p RefCell<&'p mut LoadingProbe<'a, 'm>>,
    model: &'p Model,
    criterion: EnvelopeCriterion,
    along: Along,
}

impl Line<'_, '_, '_> {
    fn at(&self, s: f64) -> Result<(f64, LateralRange, f64), argmin::core::Error> {
        let mut p = self.probe.borrow_mut();
        let (theta, f) = match self.along {
            Along::Segment(k) => p.on_segment(k, s)?,
            Along::Force => (p.theta_at(s)?, s),
        };
        let r = lateral_range(self.model, &theta);
        Ok((measure(&r, self.criterion), r, f))
    }
}

impl CostFunction for Line<'_, '_, '_> {
    type Param = f64;
    type Output = f64;

    fn cost(&self, s: &f64) -> Result<f64, argmin::core::Error> {
        Ok(-self.at(*s)?.0)
    }
}

/// Largest measure along `along` on `[a, b]`: (measure, range, tension there).
fn refine(
    probe: &mut LoadingProbe<'_, '_>,
    model: &Model,
    criterion: EnvelopeCriterion,
    along: Along,
    a: f64,
    b: f64,
) -> Option<(f64, LateralRange, f64)> {
    if !(b > a) {
        return None;
    }
    let cell = RefCell::new(probe);
    let line = Line {
        probe: &cell,
        model,
        criterion,
        along,
    };
    // Near a maximum the measure is quadratic: a location within 1e-5 of the bracket
    // gives the measure to ~1e-10 relative.
    let solver = BrentOpt::new(a, b).set_tolerance(1e-5, 1e-7 * (b - a));
    let line_ref = Line {
        probe: &cell,
        model,
        criterion,
        along,
    };
    let res = Executor::new(line, solver)
        .configure(|s| s.max_iters(40))
        .run()
        .ok()?;
    let s = res.state().best_param?;
    line_ref.at(s).ok()
}

/// Share of the refinement window's lower end above which the segments' middles are
/// estimated too (a hump between stored points can lift a candidate into the window).
const HUMP_REACH: f64 = 0.95;

/// Most segments searched for a hump between stored points, besides the best point's.
const MAX_HUMPS: usize = 4;

/// The envelope of `model` from rest to tension `end_force_n` on the probe's loading
/// path, `end_theta` being the state at that force. The largest sample is refined when
/// its measure lies in `refine_window` \[mm\] (`(0, ∞)`: always); outside, the value is
/// the largest over the stored points, a lower bound (the exploration uses it away from
/// the lumen diameter, where it only ranks candidates).
pub fn envelope(
    model: &Model,
    probe: &mut LoadingProbe<'_, '_>,
    end_force_n: f64,
    end_theta: &[f64],
    criterion: EnvelopeCriterion,
    refine_window: (f64, f64),
) -> Envelope {
    let path = probe.path();
    let last = match path.first_crossing(end_force_n) {
        Some(Crossing::Point(k)) | Some(Crossing::Segment(k)) => k,
        Some(Crossing::Tail) | None => path.len() - 1,
    };
    let other = match criterion {
        EnvelopeCriterion::Outline => EnvelopeCriterion::Paper,
        EnvelopeCriterion::Paper => EnvelopeCriterion::Outline,
    };
    let end_range = lateral_range(model, end_theta);
    let mut union = end_range;
    let mut worst_other = measure(&end_range, other);
    // (measure, point index or None for the end state, tension)
    let mut best = (measure(&end_range, criterion), None::<usize>, end_force_n);
    for k in 0..=last {
        let r = lateral_range(model, path.theta(k));
        union = union.union(&r);
        worst_other = worst_other.max(measure(&r, other));
        let m = measure(&r, criterion);
        if m > best.0 {
            best = (m, Some(k), path.tension(k));
        }
    }
    // Between two stored points the measure can peak above every stored one (the
    // exploration's long steps store few): the cubic Hermite estimate of the state at each
    // segment's middle names the segments that may, and they are searched as well. The
    // estimates only choose where to search; every value kept is an exact state's.
    let mut humps: Vec<(f64, usize)> = Vec::new();
    if best.0 <= refine_window.1 && best.0 >= HUMP_REACH * refine_window.0 {
        let mut theta = vec![0.0; model.len()];
        for k in 0..last {
            path.interpolated_theta(k, 0.5, &mut theta);
            let m = measure(&lateral_range(model, &theta), criterion);
            if m > best.0 {
                humps.push((m, k));
            }
        }
        humps.sort_by(|a, b| b.0.total_cmp(&a.0));
        humps.truncate(MAX_HUMPS);
    }
    let estimate = humps.first().map_or(best.0, |h| h.0.max(best.0));
    // Refine on either side of the best sample.
    let mut searches: Vec<(Along, f64, f64)> = Vec::with_capacity(2 + humps.len());
    if estimate < refine_window.0 || best.0 > refine_window.1 {
        let (extent, o23) = match criterion {
            EnvelopeCriterion::Outline => (best.0, worst_other),
            EnvelopeCriterion::Paper => (worst_other, best.0),
        };
        return Envelope {
            extent_mm: extent,
            o23_mm: o23,
            worst_force_n: best.2,
            range: union,
        };
    }
    let last_is_segment = last + 1 < path.len();
    let partial = |s: &mut Vec<(Along, f64, f64)>| {
        // From the last stored point to the end state, by force where force control
        // follows the path there.
        if last_is_segment
            && path.tension(last + 1) > path.tension(last)
            && path.tension(last) >= path.max_tension_before(last)
        {
            s.push((Along::Force, path.tension(last), end_force_n));
        }
    };
    match best.1 {
        None => partial(&mut searches),
        Some(k) => {
            if k > 0 {
                searches.push((Along::Segment(k - 1), 0.0, 1.0));
            }
            if k < last {
                searches.push((Along::Segment(k), 0.0, 1.0));
            } else {
                partial(&mut searches);
            }
        }
    }
    for &(_, k) in &humps {
        if !searches.iter().any(|(a, _, _)| *a == Along::Segment(k)) {
            searches.push((Along::Segment(k), 0.0, 1.0));
        }
    }
    for (along, a, b) in searches {
        if let Some((m, r, f)) = refine(probe, model, criterion, along, a, b) {
            union = union.union(&r);
            worst_other = worst_other.max(measure(&r, other));
            if m > best.0 {
                best = (m, best.1, f);
            }
        }
    }
    let (extent, o23) = match criterion {
        EnvelopeCriterion::Outline => (best.0, worst_other),
        EnvelopeCriterion::Paper => (worst_other, best.0),
    };
    Envelope {
        extent_mm: extent,
        o23_mm: o23,
        worst_force_n: best.2,
        range: union,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sidenotch_model::{Instrument, PathSettings, Solver};

    /// A design candidate whose lateral extent, traced with the exploration's long steps,
    /// peaks between two stored points, above the exploration's refinement window while
    /// every stored point lies below it: the segments' estimates bring it into the window,
    /// and the envelope is the largest over the exact states of the path (as a dense
    /// sample of every segment finds it), not the stored points' lower bound.
    #[test]
    fn the_envelope_finds_a_peak_between_stored_points() {
        let inst = Instrument::from_toml_str(
            include_str!("../tests/regressions/envelope-peaks-between-points.toml"),
            "envelope-peaks-between-points.toml",
            std::path::Path::new("."),
            "envelope-peaks-between-points",
        )
        .unwrap();
        let model = inst.model();
        let target = std::f64::consts::PI;
        let d = PathSettings::default();
        let settings = PathSettings {
            tol_moment_rel: 1e-8,
            tol_force_rel: 1e-8,
            max_turn_rad: 0.8,
            step_max: 2.0 * d.step_max,
            step_initial: 2.0 * d.step_initial,
            force_ceiling_n: 7.5,
            angle_ceiling_rad: target,
            ..d
        };
        let mut solver = Solver::with_settings(model, settings).unwrap();
        let reach = solver.force_to_reach(target).unwrap().unwrap().force_n;
        let mut probe = solver.loading_probe().unwrap();
        let end_theta = probe.theta_at(reach).unwrap();
        let outline = EnvelopeCriterion::Outline;
        // The exploration's window for a 12 mm lumen: the stored points alone lie below it.
        let window = (crate::evaluate::EXPLORE_REFINE_SHARE * 12.0, 12.0);
        let env = envelope(model, &mut probe, reach, &end_theta, outline, window);
        let path = probe.path();
        let last = match path.first_crossing(reach) {
            Some(Crossing::Point(k)) | Some(Crossing::Segment(k)) => k,
            _ => path.len() - 1,
        };
        let at = |theta: &[f64]| measure(&lateral_range(model, theta), outline);
        let stored = (0..=last).map(|k| at(path.theta(k))).fold(0.0, f64::max);
        let mut dense = stored;
        for k in 0..last {
            for i in 1..40 {
                let (theta, _) = probe.on_segment(k, i as f64 / 40.0).unwrap();
                dense = dense.max(at(&theta));
            }
        }
        assert!(
            stored < window.0 && dense > window.0,
            "dense {dense} mm, stored {stored} mm"
        );
        assert!(
            env.extent_mm >= dense - 1e-6,
            "{} vs {dense}",
            env.extent_mm
        );
    }
}
