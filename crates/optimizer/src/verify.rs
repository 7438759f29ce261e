//! The proof of a design: re-simulate its instrument config with the forward model's
//! public API alone (the same path a user's `sidenotch simulate` takes), on a dense force
//! grid, and check every constraint with its margin. Independent of the search's fast
//! evaluation: the force to the target is found by bisection on ordinary loading states,
//! the envelope from the full outline of every state.

use serde::Serialize;
use sidenotch_model::{Instrument, Outline, Solver};

use crate::error::Result;
use crate::problem::{DesignProblem, EnvelopeCriterion};

/// Which side of its limit a constraint must stay on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Bound {
    /// value ≤ limit.
    Max,
    /// value ≥ limit.
    Min,
}

/// One constraint of the design, as checked by the forward model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConstraintReport {
    /// Name (stable, used in messages and scripts).
    pub name: String,
    /// What it means.
    pub description: String,
    /// Value reached.
    pub value: f64,
    /// Its limit.
    pub limit: f64,
    /// Unit of value and limit.
    pub unit: String,
    /// Which side of the limit is allowed.
    pub bound: Bound,
    /// Distance to the limit on the allowed side (negative: violated).
    pub margin: f64,
    /// Met.
    pub ok: bool,
}

fn report(
    name: &str,
    description: String,
    value: f64,
    limit: f64,
    unit: &str,
    bound: Bound,
) -> ConstraintReport {
    let margin = match bound {
        Bound::Max => limit - value,
        Bound::Min => value - limit,
    };
    ConstraintReport {
        name: name.into(),
        description,
        value,
        limit,
        unit: unit.into(),
        bound,
        margin,
        ok: margin >= 0.0,
    }
}

/// The forward model's verdict on a design.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Verification {
    /// Every constraint with its margin.
    pub constraints: Vec<ConstraintReport>,
    /// Smallest loading force reaching the target angle \[N\] (by bisection), if any up to
    /// the force limit.
    pub force_n: Option<f64>,
    /// Θ at the force limit \[deg\].
    pub theta_at_max_force_deg: f64,
    /// Largest lateral extent of the outline over the grid \[mm\].
    pub extent_mm: f64,
    /// Largest y of O2/O3 over the grid \[mm\].
    pub o23_mm: f64,
    /// Force of the largest measure of the chosen criterion \[N\].
    pub worst_force_n: f64,
    /// Largest strain at the target state.
    pub peak_strain: f64,
    /// Notches (1-based) in the order they close under loading up to full closure.
    pub closing_order: Vec<usize>,
    /// Forces checked on the grid.
    pub forces_checked: usize,
    /// Every constraint met.
    pub ok: bool,
}

/// Re-simulate `inst` against `problem` on `grid` forces from 0 to the force that reaches
/// the target (or to the force limit when it is not reached).
pub fn verify(problem: &DesignProblem, inst: &Instrument, grid: usize) -> Result<Verification> {
    let model = inst.model();
    let mut solver = Solver::new(model);
    let target = problem.target_rad;
    let f_max = problem.max_force_n;
    let theta_at_max = solver.loading(f_max)?.theta_rad;
    // Bisection on the loading angle: the smallest force whose state reaches the target.
    let force_n = if theta_at_max >= target {
        let (mut lo, mut hi) = (0.0, f_max);
        for _ in 0..64 {
            let mid = 0.5 * (lo + hi);
            if solver.loading(mid)?.theta_rad >= target {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        Some(hi)
    } else {
        None
    };
    let end = force_n.unwrap_or(f_max);
    let grid = grid.max(2);
    let mut forces: Vec<f64> = (0..=grid).map(|k| end * k as f64 / grid as f64).collect();
    forces.push(end);
    let states = solver.loading_curve(&forces)?;
    let (mut extent, mut o23, mut worst) = (
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
        (f64::NEG_INFINITY, 0.0),
    );
    for s in &states {
        let e = Outline::of(model, s).lateral_extent_mm();
        let y = s
            .notches
            .iter()
            .map(|n| n.o2[1].max(n.o3[1]))
            .fold(f64::NEG_INFINITY, f64::max);
        extent = extent.max(e);
        o23 = o23.max(y);
        let m = match problem.envelope {
            EnvelopeCriterion::Outline => e,
            EnvelopeCriterion::Paper => y,
        };
        if m > worst.0 {
            worst = (m, s.force_n);
        }
    }
    let at_target = states.last().expect("grid");
    let peak_strain = at_target
        .notches
        .iter()
        .map(|n| n.strain)
        .fold(0.0, f64::max);
    // Closing order: loading states up to full closure (or the force ceiling).
    let full = solver.loading_path()?.max_tension();
    let close_grid: Vec<f64> = (1..=400).map(|k| full * k as f64 / 400.0).collect();
    let mut closing_order = Vec::new();
    for s in solver.loading_curve(&close_grid)? {
        for (j, n) in s.notches.iter().enumerate() {
            if n.closed && !closing_order.contains(&(j + 1)) {
                closing_order.push(j + 1);
            }
        }
    }
    let closure_strain = model
        .notches
        .iter()
        .map(|nm| nm.peak_strain(nm.theta_max))
        .fold(0.0, f64::max);
    let m = &problem.manufacturing;
    let od = inst.outer_diameter_mm();
    let wall = 0.5 * (od - inst.inner_diameter_mm());
    let min_of = |f: &dyn Fn(&sidenotch_model::Notch) -> f64| {
        inst.notches().iter().map(f).fold(f64::INFINITY, f64::min)
    };
    let length: f64 = inst
        .notches()
        .iter()
        .map(|t| t.beam_length_mm + t.tooth_height_mm)
        .sum();
    let target_deg = target.to_degrees();
    let mut constraints = vec![
        report(
            "angle_capacity",
            "Θ_max = Σ L_j / l_c,j (Eq. 44) reaches the target".into(),
            model.theta_max_total().to_degrees(),
            target_deg,
            "deg",
            Bound::Min,
        ),
        report(
            "force",
            format!("the target {target_deg:.1}° is reached under loading at a wire force within the limit"),
            force_n.unwrap_or(f64::INFINITY),
            f_max,
            "N",
            Bound::Max,
        ),
        match problem.envelope {
            EnvelopeCriterion::Outline => report(
                "envelope",
                "lateral extent of the whole outline (max y − min y, both walls) at every load up to the force stays within the lumen".into(),
                extent,
                problem.lumen_mm,
                "mm",
                Bound::Max,
            ),
            EnvelopeCriterion::Paper => report(
                "envelope",
                "y of every O2_j, O3_j at every load up to the force stays below the lumen diameter (paper §4.3)".into(),
                o23,
                problem.lumen_mm,
                "mm",
                Bound::Max,
            ),
        },
        report(
            "closure_strain",
            "outer-fibre strain at closure, every notch".into(),
            100.0 * closure_strain,
            100.0 * problem.strain_limit,
            "%",
            Bound::Max,
        ),
        report(
            "length",
            "bending length Σ (L_j + h_j)".into(),
            length,
            problem.max_length_mm,
            "mm",
            Bound::Max,
        ),
        report(
            "opening",
            format!(
                "smallest notch opening ≥ wire {} + 2 × gap {} mm",
                m.wire_diameter_mm, m.spark_gap_mm
            ),
            min_of(&|t| t.beam_length_mm),
            m.min_opening_mm(),
            "mm",
            Bound::Min,
        ),
        report(
            "tooth",
            "smallest tooth height".into(),
            min_of(&|t| t.tooth_height_mm),
            m.min_tooth_mm,
            "mm",
            Bound::Min,
        ),
        report(
            "beam_thickness",
            "thinnest remaining beam OD − g_j".into(),
            min_of(&|t| od - t.depth_mm),
            m.min_beam_mm,
            "mm",
            Bound::Min,
        ),
        report(
            "cut_through_wall",
            "shallowest notch opens the lumen (g_j > wall)".into(),
            min_of(&|t| t.depth_mm),
            wall,
            "mm",
            Bound::Min,
        ),
    ];
    if let Some(o) = problem.max_overbend_rad {
        constraints.push(report(
            "overbend",
            "Θ_max stays within the allowed overbend above the target (closure stops the bend near the target)".into(),
            model.theta_max_total().to_degrees(),
            target_deg + o.to_degrees(),
            "deg",
            Bound::Max,
        ));
    }
    if problem.tip_first {
        let in_order = closing_order == (1..=inst.notches().len()).collect::<Vec<_>>();
        let misplaced = closing_order
            .iter()
            .enumerate()
            .filter(|(k, j)| **j != k + 1)
            .count();
        let mut r = report(
            "tip_first",
            format!("notches close in order from the tip (observed order {closing_order:?})"),
            misplaced as f64,
            0.0,
            "notches out of order",
            Bound::Max,
        );
        r.ok = in_order;
        constraints.push(r);
    }
    let ok = constraints.iter().all(|c| c.ok);
    Ok(Verification {
        constraints,
        force_n,
        theta_at_max_force_deg: theta_at_max.to_degrees(),
        extent_mm: extent,
        o23_mm: o23,
        worst_force_n: worst.1,
        peak_strain,
        closing_order,
        forces_checked: forces.len(),
        ok,
    })
}
