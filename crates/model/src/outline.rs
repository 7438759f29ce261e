//! The outline of the bent tube in the base frame: both walls of every tooth and beam
//! (spec/model.md §6), for plots and lumen-envelope checks.

use serde::Serialize;

use crate::kinematics::{Point, Pose, next_frame};
use crate::model::Model;
use crate::state::State;

/// Which part of the tube a polygon outlines.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(tag = "part", content = "notch", rename_all = "snake_case")]
pub enum Part {
    /// Tooth j (1-based; tooth 1 is the tip).
    Tooth(usize),
    /// Beam j (1-based).
    Beam(usize),
    /// The straight clamp below the base frame (one tooth height h_n long).
    Clamp,
}

/// A closed polygon of the outline \[mm, base frame\].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Polygon {
    /// The part.
    pub part: Part,
    /// Vertices in order (the last joins the first).
    pub points: Vec<Point>,
}

/// The outline of one state.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Outline {
    /// Polygons, tip first, the clamp last.
    pub polygons: Vec<Polygon>,
}

/// Points per beam wall (plus the exact extremes of each arc).
const ARC_SAMPLES: usize = 16;

impl Outline {
    /// Outline of `state` of `model`.
    ///
    /// In frame {0,j} the beam's outer fibre runs at offset `−y_max = l_c − 2R_o` from the
    /// neutral axis and its cut face at `l_c − g`; tooth j spans `[0, h_j] × [l_c − 2R_o, l_c]`
    /// in frame {1,j}.
    pub fn of(model: &Model, state: &State) -> Outline {
        let n = model.len();
        let r_o = model.spec.outer_radius_mm;
        let mut polygons = Vec::with_capacity(2 * n + 1);
        let mut pose = Pose::IDENTITY;
        let mut parts: Vec<(usize, Polygon, Polygon)> = Vec::with_capacity(n);
        for j in (0..n).rev() {
            let nm = &model.notches[j];
            let (l, h, lc, g) = (
                nm.spec.beam_length_mm,
                nm.spec.tooth_height_mm,
                nm.section.l_c_mm,
                nm.spec.depth_mm,
            );
            let th = state.notches[j].theta_rad;
            let beam_side = lc - 2.0 * r_o;
            let cut_face = lc - g;
            // Beam: outer fibre from base to top, cut face back.
            let mut pts = arc(&pose, l, th, beam_side, false);
            pts.extend(arc(&pose, l, th, cut_face, true));
            let beam = Polygon {
                part: Part::Beam(j + 1),
                points: pts,
            };
            let (d, _) = crate::kinematics::beam_top(l, th);
            let top = pose.then(&Pose::new(th, d));
            let tooth = Polygon {
                part: Part::Tooth(j + 1),
                points: [[0.0, beam_side], [h, beam_side], [h, lc], [0.0, lc]]
                    .iter()
                    .map(|&p| top.apply(p))
                    .collect(),
            };
            parts.push((j, tooth, beam));
            pose = pose.then(&next_frame(l, h, th));
        }
        parts.sort_by_key(|p| p.0);
        for (_, tooth, beam) in parts {
            polygons.push(tooth);
            polygons.push(beam);
        }
        let last = &model.notches[n - 1];
        let (lc, h) = (last.section.l_c_mm, last.spec.tooth_height_mm);
        polygons.push(Polygon {
            part: Part::Clamp,
            points: vec![
                [-h, lc - 2.0 * r_o],
                [0.0, lc - 2.0 * r_o],
                [0.0, lc],
                [-h, lc],
            ],
        });
        Outline { polygons }
    }

    /// `(min y, max y)` over every wall of every tooth and beam (the clamp excluded) \[mm\].
    pub fn lateral_range_mm(&self) -> (f64, f64) {
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for p in self.polygons.iter().filter(|p| p.part != Part::Clamp) {
            for q in &p.points {
                lo = lo.min(q[1]);
                hi = hi.max(q[1]);
            }
        }
        (lo, hi)
    }

    /// Lateral extent `max y − min y` \[mm\] (the design tool's default lumen criterion).
    pub fn lateral_extent_mm(&self) -> f64 {
        let (lo, hi) = self.lateral_range_mm();
        hi - lo
    }

    /// Bounding box `([min x, min y], [max x, max y])` of every polygon \[mm\].
    pub fn bounds(&self) -> (Point, Point) {
        let mut lo = [f64::INFINITY; 2];
        let mut hi = [f64::NEG_INFINITY; 2];
        for p in &self.polygons {
            for q in &p.points {
                for k in 0..2 {
                    lo[k] = lo[k].min(q[k]);
                    hi[k] = hi[k].max(q[k]);
                }
            }
        }
        (lo, hi)
    }
}

/// A wall of a beam at offset `offset` from its neutral axis, mapped by `pose` (frame {0,j}
/// in the base frame), from the base to the top (or back when `reverse`), with the exact
/// points where the wall's tangent is horizontal or vertical in the base frame.
fn arc(pose: &Pose, l: f64, theta: f64, offset: f64, reverse: bool) -> Vec<Point> {
    let mut s_values: Vec<f64> = (0..=ARC_SAMPLES)
        .map(|k| l * k as f64 / ARC_SAMPLES as f64)
        .collect();
    if theta.abs() > 1e-12 {
        // Global tangent angle φ(s) = φ0 + θ s / L; extremes where φ ≡ 0 (mod π/2).
        let phi0 = pose.angle;
        let (a, b) = (phi0.min(phi0 + theta), phi0.max(phi0 + theta));
        let quarter = std::f64::consts::FRAC_PI_2;
        let mut k = (a / quarter).ceil();
        while k * quarter <= b {
            let s = (k * quarter - phi0) / theta * l;
            if s > 0.0 && s < l {
                s_values.push(s);
            }
            k += 1.0;
        }
        s_values.sort_by(f64::total_cmp);
    }
    if reverse {
        s_values.reverse();
    }
    s_values
        .iter()
        .map(|&s| {
            let t = theta * s / l;
            let (p, _) = crate::kinematics::beam_top(s.max(0.0), t);
            let (sn, cs) = t.sin_cos();
            pose.apply([p[0] - sn * offset, p[1] + cs * offset])
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Solver;

    /// At rest the outline spans one diameter, plus the step between the neutral axes of
    /// beams of different depth (the paper's chain keeps every neutral axis on one line).
    #[test]
    fn straight_tube_spans_one_diameter_and_its_length() {
        let inst = crate::samples::instrument("sample-1").unwrap();
        let model = inst.model().unwrap();
        let mut solver = Solver::new(&model);
        let rest = solver.loading(0.0).unwrap();
        let o = Outline::of(&model, &rest);
        let lc: Vec<f64> = model.notches.iter().map(|n| n.section.l_c_mm).collect();
        let spread = lc.iter().cloned().fold(f64::MIN, f64::max)
            - lc.iter().cloned().fold(f64::MAX, f64::min);
        assert!(
            (o.lateral_extent_mm() - (2.3 + spread)).abs() < 1e-12,
            "{}",
            o.lateral_extent_mm()
        );
        let same = crate::samples::instrument("sample-2")
            .unwrap()
            .model()
            .unwrap();
        let _ = same;
        let (lo, hi) = o.bounds();
        assert!((hi[0] - model.backbone_height_mm()).abs() < 1e-9);
        assert!((lo[0] + model.spec.notches[5].tooth_height_mm).abs() < 1e-9);
        assert_eq!(o.polygons.len(), 13);
    }

    #[test]
    fn tooth_corners_of_the_outline_are_the_reported_points() {
        let inst = crate::samples::instrument("sample-3").unwrap();
        let model = inst.model().unwrap();
        let mut solver = Solver::new(&model);
        let s = solver.loading(2.0).unwrap();
        let o = Outline::of(&model, &s);
        for (j, ns) in s.notches.iter().enumerate() {
            let tooth = o
                .polygons
                .iter()
                .find(|p| p.part == Part::Tooth(j + 1))
                .unwrap();
            for (a, b) in [(tooth.points[3], ns.o2), (tooth.points[2], ns.o3)] {
                assert!((a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12);
            }
        }
    }
}
