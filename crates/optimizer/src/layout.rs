//! The design variables of an n-notch instrument: for every notch the depth g_j, the
//! opening L_j and the tooth height h_j, in a box given by the manufacturing limits and
//! the strain limit, and the map from the unit box the search works in.

use serde::Serialize;
use sidenotch_model::Notch as NotchFile;
use sidenotch_model::Section;

use crate::error::{DesignError, Result};
use crate::problem::DesignProblem;

/// Which dimension of a notch a variable is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Dimension {
    /// Depth g_j \[mm\].
    Depth,
    /// Opening (beam length) L_j \[mm\].
    Opening,
    /// Tooth height h_j \[mm\].
    Tooth,
}

/// The box of an n-notch design. Variables are ordered `g_1..g_n, L_1..L_n, h_1..h_n`
/// (j = 1 the tip); the search moves in `z ∈ [0, 1]^{3n}`, `x = lo + z (hi − lo)`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Layout {
    /// Notch count n.
    pub n: usize,
    /// Lower bounds \[mm\].
    pub lo: Vec<f64>,
    /// Upper bounds \[mm\].
    pub hi: Vec<f64>,
}

/// Range of depths a design may use \[mm\].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DepthRange {
    /// Shallowest cut: the strain at closure reaches the limit there (or the cut just
    /// opens the lumen) \[mm\].
    pub min_mm: f64,
    /// Deepest cut: the remaining beam is the thinnest the shop leaves \[mm\].
    pub max_mm: f64,
}

/// Strain at closure of a notch of depth `g_mm`: `ε_close = y_max / l_c` (docs/model.md §4).
pub fn closure_strain(problem: &DesignProblem, g_mm: f64) -> f64 {
    let b = &problem.base;
    let s = Section::new(
        0.5 * b.outer_diameter_mm(),
        0.5 * b.inner_diameter_mm(),
        g_mm,
        b.options().section_inertia,
        b.options().segment_series,
    );
    s.closure_strain()
}

/// Lever arm l_c \[mm\] of a notch of depth `g_mm`.
pub fn lever_mm(problem: &DesignProblem, g_mm: f64) -> f64 {
    let b = &problem.base;
    Section::new(
        0.5 * b.outer_diameter_mm(),
        0.5 * b.inner_diameter_mm(),
        g_mm,
        b.options().section_inertia,
        b.options().segment_series,
    )
    .l_c_mm
}

impl DepthRange {
    /// The depths meeting the manufacturing limit and the strain limit (the strain at
    /// closure falls as the cut deepens: bisection on it), or the infeasibility.
    pub fn of(problem: &DesignProblem) -> Result<DepthRange> {
        let od = problem.base.outer_diameter_mm();
        let wall = 0.5 * (od - problem.base.inner_diameter_mm());
        let max_mm = od - problem.manufacturing.min_beam_mm;
        let limit = problem.strain_limit;
        let at_max = closure_strain(problem, max_mm);
        if at_max > limit {
            return Err(DesignError::Infeasible {
                constraint: "closure_strain".into(),
                message: format!(
                    "even the deepest cut the shop leaves (g = {:.3} mm, beam {:.3} mm) reaches {:.2} % at closure, above the limit {:.2} % by {:.2} points; allow a thinner beam (--min-beam) or a higher --strain-limit",
                    max_mm,
                    problem.manufacturing.min_beam_mm,
                    100.0 * at_max,
                    100.0 * limit,
                    100.0 * (at_max - limit)
                ),
            });
        }
        // A notch must cut through the wall into the lumen; keep 1 % of the wall clear.
        let mut lo = wall * 1.01;
        if closure_strain(problem, lo) <= limit {
            return Ok(DepthRange { min_mm: lo, max_mm });
        }
        let mut hi = max_mm;
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if closure_strain(problem, mid) > limit {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Ok(DepthRange { min_mm: hi, max_mm })
    }
}

impl Layout {
    /// The box of an `n`-notch design.
    pub fn new(problem: &DesignProblem, n: usize, depth: DepthRange) -> Layout {
        let m = &problem.manufacturing;
        let mut lo = Vec::with_capacity(3 * n);
        let mut hi = Vec::with_capacity(3 * n);
        for (a, b) in [
            (depth.min_mm, depth.max_mm),
            (m.min_opening_mm(), m.max_opening_mm),
            (m.min_tooth_mm, m.max_tooth_mm),
        ] {
            for _ in 0..n {
                lo.push(a);
                hi.push(b);
            }
        }
        Layout { n, lo, hi }
    }

    /// Number of variables, 3n.
    pub fn dim(&self) -> usize {
        3 * self.n
    }

    /// What variable i is, and its notch (0-based).
    pub fn variable(&self, i: usize) -> (Dimension, usize) {
        let d = match i / self.n {
            0 => Dimension::Depth,
            1 => Dimension::Opening,
            _ => Dimension::Tooth,
        };
        (d, i % self.n)
    }

    /// Dimensions \[mm\] of a point of the unit box.
    pub fn to_x(&self, z: &[f64]) -> Vec<f64> {
        z.iter()
            .enumerate()
            .map(|(i, &t)| self.lo[i] + t * (self.hi[i] - self.lo[i]))
            .collect()
    }

    /// The point of the unit box of dimensions `x` \[mm\] (not clamped).
    pub fn to_z(&self, x: &[f64]) -> Vec<f64> {
        x.iter()
            .enumerate()
            .map(|(i, &v)| {
                let w = self.hi[i] - self.lo[i];
                if w > 0.0 { (v - self.lo[i]) / w } else { 0.0 }
            })
            .collect()
    }

    /// The notch tables of dimensions `x` \[mm\].
    pub fn notches(&self, x: &[f64]) -> Vec<NotchFile> {
        let n = self.n;
        (0..n)
            .map(|j| NotchFile {
                depth_mm: x[j],
                beam_length_mm: x[n + j],
                tooth_height_mm: x[2 * n + j],
            })
            .collect()
    }

    /// Dimensions \[mm\] of notch tables.
    pub fn x_of(notches: &[NotchFile]) -> Vec<f64> {
        let mut x: Vec<f64> = notches.iter().map(|t| t.depth_mm).collect();
        x.extend(notches.iter().map(|t| t.beam_length_mm));
        x.extend(notches.iter().map(|t| t.tooth_height_mm));
        x
    }

    /// The point of the unit box of the 6-parameter family of linear patterns: depth and
    /// opening interpolated from the tip (`u[0]`, `u[2]`) to the base (`u[1]`, `u[3]`),
    /// the tip tooth `u[4]` and every other tooth `u[5]` (each in [0, 1]). The family holds
    /// the uniform and the graded (tip-first) patterns.
    pub fn linear_pattern(&self, u: &[f64; 6]) -> Vec<f64> {
        let n = self.n;
        let mut z = vec![0.0; 3 * n];
        for j in 0..n {
            let s = if n > 1 {
                j as f64 / (n - 1) as f64
            } else {
                0.0
            };
            z[j] = u[0] + s * (u[1] - u[0]);
            z[n + j] = u[2] + s * (u[3] - u[2]);
            z[2 * n + j] = if j == 0 { u[4] } else { u[5] };
        }
        z
    }

    /// Total bending length Σ (L_j + h_j) of dimensions `x` \[mm\].
    pub fn length_mm(&self, x: &[f64]) -> f64 {
        x[self.n..].iter().sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn problem() -> DesignProblem {
        let base = sidenotch_model::samples::instrument("sample-2").unwrap();
        DesignProblem::new(std::f64::consts::PI, 12.0, base)
    }

    #[test]
    fn depth_range_meets_the_strain_limit_at_its_shallow_end() {
        let p = problem();
        let d = DepthRange::of(&p).unwrap();
        assert!((closure_strain(&p, d.min_mm) - p.strain_limit).abs() < 1e-9);
        assert!(closure_strain(&p, d.min_mm - 1e-3) > p.strain_limit);
        assert!((d.max_mm - 2.2).abs() < 1e-12);
        // The strain at closure falls as the cut deepens.
        assert!(closure_strain(&p, d.max_mm) < closure_strain(&p, d.min_mm));
    }

    #[test]
    fn unit_box_round_trips_and_pattern_is_linear() {
        let p = problem();
        let l = Layout::new(&p, 5, DepthRange::of(&p).unwrap());
        let z: Vec<f64> = (0..15).map(|i| i as f64 / 14.0).collect();
        let back = l.to_z(&l.to_x(&z));
        for (a, b) in z.iter().zip(&back) {
            assert!((a - b).abs() < 1e-12);
        }
        let x = l.to_x(&l.linear_pattern(&[1.0, 0.0, 0.5, 0.5, 0.2, 0.0]));
        assert!((x[0] - l.hi[0]).abs() < 1e-12 && (x[4] - l.lo[4]).abs() < 1e-12);
        assert!((x[2] - 0.5 * (l.lo[2] + l.hi[2])).abs() < 1e-12);
        assert_eq!(l.notches(&x)[3].tooth_height_mm, 0.5);
        assert_eq!(Layout::x_of(&l.notches(&x)), x);
    }

    #[test]
    fn impossible_strain_limit_is_reported_with_the_amount() {
        let mut p = problem();
        p.strain_limit = 0.01;
        match DepthRange::of(&p) {
            Err(DesignError::Infeasible {
                constraint,
                message,
            }) => {
                assert_eq!(constraint, "closure_strain");
                assert!(message.contains("above the limit 1.00 %"), "{message}");
            }
            other => panic!("{other:?}"),
        }
    }
}
