//! External loads: moments on the beams that do not come from the wire (a force on the
//! tip from tissue, a tool's weight), one composing hook for every effect that has one
//! (docs/model.md §10 B4).
//!
//! An effect adds its load to [`crate::ModelSpec::loads`]; at every evaluation of the
//! chain each load adds its moment about the top `O1_j` of every beam and the derivatives
//! of those moments in every angle. The moments of all loads add. What a load's moments
//! depend on decides what the solver may assume ([`Coupling`]): a follower load (moving
//! with the tip) depends on the angles distal of each beam only, so the Jacobian stays
//! lower triangular and the paper's sequential algorithm still applies; a load fixed in
//! the base frame depends on every angle, so the continuation uses the full Jacobian and
//! the sequential algorithm is refused. With any load the rest state is solved (Newton,
//! the loads ramped from zero), not assumed straight.

use crate::error::ModelError;
use crate::kinematics::{Bend, Point, Pose, next_frame};
use crate::model::Model;

/// What the moments of a load depend on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Coupling {
    /// `M_ext,j` depends on θ_1..θ_{j−1} only (a follower load: it turns with the tip).
    Distal,
    /// On every angle (a load fixed in the base frame).
    Full,
}

/// A load on the instrument that does not come from the wire.
pub trait ExternalLoad: Send + Sync + std::fmt::Debug {
    /// The effect it comes from (its key in `[effects]`), for messages.
    fn effect(&self) -> &'static str;
    /// What its moments depend on.
    fn coupling(&self) -> Coupling;
    /// Add its moment about the top of every beam, `M_ext,j` \[N·mm\] (positive bends
    /// towards the wire, as the wire's moment), to `moments[j]`, and `∂M_ext,j/∂θ_i` to
    /// `jacobian[j·n + i]` (row-major n × n), for the shape `shape`. A `Distal` load must
    /// leave the entries `i ≥ j` untouched.
    fn add_moments(&self, shape: &Shape, moments: &mut [f64], jacobian: &mut [f64]);
    /// Why an evaluation of this load failed since the last call, taken (a hook that
    /// raised: its moments were NaN). A solver error then names the load's effect instead
    /// of a bare non-convergence. The library's loads never fail.
    fn take_failure(&self) -> Option<String> {
        None
    }
}

/// `J p`: the vector p turned by +90° (`∂R(φ)p/∂φ = J R(φ) p`).
#[inline]
pub fn perp(p: Point) -> Point {
    [-p[1], p[0]]
}

/// The planar cross product `a × b = a_x b_y − a_y b_x` (a moment about z).
#[inline]
pub fn cross(a: Point, b: Point) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

/// The shape of the instrument in the base frame {0,n} at the current angles, with what
/// derivatives of points need (Eqs. 29–33).
///
/// A point P fixed to tooth k (in frame {1,k}) moves with every θ_i, i ≥ k:
///
/// ```text
/// ∂P/∂θ_i = R(φ_i) D_i'(θ_i) + J (P − O1_i)     (i ≥ k),   0   (i < k)
/// ```
///
/// with φ_i the angle of frame {0,i}, `D_i` the top of beam i in {0,i} (Eqs. 20–21) and
/// O1_i its image in the base frame.
#[derive(Debug, Clone)]
pub struct Shape {
    n: usize,
    /// Frame {1,j} (top of beam j) in the base frame.
    top: Vec<Pose>,
    /// `R(φ_j) D_j'(θ_j)` in the base frame.
    dtop: Vec<Point>,
    /// `l_c,j` (tooth corners lie at this height in {1,j}).
    l_c: Vec<f64>,
    /// `h_j`.
    h: Vec<f64>,
    /// `L_j`.
    l: Vec<f64>,
    /// `θ_j` the shape is at.
    theta: Vec<f64>,
}

impl Shape {
    /// Workspace for n notches.
    pub fn new(n: usize) -> Shape {
        Shape {
            n,
            top: vec![Pose::IDENTITY; n],
            dtop: vec![[0.0; 2]; n],
            l_c: vec![0.0; n],
            h: vec![0.0; n],
            l: vec![0.0; n],
            theta: vec![0.0; n],
        }
    }

    /// The shape of `model` at the angles `theta` (from the base distally).
    pub fn update(&mut self, model: &Model, theta: &[f64]) {
        for j in 0..self.n {
            let nm = &model.notches[j];
            self.l[j] = nm.spec.beam_length_mm;
            self.h[j] = nm.spec.tooth_height_mm;
            self.l_c[j] = nm.section.l_c_mm;
        }
        self.pose_at(theta);
    }

    /// The same instrument at other angles `theta` (one per notch): what a load's moments
    /// are at a nearby shape, e.g. for derivatives by finite differences.
    pub fn with_angles(&self, theta: &[f64]) -> Shape {
        let mut s = self.clone();
        s.pose_at(theta);
        s
    }

    /// Frames and derivatives at `theta` (Eqs. 29–31) from the stored dimensions.
    fn pose_at(&mut self, theta: &[f64]) {
        let mut pose = Pose::IDENTITY;
        for j in (0..self.n).rev() {
            let (l, h) = (self.l[j], self.h[j]);
            let bend = Bend::new(theta[j]);
            let (d, dd) = bend.beam_top(l);
            let (s, c) = (pose.angle.sin(), pose.angle.cos());
            self.dtop[j] = [c * dd[0] - s * dd[1], s * dd[0] + c * dd[1]];
            self.top[j] = pose.then(&Pose::new(theta[j], d));
            self.theta[j] = theta[j];
            pose = pose.then(&next_frame(l, h, theta[j]));
        }
    }

    /// Bending angle θ_j of notch j \[rad\].
    pub fn theta_rad(&self, j: usize) -> f64 {
        self.theta[j]
    }

    /// Number of notches.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Never true.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// Top of beam j, `O1_j`, in the base frame \[mm\].
    pub fn beam_top(&self, j: usize) -> Point {
        self.top[j].origin
    }

    /// Angle of tooth j (frame {1,j}) in the base frame, `Σ_{i≥j} θ_i` \[rad\].
    pub fn tooth_angle(&self, j: usize) -> f64 {
        self.top[j].angle
    }

    /// A point of tooth j given in its frame {1,j}, in the base frame.
    pub fn tooth_point(&self, j: usize, p: Point) -> Point {
        self.top[j].apply(p)
    }

    /// Height `h_j` of tooth j \[mm\].
    pub fn tooth_height_mm(&self, j: usize) -> f64 {
        self.h[j]
    }

    /// `l_c,j` of notch j \[mm\].
    pub fn l_c_mm(&self, j: usize) -> f64 {
        self.l_c[j]
    }

    /// Distal tooth corner on the wire side, `O3_j = {1,j}·(h_j, l_c,j)` (Eq. 33).
    pub fn corner_o3(&self, j: usize) -> Point {
        self.tooth_point(j, [self.h[j], self.l_c[j]])
    }

    /// Proximal tooth corner on the wire side, `O2_j = {1,j}·(0, l_c,j)` (Eq. 32).
    pub fn corner_o2(&self, j: usize) -> Point {
        self.tooth_point(j, [0.0, self.l_c[j]])
    }

    /// `∂P/∂θ_i` of a point `p` (base frame) fixed to tooth `k`.
    #[inline]
    pub fn dpoint(&self, p: Point, k: usize, i: usize) -> Point {
        if i < k {
            return [0.0; 2];
        }
        let o = self.top[i].origin;
        let r = perp([p[0] - o[0], p[1] - o[1]]);
        [self.dtop[i][0] + r[0], self.dtop[i][1] + r[1]]
    }
}

/// The loads of a model, composed.
#[derive(Debug, Clone, Default)]
pub struct Loads(pub Vec<std::sync::Arc<dyn ExternalLoad>>);

impl Loads {
    /// No load.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// `Full` if any load is, `Distal` otherwise (None without loads).
    pub fn coupling(&self) -> Option<Coupling> {
        if self.0.is_empty() {
            None
        } else if self.0.iter().any(|l| l.coupling() == Coupling::Full) {
            Some(Coupling::Full)
        } else {
            Some(Coupling::Distal)
        }
    }

    /// The config keys of the loads, for messages (`effects.tip_load`, …).
    pub fn keys(&self) -> String {
        self.0
            .iter()
            .map(|l| format!("effects.{}", l.effect()))
            .collect::<Vec<_>>()
            .join(" and ")
    }

    /// The first load failure since the last call ([`ExternalLoad::take_failure`], every
    /// load's taken), as the config error of its effect in `file`.
    pub fn take_failure(&self, file: &str) -> Option<ModelError> {
        let mut first = None;
        for l in &self.0 {
            if let Some(why) = l.take_failure() {
                first.get_or_insert_with(|| {
                    ModelError::config(file, format!("effects.{}", l.effect()), why)
                });
            }
        }
        first
    }

    /// Sum of every load's moments and Jacobian (both zeroed first).
    pub fn evaluate(&self, shape: &Shape, moments: &mut [f64], jacobian: &mut [f64]) {
        moments.iter_mut().for_each(|v| *v = 0.0);
        jacobian.iter_mut().for_each(|v| *v = 0.0);
        for l in &self.0 {
            l.add_moments(shape, moments, jacobian);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_shape_at_other_angles_is_the_shape_solved_there() {
        let inst = crate::samples::instrument("sample-2").unwrap();
        let model = inst.model();
        let n = model.len();
        let a: Vec<f64> = (0..n).map(|j| 0.1 + 0.05 * j as f64).collect();
        let b: Vec<f64> = (0..n).map(|j| 0.3 - 0.02 * j as f64).collect();
        let mut at_a = Shape::new(n);
        at_a.update(model, &a);
        let mut at_b = Shape::new(n);
        at_b.update(model, &b);
        let moved = at_a.with_angles(&b);
        for j in 0..n {
            assert_eq!(moved.theta_rad(j), b[j]);
            assert_eq!(moved.beam_top(j), at_b.beam_top(j));
            assert_eq!(moved.corner_o3(j), at_b.corner_o3(j));
            assert_eq!(moved.tooth_angle(j), at_b.tooth_angle(j));
        }
        // The derivative of a point agrees with a central difference of the shape.
        let h = 1e-6;
        for i in 0..n {
            let mut up = a.clone();
            let mut down = a.clone();
            up[i] += h;
            down[i] -= h;
            let (pu, pd) = (
                at_a.with_angles(&up).corner_o3(0),
                at_a.with_angles(&down).corner_o3(0),
            );
            let d = at_a.dpoint(at_a.corner_o3(0), 0, i);
            for c in 0..2 {
                let fd = (pu[c] - pd[c]) / (2.0 * h);
                assert!((fd - d[c]).abs() < 1e-6, "notch {i}: {fd} vs {}", d[c]);
            }
        }
    }
}
