//! Plane geometry of the side profile: points, line and arc segments, sampling, and the
//! intersections the wire-compensation offsets need. Millimetres throughout.

/// A point (or vector) of the X–Y plane \[mm\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pt {
    /// X along the tube axis from the distal tip \[mm\].
    pub x: f64,
    /// Y across the tube from the beam-side wall \[mm\].
    pub y: f64,
}

impl Pt {
    /// A point.
    pub const fn new(x: f64, y: f64) -> Pt {
        Pt { x, y }
    }
    /// Vector sum.
    pub fn plus(self, o: Pt) -> Pt {
        Pt::new(self.x + o.x, self.y + o.y)
    }
    /// Vector difference.
    pub fn minus(self, o: Pt) -> Pt {
        Pt::new(self.x - o.x, self.y - o.y)
    }
    /// Scaled vector.
    pub fn scale(self, k: f64) -> Pt {
        Pt::new(self.x * k, self.y * k)
    }
    /// Dot product.
    pub fn dot(self, o: Pt) -> f64 {
        self.x * o.x + self.y * o.y
    }
    /// z of the cross product (positive when `o` is counter-clockwise of `self`).
    pub fn cross(self, o: Pt) -> f64 {
        self.x * o.y - self.y * o.x
    }
    /// Length.
    pub fn norm(self) -> f64 {
        self.x.hypot(self.y)
    }
    /// Distance to another point.
    pub fn dist(self, o: Pt) -> f64 {
        self.minus(o).norm()
    }
    /// The unit vector (the zero vector stays zero).
    pub fn unit(self) -> Pt {
        let n = self.norm();
        if n > 0.0 { self.scale(1.0 / n) } else { self }
    }
    /// Rotated by +90° (the left normal of a direction).
    pub fn left(self) -> Pt {
        Pt::new(-self.y, self.x)
    }
}

/// Direction of an arc.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Turn {
    /// Clockwise (G02).
    Cw,
    /// Counter-clockwise (G03).
    Ccw,
}

impl Turn {
    /// +1 for counter-clockwise, −1 for clockwise.
    pub fn sign(self) -> f64 {
        match self {
            Turn::Ccw => 1.0,
            Turn::Cw => -1.0,
        }
    }
}

/// A line or a circular arc (at most a full turn) from `from` to `to`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Segment {
    /// A straight line.
    Line {
        /// Start.
        from: Pt,
        /// End.
        to: Pt,
    },
    /// A circular arc about `centre`.
    Arc {
        /// Start (on the circle).
        from: Pt,
        /// End (on the circle).
        to: Pt,
        /// Centre.
        centre: Pt,
        /// Direction of travel.
        turn: Turn,
    },
}

impl Segment {
    /// A line.
    pub fn line(from: Pt, to: Pt) -> Segment {
        Segment::Line { from, to }
    }
    /// An arc.
    pub fn arc(from: Pt, to: Pt, centre: Pt, turn: Turn) -> Segment {
        Segment::Arc {
            from,
            to,
            centre,
            turn,
        }
    }
    /// Start point.
    pub fn start(&self) -> Pt {
        match *self {
            Segment::Line { from, .. } | Segment::Arc { from, .. } => from,
        }
    }
    /// End point.
    pub fn end(&self) -> Pt {
        match *self {
            Segment::Line { to, .. } | Segment::Arc { to, .. } => to,
        }
    }
    /// The same segment travelled the other way.
    pub fn reversed(&self) -> Segment {
        match *self {
            Segment::Line { from, to } => Segment::line(to, from),
            Segment::Arc {
                from,
                to,
                centre,
                turn,
            } => Segment::arc(
                to,
                from,
                centre,
                match turn {
                    Turn::Cw => Turn::Ccw,
                    Turn::Ccw => Turn::Cw,
                },
            ),
        }
    }
    /// Radius of an arc (mean of the start and end radii), `None` for a line.
    pub fn radius(&self) -> Option<f64> {
        match *self {
            Segment::Line { .. } => None,
            Segment::Arc {
                from, to, centre, ..
            } => Some(0.5 * (from.dist(centre) + to.dist(centre))),
        }
    }
    /// Swept angle of an arc in (0, 2π] (a closed arc is a full turn), 0 for a line.
    pub fn sweep_rad(&self) -> f64 {
        match *self {
            Segment::Line { .. } => 0.0,
            Segment::Arc {
                from,
                to,
                centre,
                turn,
            } => {
                let a0 = (from.y - centre.y).atan2(from.x - centre.x);
                let a1 = (to.y - centre.y).atan2(to.x - centre.x);
                let mut d = turn.sign() * (a1 - a0);
                while d <= 1e-12 {
                    d += std::f64::consts::TAU;
                }
                while d > std::f64::consts::TAU + 1e-12 {
                    d -= std::f64::consts::TAU;
                }
                d
            }
        }
    }
    /// Length along the segment.
    pub fn length(&self) -> f64 {
        match *self {
            Segment::Line { from, to } => from.dist(to),
            Segment::Arc { .. } => self.radius().unwrap_or(0.0) * self.sweep_rad(),
        }
    }
    /// The point at parameter `t` ∈ [0, 1] (by length).
    pub fn at(&self, t: f64) -> Pt {
        match *self {
            Segment::Line { from, to } => from.plus(to.minus(from).scale(t)),
            Segment::Arc {
                from, centre, turn, ..
            } => {
                let r = self.radius().unwrap_or(0.0);
                let a0 = (from.y - centre.y).atan2(from.x - centre.x);
                let a = a0 + turn.sign() * self.sweep_rad() * t;
                Pt::new(centre.x + r * a.cos(), centre.y + r * a.sin())
            }
        }
    }
    /// Unit tangent (direction of travel) at parameter `t`.
    pub fn tangent(&self, t: f64) -> Pt {
        match *self {
            Segment::Line { from, to } => to.minus(from).unit(),
            Segment::Arc { centre, turn, .. } => {
                let p = self.at(t);
                p.minus(centre).unit().left().scale(turn.sign())
            }
        }
    }
    /// Number of pieces `n` of [`Segment::sample`]: the points are `at(k / n)` for
    /// k = 0..=n, no further apart than `step_mm`.
    pub fn sample_count(&self, step_mm: f64) -> usize {
        ((self.length() / step_mm).ceil() as usize).max(1)
    }
    /// Points along the segment no further apart than `step_mm`, both ends included
    /// (1 + [`Segment::sample_count`] of them: bound the length before calling).
    pub fn sample(&self, step_mm: f64, out: &mut Vec<Pt>) {
        let n = self.sample_count(step_mm);
        for k in 0..=n {
            out.push(self.at(k as f64 / n as f64));
        }
    }
    /// Lowest Y reached along the segment.
    pub fn min_y(&self) -> f64 {
        let mut pts = Vec::new();
        self.extreme_points(&mut pts);
        pts.iter().map(|p| p.y).fold(f64::INFINITY, f64::min)
    }
    /// The ends plus, for an arc, the points where it passes its left, right, top or
    /// bottom extreme (the candidates of every bounding-box and extent computation).
    pub fn extreme_points(&self, out: &mut Vec<Pt>) {
        out.push(self.start());
        out.push(self.end());
        if let Segment::Arc {
            from, centre, turn, ..
        } = *self
        {
            let r = self.radius().unwrap_or(0.0);
            let a0 = (from.y - centre.y).atan2(from.x - centre.x);
            let sweep = self.sweep_rad();
            for k in 0..8 {
                let a = k as f64 * std::f64::consts::FRAC_PI_2 - 4.0 * std::f64::consts::PI;
                let rel = turn.sign() * (a - a0);
                if rel > 0.0 && rel < sweep {
                    out.push(Pt::new(centre.x + r * a.cos(), centre.y + r * a.sin()));
                }
            }
        }
    }
}

/// Points where two circles meet.
fn circle_circle(c0: Pt, r0: f64, c1: Pt, r1: f64) -> Vec<Pt> {
    let d = c0.dist(c1);
    if d < 1e-12 || d > r0 + r1 + 1e-9 || d < (r0 - r1).abs() - 1e-9 {
        return Vec::new();
    }
    let a = (r0 * r0 - r1 * r1 + d * d) / (2.0 * d);
    let h = (r0 * r0 - a * a).max(0.0).sqrt();
    let u = c1.minus(c0).scale(1.0 / d);
    let m = c0.plus(u.scale(a));
    vec![m.plus(u.left().scale(h)), m.minus(u.left().scale(h))]
}

/// Points where the infinite line through `p` along `dir` meets a circle.
fn line_circle(p: Pt, dir: Pt, c: Pt, r: f64) -> Vec<Pt> {
    let u = dir.unit();
    let f = p.minus(c);
    let b = f.dot(u);
    let disc = b * b - (f.dot(f) - r * r);
    if disc < -1e-12 {
        return Vec::new();
    }
    let s = disc.max(0.0).sqrt();
    vec![p.plus(u.scale(-b + s)), p.plus(u.scale(-b - s))]
}

/// The point where the carrier curves (infinite line, full circle) of two segments
/// meet, nearest to `near`; `None` if they do not meet.
pub fn carrier_intersection(a: &Segment, b: &Segment, near: Pt) -> Option<Pt> {
    let cands = match (*a, *b) {
        (Segment::Line { from: p, to: q }, Segment::Line { from: s, to: t }) => {
            let d1 = q.minus(p);
            let d2 = t.minus(s);
            let den = d1.cross(d2);
            if den.abs() < 1e-14 * d1.norm().max(1e-300) * d2.norm().max(1e-300) {
                return None;
            }
            let k = s.minus(p).cross(d2) / den;
            vec![p.plus(d1.scale(k))]
        }
        (Segment::Line { from, to }, arc @ Segment::Arc { centre, .. })
        | (arc @ Segment::Arc { centre, .. }, Segment::Line { from, to }) => {
            line_circle(from, to.minus(from), centre, arc.radius().unwrap_or(0.0))
        }
        (Segment::Arc { centre: c0, .. }, Segment::Arc { centre: c1, .. }) => {
            circle_circle(c0, a.radius().unwrap_or(0.0), c1, b.radius().unwrap_or(0.0))
        }
    };
    cands
        .into_iter()
        .min_by(|p, q| p.dist(near).total_cmp(&q.dist(near)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn quarter_arc_has_the_length_and_extremes_of_a_quarter_circle() {
        // Counter-clockwise from (1,0) to (0,1) about the origin.
        let a = Segment::arc(
            Pt::new(1.0, 0.0),
            Pt::new(0.0, 1.0),
            Pt::new(0.0, 0.0),
            Turn::Ccw,
        );
        assert_relative_eq!(a.length(), std::f64::consts::FRAC_PI_2, epsilon = 1e-12);
        let mid = a.at(0.5);
        assert_relative_eq!(mid.x, mid.y, epsilon = 1e-12);
        // Clockwise between the same points is three quarters, and passes the bottom.
        let b = Segment::arc(
            Pt::new(1.0, 0.0),
            Pt::new(0.0, 1.0),
            Pt::new(0.0, 0.0),
            Turn::Cw,
        );
        assert_relative_eq!(b.length(), 1.5 * std::f64::consts::PI, epsilon = 1e-12);
        assert_relative_eq!(b.min_y(), -1.0, epsilon = 1e-12);
        assert_relative_eq!(a.min_y(), 0.0, epsilon = 1e-12);
        // Tangent of the counter-clockwise arc at its start points along +y.
        let t = a.tangent(0.0);
        assert_relative_eq!(t.y, 1.0, epsilon = 1e-12);
    }

    #[test]
    fn carriers_meet_where_they_should() {
        let l1 = Segment::line(Pt::new(0.0, 0.0), Pt::new(1.0, 0.0));
        let l2 = Segment::line(Pt::new(2.0, -1.0), Pt::new(2.0, 1.0));
        let p = carrier_intersection(&l1, &l2, Pt::new(0.0, 0.0)).unwrap();
        assert_relative_eq!(p.x, 2.0, epsilon = 1e-12);
        assert_relative_eq!(p.y, 0.0, epsilon = 1e-12);
        let c = Segment::arc(
            Pt::new(3.0, 0.0),
            Pt::new(0.0, 3.0),
            Pt::new(0.0, 0.0),
            Turn::Ccw,
        );
        let q = carrier_intersection(&l2, &c, Pt::new(2.0, 2.0)).unwrap();
        assert_relative_eq!(q.x, 2.0, epsilon = 1e-12);
        assert_relative_eq!(q.y, 5f64.sqrt(), epsilon = 1e-12);
        assert!(
            carrier_intersection(&l1, &Segment::line(Pt::new(0.0, 1.0), Pt::new(1.0, 1.0)), q)
                .is_none()
        );
    }
}
