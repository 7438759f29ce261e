//! Wire stroke (position control, docs/model.md §10 B5): the wire runs through the tooth corners,
//! so its length inside the wrist is the polyline from the base through
//! `O2_n, O3_n, …, O2_1, O3_1` (base frame); pulling it bends the wrist by shortening
//! that path, and stretches the wire itself by `F_t · length / (E_w A_w)`:
//!
//! ```text
//! Δl(θ) = L_path(rest) − L_path(θ),   u = Δl(θ) + F_t · length / (E_w A_w)
//! ```
//!
//! **Decision (the base point):** the polyline starts where the wire leaves the clamp,
//! the clamp's distal corner on the wire side, `(0, l_c,n)` in the base frame {0,n}: the
//! proximal clamp is a straight tooth at `l_c,n` (model.md §1), and from its corner the wire
//! runs straight to `O2_n`. Any point further down the clamp adds a constant that cancels
//! in Δl only when the clamp section stays straight, which it does.

use crate::external::Shape;
use crate::model::Model;

/// Length of the wire's polyline inside the wrist at angles `theta` \[mm\].
pub fn wire_path_mm(model: &Model, theta: &[f64]) -> f64 {
    let n = model.len();
    let mut shape = Shape::new(n);
    shape.update(model, theta);
    let mut last = [0.0, shape.l_c_mm(n - 1)];
    let mut length = 0.0;
    for j in (0..n).rev() {
        let (o2, o3) = (shape.corner_o2(j), shape.corner_o3(j));
        length += dist(last, o2) + dist(o2, o3);
        last = o3;
    }
    length
}

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
}

/// The stroke at angles `theta` and tension `tension_n`, from the rest path length
/// `rest_mm`: `u = L_rest − L(θ) + F_t c`, c the wire's compliance \[mm\].
pub fn stroke_mm(model: &Model, rest_mm: f64, theta: &[f64], tension_n: f64) -> f64 {
    rest_mm - wire_path_mm(model, theta) + tension_n * model.wire_compliance_mm_per_n()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::tooth_point;
    use approx::assert_relative_eq;

    /// Straight: the path runs through the corners at their heights l_c,j; one bent notch
    /// changes only the legs next to it.
    #[test]
    fn path_length_of_the_straight_and_of_one_bent_notch() {
        let model = crate::samples::instrument("sample-1")
            .unwrap()
            .model()
            .clone();
        let n = model.len();
        // The corners of the straight tube, base first: (0, l_c,n), then O2_j, O3_j.
        let mut corners = vec![[0.0, model.notches[n - 1].section.l_c_mm]];
        let mut x = 0.0;
        for j in (0..n).rev() {
            let nm = &model.notches[j];
            x += nm.spec.beam_length_mm;
            corners.push([x, nm.section.l_c_mm]);
            x += nm.spec.tooth_height_mm;
            corners.push([x, nm.section.l_c_mm]);
        }
        let straight: f64 = corners.windows(2).map(|w| dist(w[0], w[1])).sum();
        assert_relative_eq!(
            wire_path_mm(&model, &vec![0.0; n]),
            straight,
            max_relative = 1e-12
        );
        let straight_from_o2: f64 = corners[1..].windows(2).map(|w| dist(w[0], w[1])).sum();
        // Bending the proximal notch by θ: the first leg is the chord from (0, l_c) to O2_n.
        let mut theta = vec![0.0; n];
        let t = 0.3;
        theta[n - 1] = t;
        let nm = &model.notches[n - 1];
        let (l, lc) = (nm.spec.beam_length_mm, nm.section.l_c_mm);
        let (p2, _) = tooth_point(l, t, 0.0, lc);
        let first = dist([0.0, lc], p2);
        assert!(first < l, "the corners come closer: the wire shortens");
        // The rest of the path turns rigidly with tooth n: its legs keep their lengths.
        assert_relative_eq!(
            wire_path_mm(&model, &theta),
            first + straight_from_o2,
            max_relative = 1e-12
        );
    }
}
