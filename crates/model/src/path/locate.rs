//! Force queries on a traced path: the equilibrium at a given tension inside a monotone
//! segment, by Newton on the natural system from a Hermite guess, with a bracketed
//! root on arclength as the fallback.

use crate::error::{ModelError, Result};
use crate::roots::{Bracket, brent};

use super::system::{Constraint, Continuation};
use super::{Crossing, Path, PathState};

impl Continuation<'_, '_> {
    /// The equilibrium at tension `target` at a crossing of the path.
    pub fn state_at(&mut self, path: &Path, c: Crossing, target: f64) -> Result<PathState> {
        match c {
            Crossing::Point(k) => Ok(PathState {
                f_app1_n: path.points[k].f_app1,
                theta: path.theta(k).to_vec(),
                closed: path.closed_at(k),
            }),
            Crossing::Tail => {
                let k = path.points.len() - 1;
                let closed = path.closed_at(k);
                let theta = path.theta(k);
                // Every notch closed: F_t = F_app1 E_n with fixed angles (the evaluation
                // at the last point is kept for the next state on the tail).
                let f_app1_n = self.load_tail(theta, target);
                Ok(PathState {
                    f_app1_n,
                    theta: theta.to_vec(),
                    closed,
                })
            }
            Crossing::Segment(k) => {
                self.with_query(|c, bufs| c.state_in_segment(path, k, target, bufs))
            }
        }
    }

    /// Run `f` with the workspace's scratch vectors (no allocation on the query path).
    fn with_query<R>(&mut self, f: impl FnOnce(&mut Self, &mut [Vec<f64>; 4]) -> R) -> R {
        let mut bufs = std::mem::take(&mut self.query);
        let r = f(self, &mut bufs);
        self.query = bufs;
        r
    }

    /// The equilibrium at arclength `sigma = w·h` of a segment with ends `(ya, ta, yb, tb)`:
    /// the Hermite guess corrected onto the curve with the segment's arclength constraint.
    fn on_arc(&mut self, ends: Ends<'_>, h: f64, w: f64, sigma: f64, y: &mut [f64]) -> Result<()> {
        let (ya, ta, yb, tb) = ends;
        hermite(ya, ta, yb, tb, h, w, y);
        self.pin_closed(y);
        self.correct(
            y,
            Constraint::Arc {
                t: ta,
                y0: ya,
                sigma,
            },
        )?;
        Ok(())
    }

    /// The located state of scaled coordinates `y` on a segment with closed set `closed`.
    fn path_state(&self, y: &[f64], closed: u64) -> PathState {
        PathState {
            f_app1_n: y[0] * self.f_scale,
            theta: y[1..].to_vec(),
            closed,
        }
    }

    fn state_in_segment(
        &mut self,
        path: &Path,
        k: usize,
        target: f64,
        bufs: &mut [Vec<f64>; 4],
    ) -> Result<PathState> {
        let dim = self.n + 1;
        let [ya, yb, y, natural] = bufs;
        let seg = path.segs[k];
        let (ta, tb) = self.segment_ends(path, k, ya, yb);
        let (fa, fb) = (path.points[k].f_t, path.points[k + 1].f_t);
        let h = seg.h;
        if !(h > 0.0) || fa == fb {
            // A segment of no length or no change of tension (two events at one point,
            // e.g. a fold pair where the tension only touches a level): its end.
            return Ok(end_state(path, k + 1));
        }
        // Guess by cubic Hermite interpolation at the σ where the cubic of F_t(σ) through
        // the ends' tensions and rates meets the target.
        let [ra, rb] = seg.rates;
        let w = tension_inverse((fa, h * ra), (fb, h * rb * end_slope_scale(ta, tb)), target);
        hermite(ya, ta, yb, tb, h, w, y);
        self.pin_closed(y);
        // First from the guess corrected by the queries before it on this segment, then
        // (none stored, or that failed) from the plain guess; either must come back inside
        // the segment near the plain guess.
        natural.copy_from_slice(y);
        let corrected = self
            .recent
            .as_ref()
            .is_some_and(|r| r.correct_guess(path, k, w, natural));
        if corrected {
            self.pin_closed(natural);
        }
        let converges = |c: &mut Self, from: &mut [f64]| {
            c.correct(from, Constraint::Tension { target }).is_ok()
                && inside_segment(ta, ya, y, from, h)
        };
        let mut good = converges(self, natural);
        if !good && corrected {
            natural.copy_from_slice(y);
            good = converges(self, natural);
        }
        if good {
            if let Some(r) = self.recent.as_mut() {
                r.record(path, k, w, y, natural);
            }
            y.copy_from_slice(natural);
        } else {
            // Bracketed root of F_t(σ) − target on the monotone segment.
            let ends = (&ya[..], ta, &yb[..], tb);
            let mut yy = vec![0.0; dim];
            let sigma = brent(
                |sig| {
                    self.on_arc(ends, h, sig / h, sig, &mut yy)?;
                    self.load(&yy);
                    Ok::<f64, ModelError>(self.ev.tension() - target)
                },
                Bracket::new(0.0, fa - target, h, fb - target),
                1e-15 * h.max(1e-9),
                200,
            )?;
            self.on_arc(ends, h, sigma / h, sigma, y)?;
            // Polish the tension with the natural system from there.
            let mut polished = y.to_vec();
            if self
                .correct(&mut polished, Constraint::Tension { target })
                .is_ok()
                && distance(&polished, y) < polish_reach(y)
            {
                y.copy_from_slice(&polished);
            }
        }
        Ok(self.path_state(y, seg.closed))
    }
}

/// Largest move of the tension polish from the arclength solution (scaled units), absolute
/// floor; relative to `|y|∞` where that is larger (it decides above `|y|∞ = 10`).
const POLISH_REACH: f64 = 1e-6;
/// Largest move of the tension polish relative to `|y|∞`.
const POLISH_REACH_REL: f64 = 1e-7;

/// Width in the segment's arclength parameter at which the search for the largest angle
/// on a segment stops (Θ is flat there: the top is then known to ~10⁻¹² of the hump).
const HUMP_SEARCH: f64 = 1e-6;

/// How far the natural system's polish may move an arclength solution `y`.
fn polish_reach(y: &[f64]) -> f64 {
    let size = y.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    POLISH_REACH.max(POLISH_REACH_REL * size)
}

/// The stored point k as a located state.
fn end_state(path: &Path, k: usize) -> PathState {
    PathState {
        f_app1_n: path.points[k].f_app1,
        theta: path.theta(k).to_vec(),
        closed: path.closed_at(k),
    }
}

/// Where a state is given by its slot in a segment: the end points and end tangents.
type Ends<'a> = (&'a [f64], &'a [f64], &'a [f64], &'a [f64]);

/// Euclidean distance of two states.
pub(super) fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// True when the Newton solution `natural` from the guess `y` lies within the segment
/// (arclength 0 ≤ σ ≤ h along the start tangent `ta` from `ya`) and near its guess: the
/// natural system converged to this segment's point, not to another part of the curve.
fn inside_segment(ta: &[f64], ya: &[f64], y: &[f64], natural: &[f64], h: f64) -> bool {
    let sig: f64 = ta
        .iter()
        .zip(natural)
        .zip(ya)
        .map(|((t, n), a)| t * (n - a))
        .sum();
    sig >= -1e-9 * h.max(1e-9)
        && sig <= h * (1.0 + 1e-9)
        && distance(natural, y) <= 0.5 * h.max(1e-12) + 1e-12
}

impl Continuation<'_, '_> {
    /// The equilibrium inside segment `k` of `path` whose total angle `Θ = Σ θ_j` equals
    /// `target_rad` (the caller picks a segment whose ends bracket it): Newton on the
    /// system closed by `Σ θ_j = target` from a Hermite guess, with a bracketed root on
    /// arclength as the fallback.
    pub fn state_at_angle(&mut self, path: &Path, k: usize, target_rad: f64) -> Result<PathState> {
        self.with_query(|c, bufs| c.angle_in_segment(path, k, target_rad, bufs))
    }

    fn angle_in_segment(
        &mut self,
        path: &Path,
        k: usize,
        target: f64,
        bufs: &mut [Vec<f64>; 4],
    ) -> Result<PathState> {
        let dim = self.n + 1;
        let [ya, yb, y, sum] = bufs;
        let seg = path.segs[k];
        let (ta, tb) = self.segment_ends(path, k, ya, yb);
        let (pa, pb): (f64, f64) = (ya[1..].iter().sum(), yb[1..].iter().sum());
        let h = seg.h;
        if !(h > 0.0) || pa == pb {
            return Ok(end_state(path, k + 1));
        }
        // Σ θ_j = target is the arclength constraint with t = (0, 1, …, 1), y0 = 0.
        sum[0] = 0.0;
        sum[1..].iter_mut().for_each(|v| *v = 1.0);
        let zeros = vec![0.0; dim];
        let w = ((target - pa) / (pb - pa)).clamp(0.0, 1.0);
        hermite(ya, ta, yb, tb, h, w, y);
        self.pin_closed(y);
        let angle = Constraint::Arc {
            t: sum,
            y0: &zeros,
            sigma: target,
        };
        let mut natural = y.clone();
        let good =
            self.correct(&mut natural, angle).is_ok() && inside_segment(ta, ya, y, &natural, h);
        if good {
            y.copy_from_slice(&natural);
        } else {
            let ends = (&ya[..], ta, &yb[..], tb);
            let mut yy = vec![0.0; dim];
            let sigma = brent(
                |sig| {
                    self.on_arc(ends, h, sig / h, sig, &mut yy)?;
                    Ok::<f64, ModelError>(yy[1..].iter().sum::<f64>() - target)
                },
                Bracket::new(0.0, pa - target, h, pb - target),
                1e-15 * h.max(1e-9),
                200,
            )?;
            self.on_arc(ends, h, sigma / h, sigma, y)?;
        }
        Ok(self.path_state(y, seg.closed))
    }

    /// The equilibrium inside segment `k` of `path` where the total angle `Θ = Σ θ_j`
    /// first rises to `target_rad` though both ends of the segment lie below it: a hump
    /// of Θ between two stored points (Θ falls again along the loading path where a
    /// notch closes while the tension rises, and can peak inside one step). None when the
    /// segment stays below the target.
    ///
    /// The cubic Hermite of Θ(σ) through the ends' angles and rates shows where the
    /// segment may peak; only where that peak comes within its own height above the
    /// higher end of the target is the segment searched: golden section on the exact
    /// equilibria for its largest Θ (stopped at the first one past the target), then
    /// Brent's method on the arclength for the crossing below it, polished with
    /// `Σ θ_j = target`.
    pub fn angle_crossing_inside(
        &mut self,
        path: &Path,
        k: usize,
        target_rad: f64,
    ) -> Result<Option<PathState>> {
        let dim = self.n + 1;
        let h = path.segs[k].h;
        let (pa, pb) = (path.total_angle(k), path.total_angle(k + 1));
        if !(h > 0.0) || pa >= target_rad || pb >= target_rad {
            return Ok(None);
        }
        let (ta, tb) = (
            &path.tan_a[k * dim..(k + 1) * dim],
            &path.tan_b[k * dim..(k + 1) * dim],
        );
        let da = h * ta[1..].iter().sum::<f64>();
        let db = h * tb[1..].iter().sum::<f64>() * end_slope_scale(ta, tb);
        let Some(cubic_top) = cubic_peak(pa, da, pb, db) else {
            return Ok(None);
        };
        let high_end = pa.max(pb);
        if !(cubic_top > high_end) || cubic_top + (cubic_top - high_end) < target_rad {
            return Ok(None);
        }
        // Golden section for the largest Θ on the segment, until a point reaches the target.
        let angle_at = |c: &mut Self, w: f64| -> Result<f64> {
            Ok(c.point_on_segment(path, k, w)?.theta.iter().sum::<f64>())
        };
        let (w_hit, angle_hit) = crate::roots::golden_max(
            |w| angle_at(self, w),
            (0.0, 1.0),
            HUMP_SEARCH,
            |angle| angle >= target_rad,
        )?;
        if angle_hit < target_rad {
            return Ok(None);
        }
        let w = brent(
            |w| Ok::<f64, ModelError>(angle_at(self, w)? - target_rad),
            Bracket::new(0.0, pa - target_rad, w_hit, angle_hit - target_rad),
            crate::tolerance::SEGMENT_ROOT,
            200,
        )?;
        let state = self.point_on_segment(path, k, w)?;
        // Polish the angle with Σ θ_j = target (the arclength constraint with
        // t = (0, 1, …, 1), y0 = 0) where that stays at this point.
        let mut y = vec![0.0; dim];
        y[0] = state.f_app1_n / self.f_scale;
        y[1..].copy_from_slice(&state.theta);
        let mut polished = y.clone();
        let mut sum = vec![1.0; dim];
        sum[0] = 0.0;
        let zeros = vec![0.0; dim];
        let angle = Constraint::Arc {
            t: &sum,
            y0: &zeros,
            sigma: target_rad,
        };
        if self.correct(&mut polished, angle).is_ok() && distance(&polished, &y) < polish_reach(&y)
        {
            y = polished;
        }
        Ok(Some(self.path_state(&y, path.segs[k].closed)))
    }

    /// The exact equilibrium of segment `k` of `path` at `w ∈ [0, 1]` of its arclength
    /// parameter: the Hermite guess corrected onto the curve with the segment's
    /// arclength constraint (for searches along the path, e.g. the largest lateral reach).
    pub fn point_on_segment(&mut self, path: &Path, k: usize, w: f64) -> Result<PathState> {
        self.with_query(|c, bufs| {
            let [ya, yb, y, _] = bufs;
            let seg = path.segs[k];
            let (ta, tb) = c.segment_ends(path, k, ya, yb);
            let h = seg.h;
            if !(h > 0.0) {
                return Ok(end_state(path, k + 1));
            }
            let w = w.clamp(0.0, 1.0);
            c.on_arc((&ya[..], ta, &yb[..], tb), h, w, w * h, y)?;
            Ok(c.path_state(y, seg.closed))
        })
    }

    /// Tension `F_t` of a located state \[N\].
    pub fn tension_of(&mut self, s: &PathState) -> f64 {
        self.chain.eval(s.f_app1_n, &s.theta, &mut self.ev);
        self.ev.tension()
    }
}

impl Continuation<'_, '_> {
    /// Set up segment k of `path`: its closed set as the system, its end points into `ya`,
    /// `yb` (scaled), and its end tangents.
    fn segment_ends<'p>(
        &mut self,
        path: &'p Path,
        k: usize,
        ya: &mut [f64],
        yb: &mut [f64],
    ) -> (&'p [f64], &'p [f64]) {
        let dim = self.n + 1;
        self.set_closed(path.segs[k].closed);
        ya[0] = path.points[k].f_app1 / self.f_scale;
        ya[1..].copy_from_slice(path.theta(k));
        yb[0] = path.points[k + 1].f_app1 / self.f_scale;
        yb[1..].copy_from_slice(path.theta(k + 1));
        (
            &path.tan_a[k * dim..(k + 1) * dim],
            &path.tan_b[k * dim..(k + 1) * dim],
        )
    }
}

/// Where on [0, 1] the cubic Hermite of end values and slopes (per unit of the interval)
/// `(fa, da)`, `(fb, db)` equals `target`, `fa ≤ target ≤ fb` or the reverse: Newton's
/// method from the linear inverse interpolation, kept inside the bracket by bisection
/// (the linear value where the cubic is of no use, e.g. non-finite slopes). A guess only:
/// the query corrects it onto the curve.
pub(super) fn tension_inverse((fa, da): (f64, f64), (fb, db): (f64, f64), target: f64) -> f64 {
    let linear = ((target - fa) / (fb - fa)).clamp(0.0, 1.0);
    if !(da.is_finite() && db.is_finite() && linear.is_finite()) {
        return linear;
    }
    let rising = fb > fa;
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    let mut w = linear;
    for _ in 0..30 {
        let g = hermite_cubic(fa, da, fb, db, w) - target;
        if g.abs() <= 1e-15 * (fa.abs() + fb.abs()) {
            return w;
        }
        let slope = hermite_slope_at(fa, da, fb, db, w);
        if (g < 0.0) == rising {
            lo = w;
        } else {
            hi = w;
        }
        let next = w - g / slope;
        let next = if next > lo && next < hi && next.is_finite() {
            next
        } else {
            0.5 * (lo + hi)
        };
        if (next - w).abs() <= 1e-14 {
            return next;
        }
        w = next;
    }
    w
}

/// The largest value of the cubic Hermite of end values and slopes (per unit of the
/// interval) `(a, da)`, `(b, db)` at a local maximum inside (0, 1); None without one.
fn cubic_peak(a: f64, da: f64, b: f64, db: f64) -> Option<f64> {
    let [p, q, _] = hermite_slope(a, da, b, db);
    // A maximum where the slope falls through zero (2 p w + q < 0).
    hermite_stationary(a, da, b, db)
        .into_iter()
        .flatten()
        .filter(|&w| 2.0 * p * w + q < 0.0)
        .map(|w| hermite_cubic(a, da, b, db, w))
        .reduce(f64::max)
}

/// The factor on the end tangent `t_b` that makes it a slope `dy/dσ` along the segment
/// started with `t_a`: `1 / (t_a · t_b)` (0 where the tangents are nearly orthogonal).
pub(super) fn end_slope_scale(ta: &[f64], tb: &[f64]) -> f64 {
    let dot: f64 = ta.iter().zip(tb).map(|(a, b)| a * b).sum();
    if dot.abs() > 1e-3 { 1.0 / dot } else { 0.0 }
}

/// The cubic Hermite basis at `w ∈ [0, 1]`: weights of the start value, the start
/// slope (× h), the end value and the end slope (× h).
pub(super) fn hermite_weights(w: f64) -> [f64; 4] {
    let (w2, w3) = (w * w, w * w * w);
    [
        2.0 * w3 - 3.0 * w2 + 1.0,
        w3 - 2.0 * w2 + w,
        -2.0 * w3 + 3.0 * w2,
        w3 - w2,
    ]
}

/// The cubic Hermite polynomial with end values `a`, `b` and end slopes (per unit of the
/// interval) `da`, `db`, at `w`.
pub(super) fn hermite_cubic(a: f64, da: f64, b: f64, db: f64, w: f64) -> f64 {
    let [h00, h10, h01, h11] = hermite_weights(w);
    h00 * a + h10 * da + h01 * b + h11 * db
}

/// The derivative d/dw of [`hermite_cubic`] as the coefficients `[A, B, C]` of
/// `A w² + B w + C`: `A = 6 (a − b) + 3 (da + db)`, `B = −6 (a − b) − 4 da − 2 db`, `C = da`.
pub(super) fn hermite_slope(a: f64, da: f64, b: f64, db: f64) -> [f64; 3] {
    [
        6.0 * (a - b) + 3.0 * (da + db),
        -6.0 * (a - b) - 4.0 * da - 2.0 * db,
        da,
    ]
}

/// Where the cubic Hermite polynomial with end values `a`, `b` and end slopes (per unit of
/// the interval) `da`, `db` is stationary inside (0, 1): the roots there of its derivative
/// `A w² + B w + C` ([`hermite_slope`]), from the stable pair `q / A`, `C / q` with
/// `q = −(B + sign(B) √disc) / 2` (the one root `−C / B` where `|A|` is below 10⁻¹² of
/// `|B| + |C|`).
pub(super) fn hermite_stationary(a: f64, da: f64, b: f64, db: f64) -> [Option<f64>; 2] {
    let [qa, qb, qc] = hermite_slope(a, da, b, db);
    let inside = |w: f64| (w > 0.0 && w < 1.0).then_some(w);
    if qa.abs() <= 1e-12 * (qb.abs() + qc.abs()) {
        return [inside(-qc / qb), None];
    }
    let disc = qb * qb - 4.0 * qa * qc;
    if !(disc >= 0.0) {
        return [None, None];
    }
    let q = -0.5 * (qb + disc.sqrt().copysign(qb));
    [inside(q / qa), if q != 0.0 { inside(qc / q) } else { None }]
}

/// The derivative d/dw of [`hermite_cubic`] at `w` (the polynomial of
/// [`hermite_slope`], summed by the basis' derivatives).
pub(super) fn hermite_slope_at(a: f64, da: f64, b: f64, db: f64, w: f64) -> f64 {
    (6.0 * w * w - 6.0 * w) * (a - b)
        + (3.0 * w * w - 4.0 * w + 1.0) * da
        + (3.0 * w * w - 2.0 * w) * db
}

/// Cubic Hermite interpolation of the segment at `w = σ/h ∈ [0, 1]`, with end slopes
/// `dy/dσ = t_a` at a and `t_b / (t_a · t_b)` at b.
pub(super) fn hermite(
    ya: &[f64],
    ta: &[f64],
    yb: &[f64],
    tb: &[f64],
    h: f64,
    w: f64,
    out: &mut [f64],
) {
    let scale_b = end_slope_scale(ta, tb);
    let [h00, h10, h01, h11] = hermite_weights(w);
    for i in 0..ya.len() {
        out[i] = h00 * ya[i] + h10 * h * ta[i] + h01 * yb[i] + h11 * h * tb[i] * scale_b;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The cubic's interior maximum: symmetric slopes ±1 from 0 to 0 peak at w = ½ with
    /// ¼; a cubic rising through both ends has none; one falling from its start has none
    /// inside; a peak found on a sampled cubic matches the formula.
    #[test]
    fn the_cubic_peak_is_its_largest_interior_value() {
        assert!((cubic_peak(0.0, 1.0, 0.0, -1.0).unwrap() - 0.25).abs() < 1e-15);
        assert!(cubic_peak(0.0, 1.0, 1.0, 1.0).is_none());
        assert!(cubic_peak(1.0, -1.0, 0.0, -1.0).is_none());
        for (a, da, b, db) in [
            (0.3, 2.0, 0.1, -0.5),
            (1.0, 0.2, 0.0, -3.0),
            (0.0, 0.5, 0.4, -0.1),
        ] {
            let sampled = (1..10_000)
                .map(|i| hermite_cubic(a, da, b, db, i as f64 / 10_000.0))
                .fold(f64::NEG_INFINITY, f64::max);
            let peak = cubic_peak(a, da, b, db).unwrap();
            assert!(
                peak >= sampled - 1e-12 && peak - sampled < 1e-7,
                "{peak} vs {sampled}"
            );
        }
    }
}
