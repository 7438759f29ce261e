//! The outline of the bent tube in the base frame: both walls of every tooth and beam
//! (docs/model.md §6), for plots and lumen-envelope checks.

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

/// Lateral reach of a bent tube in the base frame \[mm\]: the extremes of `y` over every
/// wall of every tooth and beam (the clamp excluded, as in [`Outline::lateral_range_mm`]),
/// and the largest `y` of the tooth corners O2/O3 (the paper's lumen criterion, §4.3).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LateralRange {
    /// Smallest y of the outline \[mm\].
    pub min_y_mm: f64,
    /// Largest y of the outline \[mm\].
    pub max_y_mm: f64,
    /// Largest y of the points O2_j, O3_j (Eqs. 32–33) \[mm\].
    pub max_y_o23_mm: f64,
}

impl LateralRange {
    /// `max y − min y` \[mm\]: the width of the channel the tube sweeps at this state.
    pub fn extent_mm(&self) -> f64 {
        self.max_y_mm - self.min_y_mm
    }

    /// The union of two ranges (the envelope over several states).
    pub fn union(&self, other: &LateralRange) -> LateralRange {
        LateralRange {
            min_y_mm: self.min_y_mm.min(other.min_y_mm),
            max_y_mm: self.max_y_mm.max(other.max_y_mm),
            max_y_o23_mm: self.max_y_o23_mm.max(other.max_y_o23_mm),
        }
    }
}

/// The [`LateralRange`] of `model` bent by the angles `theta` \[rad\], without building
/// the outline: per beam wall the two ends and the exact points where its tangent is
/// horizontal in the base frame; per tooth its four corners. Allocation-free (the design
/// search calls it at every point of every traced path).
pub fn lateral_range(model: &Model, theta: &[f64]) -> LateralRange {
    let n = model.len();
    let r_o = model.spec.outer_radius_mm;
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    let mut hi23 = f64::NEG_INFINITY;
    // Pose of frame {0,j} in the base frame: angle φ, rotation (c, s), origin (ox, oy);
    // rotations are composed by products, one sin_cos per notch.
    let (mut phi, mut c, mut s, mut ox, mut oy) = (0.0f64, 1.0f64, 0.0f64, 0.0f64, 0.0f64);
    let pi = std::f64::consts::PI;
    for j in (0..n).rev() {
        let nm = &model.notches[j];
        let (l, h, lc, g) = (
            nm.spec.beam_length_mm,
            nm.spec.tooth_height_mm,
            nm.section.l_c_mm,
            nm.spec.depth_mm,
        );
        let th = theta[j];
        let beam_side = lc - 2.0 * r_o;
        let cut_face = lc - g;
        let b = crate::kinematics::Bend::new(th);
        let (d, _) = b.beam_top(l);
        // y in the base frame of a point (px, py) of frame {0,j}.
        let y_of = |px: f64, py: f64| oy + s * px + c * py;
        // Both walls at the beam's base and top.
        for offset in [beam_side, cut_face] {
            for y in [
                y_of(0.0, offset),
                y_of(d[0] - b.sin * offset, d[1] + b.cos * offset),
            ] {
                lo = lo.min(y);
                hi = hi.max(y);
            }
        }
        if th.abs() > crate::tolerance::STRAIGHT_RAD {
            // Global tangent angle φ(t) = φ + t, t ∈ [0, θ]; y is extreme where φ + t ≡ 0
            // (mod π), on the arc at t: (x, y) = (sin t, 1 − cos t) L/θ in {0,j}.
            let (a, bnd) = (phi.min(phi + th), phi.max(phi + th));
            let mut k = (a / pi).ceil();
            while k * pi <= bnd {
                let t = k * pi - phi;
                if t / th > 0.0 && t / th < 1.0 {
                    let (st, ct) = t.sin_cos();
                    let r = l / th;
                    let (px, py) = (r * st, r * (1.0 - ct));
                    for offset in [beam_side, cut_face] {
                        let y = y_of(px - st * offset, py + ct * offset);
                        lo = lo.min(y);
                        hi = hi.max(y);
                    }
                }
                k += 1.0;
            }
        }
        // Tooth j on top of the beam: frame {1,j} = {0,j} ∘ (R(θ), D).
        let (tc, ts) = (c * b.cos - s * b.sin, s * b.cos + c * b.sin);
        let ty = y_of(d[0], d[1]);
        let tx = ox + c * d[0] - s * d[1];
        for (k, (px, py)) in [(0.0, beam_side), (h, beam_side), (h, lc), (0.0, lc)]
            .into_iter()
            .enumerate()
        {
            let y = ty + ts * px + tc * py;
            lo = lo.min(y);
            hi = hi.max(y);
            if k >= 2 {
                hi23 = hi23.max(y);
            }
        }
        // Eq. (29): the next frame is h_j further along the tooth.
        ox = tx + tc * h;
        oy = ty + ts * h;
        phi += th;
        c = tc;
        s = ts;
    }
    LateralRange {
        min_y_mm: lo,
        max_y_mm: hi,
        max_y_o23_mm: hi23,
    }
}

/// A wall of a beam at offset `offset` from its neutral axis, mapped by `pose` (frame {0,j}
/// in the base frame), from the base to the top (or back when `reverse`), with the exact
/// points where the wall's tangent is horizontal or vertical in the base frame.
fn arc(pose: &Pose, l: f64, theta: f64, offset: f64, reverse: bool) -> Vec<Point> {
    let mut s_values: Vec<f64> = (0..=ARC_SAMPLES)
        .map(|k| l * k as f64 / ARC_SAMPLES as f64)
        .collect();
    if theta.abs() > crate::tolerance::STRAIGHT_RAD {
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
        let model = inst.model();
        let mut solver = Solver::new(model);
        let rest = solver.loading(0.0).unwrap();
        let o = Outline::of(model, &rest);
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
            .clone();
        let _ = same;
        let (lo, hi) = o.bounds();
        assert!((hi[0] - model.backbone_height_mm()).abs() < 1e-9);
        assert!((lo[0] + model.spec.notches[5].tooth_height_mm).abs() < 1e-9);
        assert_eq!(o.polygons.len(), 13);
    }

    /// The allocation-free range equals the full outline's, and its O2/O3 maximum the
    /// reported points', at states from rest to beyond 180°.
    #[test]
    fn lateral_range_equals_the_outline() {
        for name in ["sample-1", "sample-2", "sample-4"] {
            let model = crate::samples::instrument(name).unwrap().model().clone();
            let mut solver = Solver::new(&model);
            for f in [0.0, 0.2, 0.5, 1.0, 2.0, 4.0] {
                let s = solver.loading(f).unwrap();
                let theta: Vec<f64> = s.notches.iter().map(|n| n.theta_rad).collect();
                let r = lateral_range(&model, &theta);
                let (lo, hi) = Outline::of(&model, &s).lateral_range_mm();
                assert!(
                    (r.min_y_mm - lo).abs() < 1e-12,
                    "{name} {f}: {} vs {lo}",
                    r.min_y_mm
                );
                assert!(
                    (r.max_y_mm - hi).abs() < 1e-12,
                    "{name} {f}: {} vs {hi}",
                    r.max_y_mm
                );
                let o23 = s
                    .notches
                    .iter()
                    .map(|n| n.o2[1].max(n.o3[1]))
                    .fold(f64::NEG_INFINITY, f64::max);
                assert!((r.max_y_o23_mm - o23).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn tooth_corners_of_the_outline_are_the_reported_points() {
        let inst = crate::samples::instrument("sample-3").unwrap();
        let model = inst.model();
        let mut solver = Solver::new(model);
        let s = solver.loading(2.0).unwrap();
        let o = Outline::of(model, &s);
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
