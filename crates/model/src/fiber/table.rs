//! The fiber law tabulated once per notch: cubic Hermite interpolation of `M(κ)` and
//! `u_n(κ)` between nodes where the law is evaluated exactly (with its exact derivatives),
//! the nodes placed by bisection until the interpolant matches the law at every
//! interval's midpoint. The solver's hot path then costs a binary search and a cubic.
//! Outside the table the law is integrated directly.

use super::law::{FiberLaw, FiberPoint};
use super::stress::Reversal;
use crate::error::{ModelError, Result};

/// Interpolation error allowed at a midpoint, relative to the largest |M| of the table.
pub const TABLE_TOL_MOMENT: f64 = 1e-8;
/// Interpolation error of the neutral axis allowed at a midpoint, relative to R_o (the
/// axis is reported, not solved for).
pub const TABLE_TOL_AXIS: f64 = 1e-7;
/// Initial intervals of a table, before refinement.
const INITIAL_INTERVALS: usize = 12;
/// Deepest bisection of an interval.
const MAX_DEPTH: u32 = 40;

/// Nodes over `[κ_0, κ_last]` with values and slopes of M and u_n.
#[derive(Debug, Clone, PartialEq)]
struct Hermite {
    kappa: Vec<f64>,
    inv_h: Vec<f64>,
    m: Vec<f64>,
    dm: Vec<f64>,
    u: Vec<f64>,
    du: Vec<f64>,
}

/// Cubic Hermite on one interval: value and derivative at `t ∈ [0, 1]`.
#[inline]
fn cubic(f0: f64, d0: f64, f1: f64, d1: f64, h: f64, inv_h: f64, t: f64) -> (f64, f64) {
    let t2 = t * t;
    let t3 = t2 * t;
    let h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
    let h10 = t3 - 2.0 * t2 + t;
    let h01 = -2.0 * t3 + 3.0 * t2;
    let h11 = t3 - t2;
    let value = h00 * f0 + h10 * h * d0 + h01 * f1 + h11 * h * d1;
    let g00 = 6.0 * t2 - 6.0 * t;
    let g10 = 3.0 * t2 - 4.0 * t + 1.0;
    let g01 = -g00;
    let g11 = 3.0 * t2 - 2.0 * t;
    let slope = (g00 * f0 + g01 * f1) * inv_h + g10 * d0 + g11 * d1;
    (value, slope)
}

fn predict(a: &FiberPoint, b: &FiberPoint, k: f64) -> (f64, f64) {
    let h = b.kappa_per_mm - a.kappa_per_mm;
    let t = (k - a.kappa_per_mm) / h;
    let (m, _) = cubic(
        a.moment_nmm,
        a.stiffness_nmm2,
        b.moment_nmm,
        b.stiffness_nmm2,
        h,
        1.0 / h,
        t,
    );
    let (u, _) = cubic(
        a.neutral_axis_mm,
        a.dneutral_mm2,
        b.neutral_axis_mm,
        b.dneutral_mm2,
        h,
        1.0 / h,
        t,
    );
    (m, u)
}

impl Hermite {
    fn from_points(points: &[FiberPoint]) -> Hermite {
        let kappa: Vec<f64> = points.iter().map(|p| p.kappa_per_mm).collect();
        Hermite {
            inv_h: kappa.windows(2).map(|w| 1.0 / (w[1] - w[0])).collect(),
            kappa,
            m: points.iter().map(|p| p.moment_nmm).collect(),
            dm: points.iter().map(|p| p.stiffness_nmm2).collect(),
            u: points.iter().map(|p| p.neutral_axis_mm).collect(),
            du: points.iter().map(|p| p.dneutral_mm2).collect(),
        }
    }

    #[inline]
    fn covers(&self, k: f64) -> bool {
        k >= self.kappa[0] && k <= self.kappa[self.kappa.len() - 1]
    }

    #[inline]
    fn interval(&self, k: f64) -> usize {
        let n = self.kappa.len();
        self.kappa[..n - 1]
            .partition_point(|&x| x <= k)
            .saturating_sub(1)
            .min(n - 2)
    }

    /// The interpolant of values `f` with slopes `d` at a covered κ, and its derivative.
    #[inline]
    fn eval(&self, f: &[f64], d: &[f64], k: f64) -> (f64, f64) {
        let i = self.interval(k);
        let (inv_h, h) = (self.inv_h[i], self.kappa[i + 1] - self.kappa[i]);
        let t = (k - self.kappa[i]) * inv_h;
        cubic(f[i], d[i], f[i + 1], d[i + 1], h, inv_h, t)
    }

    /// `(M, dM/dκ)` at a covered κ.
    #[inline]
    fn moment(&self, k: f64) -> (f64, f64) {
        self.eval(&self.m, &self.dm, k)
    }

    /// u_n at a covered κ.
    fn axis(&self, k: f64) -> f64 {
        self.eval(&self.u, &self.du, k).0
    }
}

/// Curvatures in `(a, b)` where an extreme fibre of the section reaches a knot of its law
/// (the loading law's kinks: its second derivative jumps there), by Newton on
/// `κ (R_o − u_n(κ)) = ε_k` (tension, κ > 0) or `κ (u_n − u_min) = ε_k` (compression), and
/// mirrored for κ < 0.
fn kinks(law: &FiberLaw, a: f64, b: f64) -> Vec<f64> {
    let (u_min, r_o) = law.range_mm();
    let (tension, compression) = law.knot_strains();
    let mut out = Vec::new();
    let sign = if b > 0.0 { 1.0 } else { -1.0 };
    // (knot strain, fibre: true = the beam side u = R_o).
    let targets = tension
        .iter()
        .map(|&e| (e, sign > 0.0))
        .chain(compression.iter().map(|&e| (e, sign < 0.0)));
    for (eps, beam_side) in targets {
        let peak = |p: &FiberPoint| {
            let arm = if beam_side {
                r_o - p.neutral_axis_mm
            } else {
                p.neutral_axis_mm - u_min
            };
            let darm = if beam_side {
                -p.dneutral_mm2
            } else {
                p.dneutral_mm2
            };
            // g = |κ| arm − ε,  dg/dκ = sign (arm + κ darm)
            (
                p.kappa_per_mm.abs() * arm - eps,
                sign * arm + p.kappa_per_mm.abs() * darm,
            )
        };
        let arm0 = if beam_side { r_o } else { -u_min }
            + if beam_side { -1.0 } else { 1.0 } * 0.5 * (u_min + r_o);
        let mut k = sign * eps / arm0.max(1e-9);
        let mut found = None;
        for _ in 0..30 {
            if !(k.abs() > 0.0 && k > a.min(b) - (b - a).abs() && k < a.max(b) + (b - a).abs()) {
                break;
            }
            let Ok(p) = law.at(k, None) else { break };
            let (g, dg) = peak(&p);
            if dg == 0.0 {
                break;
            }
            let next = k - g / dg;
            if (next - k).abs() <= 1e-13 * k.abs() {
                found = Some(next);
                break;
            }
            k = next;
        }
        if let Some(k) = found.filter(|&k| k > a && k < b) {
            out.push(k);
        }
    }
    out.sort_by(f64::total_cmp);
    out.dedup_by(|x, y| (*x - *y).abs() <= 1e-9 * (b - a));
    out
}

/// Build the nodes of `[a, b]` (a < b): uniform ones, the loading law's kinks, then
/// refinement.
fn build(law: &FiberLaw, rev: Option<Reversal>, a: f64, b: f64, r_o: f64) -> Result<Hermite> {
    let mut xs: Vec<f64> = (0..=INITIAL_INTERVALS)
        .map(|k| {
            if k == INITIAL_INTERVALS {
                b
            } else {
                a + (b - a) * k as f64 / INITIAL_INTERVALS as f64
            }
        })
        .collect();
    if rev.is_none() {
        xs.extend(kinks(law, a, b));
        xs.sort_by(f64::total_cmp);
        xs.dedup();
    }
    let mut first: Vec<FiberPoint> = Vec::with_capacity(xs.len());
    for &x in &xs {
        let p = match first.last() {
            Some(prev) => law.at_from(x, rev, prev.neutral_axis_mm)?,
            None => law.at(x, rev)?,
        };
        first.push(p);
    }
    let scale = first
        .iter()
        .map(|p| p.moment_nmm.abs())
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    let (tol_m, tol_u) = (TABLE_TOL_MOMENT * scale, TABLE_TOL_AXIS * r_o);
    let mut out = Vec::with_capacity(4 * first.len());
    out.push(first[0]);
    // Depth-first over the intervals, left to right, so that `out` stays sorted. An
    // interval is kept when the interpolant from its ends matches the law at its midpoint;
    // otherwise the midpoint becomes a node and both halves are checked.
    let mut stack: Vec<(FiberPoint, FiberPoint, u32)> = Vec::new();
    first.reverse();
    let mut left = first.pop().expect("at least two nodes");
    while let Some(right) = first.pop() {
        stack.push((left, right, 0));
        while let Some((p, q, depth)) = stack.pop() {
            let mid = 0.5 * (p.kappa_per_mm + q.kappa_per_mm);
            if depth >= MAX_DEPTH || mid <= p.kappa_per_mm || mid >= q.kappa_per_mm {
                out.push(q);
                continue;
            }
            let (m, u) = predict(&p, &q, mid);
            let exact = law.at_from(mid, rev, u)?;
            let good =
                (m - exact.moment_nmm).abs() <= tol_m && (u - exact.neutral_axis_mm).abs() <= tol_u;
            if good {
                out.push(q);
            } else {
                // Right half first on the stack: the left one is processed next.
                stack.push((exact, q, depth + 1));
                stack.push((p, exact, depth + 1));
            }
        }
        left = right;
    }
    if out
        .windows(2)
        .any(|w| !(w[1].kappa_per_mm > w[0].kappa_per_mm))
    {
        return Err(ModelError::unconverged(format!(
            "fiber table over [{a:.6e}, {b:.6e}] 1/mm: nodes out of order"
        )));
    }
    Ok(Hermite::from_points(&out))
}

/// The moment–curvature law of one notch, tabulated: loading over `[κ_neg, κ_pos]`, or
/// unloading from a reversal over `[0, κ_bu]`.
#[derive(Debug, Clone, PartialEq)]
pub struct FiberTable {
    law: FiberLaw,
    rev: Option<Reversal>,
    pos: Hermite,
    neg: Option<Hermite>,
}

impl FiberTable {
    /// The loading law tabulated over `[0, kappa_pos]`, and over `[−kappa_neg, 0]` when
    /// `kappa_neg > 0` (beams that bend backwards under an external load).
    pub fn loading(law: FiberLaw, kappa_pos: f64, kappa_neg: f64) -> Result<FiberTable> {
        let r_o = law.range_mm().1;
        let pos = build(&law, None, 0.0, kappa_pos, r_o)?;
        let neg = if kappa_neg > 0.0 {
            Some(build(&law, None, -kappa_neg, 0.0, r_o)?)
        } else {
            None
        };
        Ok(FiberTable {
            law,
            rev: None,
            pos,
            neg,
        })
    }

    /// The unloading law from `rev` tabulated over `[0, κ_bu]`, its value at κ_bu set to
    /// `m_at_reversal` (the loading table's value there, which the exact law equals to the
    /// table tolerance) so that loading and unloading join continuously.
    pub fn unloading(law: FiberLaw, rev: Reversal, m_at_reversal: f64) -> Result<FiberTable> {
        let r_o = law.range_mm().1;
        let mut pos = build(&law, Some(rev), 0.0, rev.kappa_per_mm, r_o)?;
        let last = pos.m.len() - 1;
        pos.m[last] = m_at_reversal;
        Ok(FiberTable {
            law,
            rev: Some(rev),
            pos,
            neg: None,
        })
    }

    /// The law it tabulates.
    pub fn law(&self) -> &FiberLaw {
        &self.law
    }

    /// Nodes of the table.
    pub fn nodes(&self) -> usize {
        self.pos.kappa.len() + self.neg.as_ref().map_or(0, |h| h.kappa.len())
    }

    /// Curvatures of the nodes (positive side) \[1/mm\].
    pub fn node_curvatures(&self) -> &[f64] {
        &self.pos.kappa
    }

    /// Upper end of the tabulated curvatures \[1/mm\].
    pub fn kappa_max(&self) -> f64 {
        self.pos.kappa[self.pos.kappa.len() - 1]
    }

    fn part(&self, k: f64) -> Option<&Hermite> {
        if self.pos.covers(k) {
            Some(&self.pos)
        } else {
            self.neg.as_ref().filter(|h| h.covers(k))
        }
    }

    /// `(M, dM/dκ)` at elastic curvature κ \[N·mm, N·mm²\]: the interpolant inside the
    /// table, the law integrated directly outside it.
    #[inline]
    pub fn moment(&self, k: f64) -> (f64, f64) {
        match self.part(k) {
            Some(h) => h.moment(k),
            None => self
                .direct(k)
                .map_or((f64::NAN, f64::NAN), |p| (p.moment_nmm, p.stiffness_nmm2)),
        }
    }

    /// Neutral axis u_n at elastic curvature κ \[mm\].
    pub fn neutral_axis_mm(&self, k: f64) -> f64 {
        match self.part(k) {
            Some(h) => h.axis(k),
            None => self.direct(k).map_or(f64::NAN, |p| p.neutral_axis_mm),
        }
    }

    /// The law itself at κ (no interpolation).
    pub fn direct(&self, k: f64) -> Result<FiberPoint> {
        self.law.at(k, self.rev)
    }
}
