//! Parameter sweeps: vary one or more parameters of an instrument config over a grid and
//! record, at every point, what the forward model says about the bending pattern: the
//! order in which the notches close, the force to reach a target angle, the equivalent
//! bending radius there, the peak strain, the lateral extent.
//!
//! Parameters are named as in the fit (`friction.mu`, `material.plateau_scale`, every
//! effect parameter), plus the geometry:
//! - `notch.depth_gradient` \[mm\]: the depth difference tip − base, added symmetrically,
//!   `g_j += G ((n + 1)/2 − j)/(n − 1)`; positive cuts the tip deeper (the tip-first recipe);
//! - `notch.opening_gradient`, `notch.tooth_gradient` \[mm\]: the same for L_j and h_j;
//! - `notches.depth_mm`, `notches.beam_length_mm`, `notches.tooth_height_mm`: every notch;
//! - `notches[j].depth_mm` (…): notch j alone (1 = the tip);
//! - `tube.outer_diameter_mm`, `tube.inner_diameter_mm`.

use rayon::prelude::*;
use serde::Serialize;
use sidenotch_model::ParamRef;
use sidenotch_model::{Instrument, InstrumentBuilder, Outline, PointKind, Solver};

use crate::error::{DesignError, Result};
use crate::observer::Observer;

/// A notch dimension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NotchDim {
    /// g_j.
    Depth,
    /// L_j.
    Opening,
    /// h_j.
    Tooth,
}

impl NotchDim {
    fn get(&self, t: &sidenotch_model::Notch) -> f64 {
        match self {
            NotchDim::Depth => t.depth_mm,
            NotchDim::Opening => t.beam_length_mm,
            NotchDim::Tooth => t.tooth_height_mm,
        }
    }

    fn slot<'a>(&self, t: &'a mut sidenotch_model::Notch) -> &'a mut f64 {
        match self {
            NotchDim::Depth => &mut t.depth_mm,
            NotchDim::Opening => &mut t.beam_length_mm,
            NotchDim::Tooth => &mut t.tooth_height_mm,
        }
    }

    fn key(&self) -> &'static str {
        match self {
            NotchDim::Depth => "depth_mm",
            NotchDim::Opening => "beam_length_mm",
            NotchDim::Tooth => "tooth_height_mm",
        }
    }
}

/// A parameter a sweep can vary.
#[derive(Debug, Clone, PartialEq)]
pub enum SweepParam {
    /// Tip − base difference of a notch dimension, added symmetrically about the middle.
    Gradient(NotchDim),
    /// Every notch's dimension set to the value.
    AllNotches(NotchDim),
    /// One notch's dimension (0-based index).
    Notch(usize, NotchDim),
    /// Tube outer diameter.
    OuterDiameter,
    /// Tube inner diameter.
    InnerDiameter,
    /// A parameter of an effect or of the material.
    Config(ParamRef),
}

impl SweepParam {
    /// Resolve a name against the instrument (the error lists what exists).
    pub fn parse(inst: &Instrument, name: &str) -> Result<SweepParam> {
        let bad = |m: String| DesignError::input(format!("--vary {name}"), m);
        let dim = |key: &str| match key {
            "depth_mm" => Some(NotchDim::Depth),
            "beam_length_mm" => Some(NotchDim::Opening),
            "tooth_height_mm" => Some(NotchDim::Tooth),
            _ => None,
        };
        match name {
            "notch.depth_gradient" => return Ok(SweepParam::Gradient(NotchDim::Depth)),
            "notch.opening_gradient" => return Ok(SweepParam::Gradient(NotchDim::Opening)),
            "notch.tooth_gradient" => return Ok(SweepParam::Gradient(NotchDim::Tooth)),
            "tube.outer_diameter_mm" => return Ok(SweepParam::OuterDiameter),
            "tube.inner_diameter_mm" => return Ok(SweepParam::InnerDiameter),
            _ => {}
        }
        if let Some(key) = name.strip_prefix("notches.") {
            return dim(key).map(SweepParam::AllNotches).ok_or_else(|| {
                bad("notch keys are depth_mm, beam_length_mm, tooth_height_mm".into())
            });
        }
        if let Some(rest) = name.strip_prefix("notches[") {
            let (idx, key) = rest
                .split_once("].")
                .ok_or_else(|| bad("write notches[J].depth_mm (J = 1 is the tip)".into()))?;
            let j: usize = idx
                .trim()
                .parse()
                .map_err(|_| bad(format!("`{idx}` is not a notch number")))?;
            if j == 0 || j > inst.notches().len() {
                return Err(bad(format!(
                    "notch {j} does not exist: the config has notches 1..{}",
                    inst.notches().len()
                )));
            }
            let d = dim(key).ok_or_else(|| {
                bad("notch keys are depth_mm, beam_length_mm, tooth_height_mm".into())
            })?;
            return Ok(SweepParam::Notch(j - 1, d));
        }
        ParamRef::parse(inst, name)
            .map(SweepParam::Config)
            .map_err(|e| bad(format!("{e}; geometry: notch.depth_gradient, notch.opening_gradient, notch.tooth_gradient, notches.<key>, notches[J].<key>, tube.outer_diameter_mm, tube.inner_diameter_mm")))
    }

    /// The parts of an instrument with this parameter at `value` (checked when the
    /// point's instrument is built).
    pub fn apply(&self, inst: &mut InstrumentBuilder, value: f64) {
        let n = inst.notches.len();
        match self {
            SweepParam::Gradient(d) => {
                for (j, t) in inst.notches.iter_mut().enumerate() {
                    let w = if n > 1 {
                        ((n as f64 + 1.0) / 2.0 - (j as f64 + 1.0)) / (n as f64 - 1.0)
                    } else {
                        0.0
                    };
                    *d.slot(t) += value * w;
                }
            }
            SweepParam::AllNotches(d) => {
                for t in inst.notches.iter_mut() {
                    *d.slot(t) = value;
                }
            }
            SweepParam::Notch(j, d) => *d.slot(&mut inst.notches[*j]) = value,
            SweepParam::OuterDiameter => inst.tube.outer_diameter_mm = value,
            SweepParam::InnerDiameter => inst.tube.inner_diameter_mm = value,
            SweepParam::Config(p) => p.set(inst, value),
        }
    }

    /// The value in the base instrument (0 for a gradient).
    pub fn base_value(&self, inst: &Instrument) -> f64 {
        match self {
            SweepParam::Gradient(_) => 0.0,
            SweepParam::AllNotches(d) => inst.notches().first().map_or(0.0, |t| d.get(t)),
            SweepParam::Notch(j, d) => d.get(&inst.notches()[*j]),
            SweepParam::OuterDiameter => inst.outer_diameter_mm(),
            SweepParam::InnerDiameter => inst.inner_diameter_mm(),
            SweepParam::Config(p) => p.get(inst),
        }
    }

    /// The name as written.
    pub fn name(&self) -> String {
        match self {
            SweepParam::Gradient(NotchDim::Depth) => "notch.depth_gradient".into(),
            SweepParam::Gradient(NotchDim::Opening) => "notch.opening_gradient".into(),
            SweepParam::Gradient(NotchDim::Tooth) => "notch.tooth_gradient".into(),
            SweepParam::AllNotches(d) => format!("notches.{}", d.key()),
            SweepParam::Notch(j, d) => format!("notches[{}].{}", j + 1, d.key()),
            SweepParam::OuterDiameter => "tube.outer_diameter_mm".into(),
            SweepParam::InnerDiameter => "tube.inner_diameter_mm".into(),
            SweepParam::Config(p) => p.name(),
        }
    }
}

/// One axis of a sweep: a parameter and its values.
#[derive(Debug, Clone)]
pub struct Axis {
    /// The parameter.
    pub param: SweepParam,
    /// Its values, in order.
    pub values: Vec<f64>,
}

/// What the forward model says at one point of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepPoint {
    /// Parameter values (axis order).
    pub values: Vec<f64>,
    /// Why the point could not be solved (invalid geometry, no convergence), if so.
    pub error: Option<String>,
    /// Θ_max (Eq. 44) \[deg\].
    pub theta_max_deg: f64,
    /// Loading force reaching the target angle \[N\] (absent: not reached).
    pub force_to_target_n: Option<f64>,
    /// Notches (1-based) in the order they close under loading.
    pub closing_order: Vec<usize>,
    /// Quasi-static force at which each notch closes \[N\] (∞: not before full closure
    /// of the traced path).
    pub closing_force_n: Vec<f64>,
    /// The notches close in order from the tip.
    pub tip_first: bool,
    /// Equivalent bending radius at the target: bending length / Θ \[mm\].
    pub bending_radius_mm: Option<f64>,
    /// Largest outer-fibre strain at the target.
    pub peak_strain: Option<f64>,
    /// Strain at closure, largest over the notches.
    pub closure_strain_max: f64,
    /// Lateral extent of the outline at the target \[mm\].
    pub extent_at_target_mm: Option<f64>,
    /// Snap-throughs under force control before the target.
    pub snap_throughs: usize,
}

fn solve_point(
    inst: InstrumentBuilder,
    target_rad: f64,
) -> std::result::Result<SweepPoint, String> {
    let inst = inst.build().map_err(|e| e.to_string())?;
    let model = inst.model();
    let mut solver = Solver::new(model);
    let n = model.len();
    let path = solver.loading_path().map_err(|e| e.to_string())?;
    let mut closing_force_n = vec![f64::INFINITY; n];
    for k in 0..path.len() {
        if let PointKind::Closure(j) = path.kind(k)
            && closing_force_n[j].is_infinite()
        {
            closing_force_n[j] = path.tension(k).max(path.max_tension_before(k));
        }
    }
    let mut order: Vec<usize> = (0..n).filter(|&j| closing_force_n[j].is_finite()).collect();
    order.sort_by(|&a, &b| {
        closing_force_n[a]
            .total_cmp(&closing_force_n[b])
            .then(a.cmp(&b))
    });
    let closing_order: Vec<usize> = order.iter().map(|j| j + 1).collect();
    let tip_first = closing_order == (1..=n).collect::<Vec<_>>()
        && closing_force_n.windows(2).all(|w| w[0] < w[1]);
    let reach = solver
        .force_to_reach(target_rad)
        .map_err(|e| e.to_string())?;
    let snaps = solver.snap_throughs().map_err(|e| e.to_string())?;
    let length = model.backbone_height_mm();
    let (force, radius, strain, extent, n_snaps) = match reach {
        Some(r) => {
            let f = if r.snap {
                r.force_n * (1.0 + 1e-9)
            } else {
                r.force_n
            };
            let s = solver.loading(f).map_err(|e| e.to_string())?;
            let strain = s.notches.iter().map(|x| x.strain).fold(0.0, f64::max);
            let extent = Outline::of(model, &s).lateral_extent_mm();
            let n_snaps = snaps.iter().filter(|x| x.force_n <= r.force_n).count();
            (
                Some(r.force_n),
                Some(length / s.theta_rad.max(1e-12)),
                Some(strain),
                Some(extent),
                n_snaps,
            )
        }
        None => (None, None, None, None, snaps.len()),
    };
    Ok(SweepPoint {
        values: Vec::new(),
        error: None,
        theta_max_deg: model.theta_max_total().to_degrees(),
        force_to_target_n: force,
        closing_order,
        closing_force_n,
        tip_first,
        bending_radius_mm: radius,
        peak_strain: strain,
        closure_strain_max: model
            .notches
            .iter()
            .map(|nm| nm.peak_strain(nm.theta_max))
            .fold(0.0, f64::max),
        extent_at_target_mm: extent,
        snap_throughs: n_snaps,
    })
}

/// Most points a sweep may have.
pub const MAX_POINTS: usize = 1_000_000;

/// Most points × notches a sweep may solve (each point is a load curve whose cost grows
/// with the notches; 6 000 000 is about two minutes on two cores).
pub const MAX_NOTCH_POINTS: usize = 6_000_000;

/// Every point of the grid of `axes` (the last axis varies fastest), solved in parallel.
pub fn sweep(
    base: &Instrument,
    axes: &[Axis],
    target_rad: f64,
    observer: &dyn Observer,
) -> Result<Vec<SweepPoint>> {
    if axes.is_empty() {
        return Err(DesignError::input(
            "--vary",
            "give at least one parameter to vary",
        ));
    }
    let total = axes
        .iter()
        .try_fold(1usize, |acc, a| acc.checked_mul(a.values.len()))
        .filter(|&t| t <= MAX_POINTS)
        .ok_or_else(|| {
            DesignError::input(
                "--vary",
                format!("the grid has more than {MAX_POINTS} points; use coarser steps"),
            )
        })?;
    let notches = base.notches().len().max(1);
    if total.saturating_mul(notches) > MAX_NOTCH_POINTS {
        return Err(DesignError::input(
            "--vary",
            format!(
                "{total} points × {notches} notches = {} load-curve notches, at most {MAX_NOTCH_POINTS}; use coarser steps",
                total * notches
            ),
        ));
    }
    if !(target_rad.is_finite() && target_rad > 0.0) {
        return Err(DesignError::input(
            "--target",
            format!("{}° must be a positive angle", target_rad.to_degrees()),
        ));
    }
    observer.stage("sweep", total as u64);
    let points = (0..total)
        .into_par_iter()
        .map(|i| {
            let mut values = vec![0.0; axes.len()];
            let mut rest = i;
            for (k, a) in axes.iter().enumerate().rev() {
                values[k] = a.values[rest % a.values.len()];
                rest /= a.values.len();
            }
            let mut inst = base.to_builder();
            for (a, &v) in axes.iter().zip(&values) {
                a.param.apply(&mut inst, v);
            }
            let p = match solve_point(inst, target_rad) {
                Ok(mut p) => {
                    p.values = values;
                    p
                }
                Err(e) => SweepPoint {
                    values,
                    error: Some(e),
                    theta_max_deg: f64::NAN,
                    force_to_target_n: None,
                    closing_order: Vec::new(),
                    closing_force_n: Vec::new(),
                    tip_first: false,
                    bending_radius_mm: None,
                    peak_strain: None,
                    closure_strain_max: f64::NAN,
                    extent_at_target_mm: None,
                    snap_throughs: 0,
                },
            };
            observer.advance(1);
            p
        })
        .collect();
    observer.finish_stage();
    Ok(points)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::observer::Silent;

    fn sample(name: &str) -> Instrument {
        sidenotch_model::samples::instrument(name).unwrap()
    }

    #[test]
    fn depth_gradient_cuts_the_tip_deeper_and_keeps_the_mean() {
        let base = sample("sample-4");
        let p = SweepParam::parse(&base, "notch.depth_gradient").unwrap();
        let mut inst = base.to_builder();
        p.apply(&mut inst, 0.1);
        let n = inst.notches.len();
        let d: Vec<f64> = (0..n)
            .map(|j| inst.notches[j].depth_mm - base.notches()[j].depth_mm)
            .collect();
        assert!((d[0] - 0.05).abs() < 1e-12 && (d[n - 1] + 0.05).abs() < 1e-12);
        assert!(d.iter().sum::<f64>().abs() < 1e-12);
        assert!((d[0] - d[n - 1] - 0.1).abs() < 1e-12);
    }

    #[test]
    fn names_resolve_and_bad_names_say_what_exists() {
        let base = sample("sample-1");
        for name in [
            "notch.depth_gradient",
            "notches.depth_mm",
            "notches[2].tooth_height_mm",
            "tube.outer_diameter_mm",
            "friction.mu",
            "material.plateau_scale",
        ] {
            let p = SweepParam::parse(&base, name).unwrap();
            assert_eq!(p.name(), name);
        }
        let e = SweepParam::parse(&base, "notches[9].depth_mm")
            .unwrap_err()
            .to_string();
        assert!(e.contains("notches 1..6"), "{e}");
        let e = SweepParam::parse(&base, "bogus.thing")
            .unwrap_err()
            .to_string();
        assert!(e.contains("notch.depth_gradient"), "{e}");
    }

    /// The tip-first recipe: equal notches close base first (friction adds moment
    /// proximally, docs/model.md §8); cutting the tip deeper turns the order around.
    #[test]
    fn a_positive_depth_gradient_turns_base_first_into_tip_first() {
        // Six identical notches (sample 2's second notch), μ = 0.42.
        let mut parts = sample("sample-2").to_builder();
        let t = parts.notches[1];
        parts.notches.iter_mut().for_each(|n| *n = t);
        let base = parts.build().unwrap();
        let axis = Axis {
            param: SweepParam::Gradient(NotchDim::Depth),
            values: vec![0.0, 0.25],
        };
        let pts = sweep(&base, &[axis], 150f64.to_radians(), &Silent).unwrap();
        for p in &pts {
            assert!(p.error.is_none(), "{:?}", p.error);
        }
        let first = |p: &SweepPoint| p.closing_order.first().copied();
        assert_eq!(pts[0].closing_order, vec![6, 5, 4, 3, 2, 1]);
        assert_eq!(first(&pts[0]), Some(6));
        assert!(pts[1].tip_first, "{:?}", pts[1].closing_order);
        assert!(!pts[0].tip_first);
    }

    #[test]
    fn an_invalid_point_is_reported_not_fatal() {
        let base = sample("sample-1");
        let axis = Axis {
            param: SweepParam::AllNotches(NotchDim::Depth),
            values: vec![2.0, 2.35],
        };
        let pts = sweep(&base, &[axis], 1.0, &Silent).unwrap();
        assert!(pts[0].error.is_none());
        let e = pts[1].error.as_deref().unwrap();
        assert!(e.contains("depth_mm"), "{e}");
    }
}
