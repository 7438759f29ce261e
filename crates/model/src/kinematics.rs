//! Planar kinematics of the constant-curvature beams and rigid teeth
//! (Eqs. 18–23 and 29–33 of the paper).

/// A point or vector in the bending plane \[mm\].
pub type Point = [f64; 2];

/// Everything the kinematics of one beam needs of its angle θ, from one `sin_cos`:
/// `sin θ`, `cos θ`, `sin θ / θ`, `(1 − cos θ)/θ` and their derivatives, with series near
/// θ = 0 (no 0/0) and `1 − cos θ = sin²θ / (1 + cos θ)` (no cancellation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bend {
    /// `sin θ`.
    pub sin: f64,
    /// `cos θ`.
    pub cos: f64,
    sinc: f64,
    dsinc: f64,
    versinc: f64,
    dversinc: f64,
}

impl Bend {
    /// The bend of angle `theta` \[rad\].
    #[inline]
    pub fn new(theta: f64) -> Bend {
        let (s, c) = theta.sin_cos();
        if theta.abs() < crate::tolerance::SERIES_SWITCH_RAD {
            let t2 = theta * theta;
            Bend {
                sin: s,
                cos: c,
                sinc: 1.0 - t2 / 6.0 * (1.0 - t2 / 20.0 * (1.0 - t2 / 42.0)),
                dsinc: theta * (-1.0 / 3.0 + t2 / 30.0 - t2 * t2 / 840.0),
                versinc: theta * (0.5 - t2 / 24.0 + t2 * t2 / 720.0 - t2 * t2 * t2 / 40320.0),
                dversinc: 0.5 - t2 / 8.0 + t2 * t2 / 144.0 - t2 * t2 * t2 / 5760.0,
            }
        } else {
            let one_minus_cos = if c > 0.0 { s * s / (1.0 + c) } else { 1.0 - c };
            let inv = 1.0 / theta;
            let inv2 = inv * inv;
            Bend {
                sin: s,
                cos: c,
                sinc: s * inv,
                dsinc: (theta * c - s) * inv2,
                versinc: one_minus_cos * inv,
                dversinc: (theta * s - one_minus_cos) * inv2,
            }
        }
    }

    /// Eqs. (20)–(21): top of a beam of length `l_mm` bent by θ at constant curvature
    /// `κ = θ/L` (Eq. 18), in the beam's base frame {0,j}, and its derivative in θ.
    ///
    /// ```text
    /// x_D = sin θ / κ = L sin θ / θ,   y_D = (1 − cos θ)/κ = L (1 − cos θ)/θ
    /// ```
    #[inline]
    pub fn beam_top(&self, l_mm: f64) -> (Point, Point) {
        (
            [l_mm * self.sinc, l_mm * self.versinc],
            [l_mm * self.dsinc, l_mm * self.dversinc],
        )
    }

    /// A point `(x, y)` of the tooth on top of the beam, given in the frame {1,j},
    /// expressed in {0,j} via Eq. (22), and its derivative in θ:
    /// `p = D(θ) + R(θ) (x, y)` (Eqs. 23, 40, 41).
    #[inline]
    pub fn tooth_point(&self, l_mm: f64, x: f64, y: f64) -> (Point, Point) {
        let (d, dd) = self.beam_top(l_mm);
        let (s, c) = (self.sin, self.cos);
        (
            [d[0] + c * x - s * y, d[1] + s * x + c * y],
            [dd[0] - s * x - c * y, dd[1] + c * x - s * y],
        )
    }

    /// Eq. (29) for this bend of angle `theta` (see [`next_frame`]).
    #[inline]
    pub fn next_frame(&self, l_mm: f64, h_mm: f64, theta: f64) -> Pose {
        let (d, _) = self.beam_top(l_mm);
        Pose::of_bend(
            self,
            theta,
            [d[0] + h_mm * self.cos, d[1] + h_mm * self.sin],
        )
    }
}

/// Eqs. (20)–(21): top of a beam of length `l_mm` bent by θ (see [`Bend::beam_top`]).
#[inline]
pub fn beam_top(l_mm: f64, theta: f64) -> (Point, Point) {
    Bend::new(theta).beam_top(l_mm)
}

/// A tooth point of {1,j} in {0,j} (see [`Bend::tooth_point`]; the tests' shorthand).
#[cfg(test)]
pub fn tooth_point(l_mm: f64, theta: f64, x: f64, y: f64) -> (Point, Point) {
    Bend::new(theta).tooth_point(l_mm, x, y)
}

/// A rigid planar transform: rotation by `angle` then translation by `origin`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// Orientation of the frame's x axis in the reference frame \[rad\].
    pub angle: f64,
    /// Origin of the frame in the reference frame \[mm\].
    pub origin: Point,
    cos: f64,
    sin: f64,
}

impl Pose {
    /// The identity (the base frame {0,n}).
    pub const IDENTITY: Pose = Pose {
        angle: 0.0,
        origin: [0.0, 0.0],
        cos: 1.0,
        sin: 0.0,
    };

    /// Pose of rotation `angle` and origin `origin`.
    pub fn new(angle: f64, origin: Point) -> Pose {
        let (sin, cos) = angle.sin_cos();
        Pose {
            angle,
            origin,
            cos,
            sin,
        }
    }

    /// Pose of the rotation of `bend` and origin `origin` (its sine and cosine reused).
    #[inline]
    pub fn of_bend(bend: &Bend, angle: f64, origin: Point) -> Pose {
        Pose {
            angle,
            origin,
            cos: bend.cos,
            sin: bend.sin,
        }
    }

    /// Map a point of this frame to the reference frame.
    #[inline]
    pub fn apply(&self, p: Point) -> Point {
        [
            self.origin[0] + self.cos * p[0] - self.sin * p[1],
            self.origin[1] + self.sin * p[0] + self.cos * p[1],
        ]
    }

    /// Compose: `self ∘ inner` (a frame given in this frame, mapped to the reference).
    pub fn then(&self, inner: &Pose) -> Pose {
        Pose::new(self.angle + inner.angle, self.apply(inner.origin))
    }

    /// [`Pose::then`] with the rotation's sine and cosine from the two frames' by the
    /// angle-sum identities instead of a `sin_cos` of the summed angle (they agree to a
    /// few units in the last place per frame composed).
    #[inline]
    pub fn then_by_products(&self, inner: &Pose) -> Pose {
        Pose {
            angle: self.angle + inner.angle,
            origin: self.apply(inner.origin),
            cos: self.cos * inner.cos - self.sin * inner.sin,
            sin: self.sin * inner.cos + self.cos * inner.sin,
        }
    }
}

/// Eq. (29): frame {0,j−1} (the base of the next distal beam) in frame {0,j}.
///
/// ```text
/// T = [R(θ_j) | D_j + h_j (cos θ_j, sin θ_j)]
/// ```
pub fn next_frame(l_mm: f64, h_mm: f64, theta: f64) -> Pose {
    Bend::new(theta).next_frame(l_mm, h_mm, theta)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn beam_top_is_an_arc_and_continuous_at_zero() {
        let l = 1.2;
        for &theta in &[1e-9, 1e-4, 9.99e-3, 1.0001e-2, 0.3, 1.5] {
            let (d, dd) = beam_top(l, theta);
            // Radius 1/κ = L/θ: |D − centre| = L/θ with centre (0, L/θ).
            let r = l / theta;
            assert_relative_eq!(
                (d[0].powi(2) + (d[1] - r).powi(2)).sqrt(),
                r,
                max_relative = 1e-9
            );
            let h = 1e-7;
            let (p, _) = beam_top(l, theta + h);
            let (m, _) = beam_top(l, theta - h);
            assert_relative_eq!(dd[0], (p[0] - m[0]) / (2.0 * h), epsilon = 1e-7);
            assert_relative_eq!(dd[1], (p[1] - m[1]) / (2.0 * h), epsilon = 1e-7);
        }
        assert_eq!(beam_top(l, 0.0).0, [l, 0.0]);
    }

    #[test]
    fn closed_tooth_corner_lies_above_the_beam_base() {
        // Eq. (28): at θ = L/l_c the corner (0, l_c) of {1,j} reaches x = 0.
        let (l, lc) = (1.14, 2.128);
        let (p, _) = tooth_point(l, l / lc, 0.0, lc);
        assert!(p[0].abs() < 1e-12, "{p:?}");
        assert_relative_eq!(p[1], lc, max_relative = 1e-12);
    }
}
