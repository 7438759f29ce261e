//! Wire friction: the wrap angle of the wire over each tooth (Eqs. 39–42) and the
//! capstan law along the wire (Eqs. 35–38, 43).

#[cfg(test)]
use crate::kinematics::tooth_point;
use crate::kinematics::{Bend, Point};

/// Which turns of the wire count as wrap (`[model] beta`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum BetaMode {
    /// Only turns towards the bend (+y) press the wire on the corners (spec Decision).
    #[default]
    Signed,
    /// The paper's circumradius, which counts turns either way.
    Unsigned,
}

/// Phase of the wire motion; friction opposes it (docs/model.md §5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Phase {
    /// Wire pulled in: `s = +1`.
    Load,
    /// Wire released: `s = −1`.
    Unload,
}

impl Phase {
    /// The sign `s` of the friction terms.
    #[inline]
    pub fn sign(self) -> f64 {
        match self {
            Phase::Load => 1.0,
            Phase::Unload => -1.0,
        }
    }

    /// `load` / `unload`, as in the measurement CSV.
    pub fn as_str(self) -> &'static str {
        match self {
            Phase::Load => "load",
            Phase::Unload => "unload",
        }
    }
}

/// Geometry the wrap angle of one tooth needs, in the frame {0,j} of its beam.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WrapGeometry {
    /// Beam length `L_j` \[mm\].
    pub beam_length_mm: f64,
    /// Tooth height `h_j` \[mm\].
    pub tooth_mm: f64,
    /// Height of the wire line above the neutral axis on this tooth, `l_c,j − dw` \[mm\].
    pub wire_height_mm: f64,
    /// Eq. (42): the wire corner of the tooth below, `O2_{j+1} = (−h_{j+1}, l_c,j+1 − dw)`.
    pub corner_below: Point,
}

/// Eqs. (39)–(42): wrap angle `β_j = h_j / R_j` of the wire over tooth j and `dβ_j/dθ_j`.
///
/// `R_j` is the radius of the circle through `P1 = O2_{j+1}`, `P2 = O2_j`, `P3 = O3_j`;
/// with the signed curvature
///
/// ```text
/// κ_s = 2 (P2 − P1) × (P3 − P2) / (|P2 − P1| |P3 − P2| |P3 − P1|),   |P3 − P2| = h_j
/// β_j = max(0, h_j κ_s)      (signed, default)      β_j = h_j |κ_s|      (unsigned)
/// ```
#[inline]
pub fn wrap_angle(g: &WrapGeometry, theta: f64, mode: BetaMode) -> (f64, f64) {
    let bend = Bend::new(theta);
    let (p2, dp2) = bend.tooth_point(g.beam_length_mm, 0.0, g.wire_height_mm);
    let (s, c) = (bend.sin, bend.cos);
    let h = g.tooth_mm;
    // a = P2 − P1, b = P3 − P2 = h (cos θ, sin θ), q = P3 − P1 = a + b.
    let a = [p2[0] - g.corner_below[0], p2[1] - g.corner_below[1]];
    let da = dp2;
    let b = [h * c, h * s];
    let db = [-h * s, h * c];
    let q = [a[0] + b[0], a[1] + b[1]];
    let dq = [da[0] + db[0], da[1] + db[1]];
    let cross = a[0] * b[1] - a[1] * b[0];
    let dcross = da[0] * b[1] + a[0] * db[1] - da[1] * b[0] - a[1] * db[0];
    let na2 = a[0] * a[0] + a[1] * a[1];
    let nq2 = q[0] * q[0] + q[1] * q[1];
    let prod2 = na2 * nq2;
    if prod2 == 0.0 {
        return (0.0, 0.0);
    }
    // One square root and one division: inv = 1 / (|a| |q|), inv² = 1 / (|a|² |q|²).
    let inv = 1.0 / prod2.sqrt();
    let inv2 = inv * inv;
    // β_raw = h κ_s = 2 cross / (|a| |q|);  d ln(|a||q|) = a·da/|a|² + q·dq/|q|²
    let raw = 2.0 * cross * inv;
    let dlog = ((a[0] * da[0] + a[1] * da[1]) * nq2 + (q[0] * dq[0] + q[1] * dq[1]) * na2) * inv2;
    let draw = 2.0 * dcross * inv - raw * dlog;
    match mode {
        BetaMode::Signed => {
            if raw > 0.0 || (raw == 0.0 && draw > 0.0) {
                (raw, draw)
            } else {
                (0.0, 0.0)
            }
        }
        BetaMode::Unsigned => {
            if raw > 0.0 || (raw == 0.0 && draw > 0.0) {
                (raw, draw)
            } else {
                (-raw, -draw)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn geom(lc_below: f64) -> WrapGeometry {
        WrapGeometry {
            beam_length_mm: 1.14,
            tooth_mm: 0.77,
            wire_height_mm: 2.128,
            corner_below: [-0.77, lc_below],
        }
    }

    /// Circumradius cross-check with the classic formula R = abc / (4 area).
    #[test]
    fn wrap_angle_equals_tooth_over_circumradius() {
        let g = geom(2.128);
        for &theta in &[0.05, 0.2, 0.4] {
            let (beta, _) = wrap_angle(&g, theta, BetaMode::Signed);
            let (p2, _) = tooth_point(g.beam_length_mm, theta, 0.0, g.wire_height_mm);
            let (p3, _) = tooth_point(g.beam_length_mm, theta, g.tooth_mm, g.wire_height_mm);
            let p1 = g.corner_below;
            let d = |u: Point, v: Point| ((u[0] - v[0]).powi(2) + (u[1] - v[1]).powi(2)).sqrt();
            let (x, y, z) = (d(p1, p2), d(p2, p3), d(p1, p3));
            let area2 =
                ((p2[0] - p1[0]) * (p3[1] - p1[1]) - (p2[1] - p1[1]) * (p3[0] - p1[0])).abs();
            let r = x * y * z / (2.0 * area2);
            assert_relative_eq!(beta, g.tooth_mm / r, max_relative = 1e-10);
        }
    }

    #[test]
    fn straight_equal_chain_has_no_wrap() {
        let (b, db) = wrap_angle(&geom(2.128), 0.0, BetaMode::Signed);
        assert_eq!(b, 0.0);
        assert!(db > 0.0, "bending towards +y starts the wrap");
    }

    /// A lower corner below (l_c,j+1 < l_c,j) turns the straight wire away from the bend:
    /// no wrap with the signed rule, a wrap with the paper's unsigned circumradius.
    #[test]
    fn signed_rule_ignores_turns_away_from_the_bend() {
        let g = geom(2.0);
        assert_eq!(wrap_angle(&g, 0.0, BetaMode::Signed).0, 0.0);
        assert!(wrap_angle(&g, 0.0, BetaMode::Unsigned).0 > 0.0);
        // A higher corner below: the straight chain already turns towards the bend.
        assert!(wrap_angle(&geom(2.2), 0.0, BetaMode::Signed).0 > 0.0);
    }

    #[test]
    fn wrap_angle_derivative_matches_finite_differences() {
        for mode in [BetaMode::Signed, BetaMode::Unsigned] {
            for &(lc, theta) in &[(2.128, 0.1), (2.0, 0.3), (2.2, 0.05), (2.128, 0.5)] {
                let g = geom(lc);
                let h = 1e-7;
                let fd = (wrap_angle(&g, theta + h, mode).0 - wrap_angle(&g, theta - h, mode).0)
                    / (2.0 * h);
                assert_relative_eq!(
                    wrap_angle(&g, theta, mode).1,
                    fd,
                    max_relative = 1e-6,
                    epsilon = 1e-9
                );
            }
        }
    }
}
