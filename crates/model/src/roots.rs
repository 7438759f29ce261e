//! Bracketed scalar root finding (Brent's method) for the inner loops of the solver.
//!
//! Every root the model needs is bracketed first; a missing bracket or a run past the
//! iteration limit is an error carrying the bracket, never a silent best guess.
//!
//! ## References
//! R. P. Brent, *Algorithms for Minimization without Derivatives*, Prentice-Hall, 1973, ch. 4.

use crate::error::ModelError;

/// A bracket `[a, b]` with the function values at its ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bracket {
    /// One end.
    pub a: f64,
    /// f(a).
    pub fa: f64,
    /// Other end.
    pub b: f64,
    /// f(b).
    pub fb: f64,
}

impl Bracket {
    /// Bracket from two ends and their values.
    pub fn new(a: f64, fa: f64, b: f64, fb: f64) -> Bracket {
        Bracket { a, fa, b, fb }
    }

    /// True when the ends have opposite signs (or one is a root).
    pub fn is_valid(&self) -> bool {
        self.fa.is_finite() && self.fb.is_finite() && (self.fa * self.fb <= 0.0)
    }
}

/// Root of `f` in a valid bracket, to `xtol` (absolute, plus a few ulps of the root) on x
/// or an exact zero.
///
/// `f` may fail (e.g. an inner corrector); its error is returned as is.
pub fn brent<E: From<ModelError>>(
    mut f: impl FnMut(f64) -> Result<f64, E>,
    bracket: Bracket,
    xtol: f64,
    max_iter: usize,
) -> Result<f64, E> {
    let Bracket {
        mut a,
        mut fa,
        mut b,
        mut fb,
    } = bracket;
    if !bracket.is_valid() {
        return Err(ModelError::unconverged(format!(
            "root not bracketed: f({a}) = {fa}, f({b}) = {fb}"
        ))
        .into());
    }
    if fa == 0.0 {
        return Ok(a);
    }
    if fb == 0.0 {
        return Ok(b);
    }
    if fa.abs() < fb.abs() {
        std::mem::swap(&mut a, &mut b);
        std::mem::swap(&mut fa, &mut fb);
    }
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut mflag = true;
    for _ in 0..max_iter {
        if fb == 0.0 || (b - a).abs() <= xtol + 4.0 * f64::EPSILON * b.abs() {
            return Ok(b);
        }
        let mut s = if fa != fc && fb != fc {
            // Inverse quadratic interpolation.
            a * fb * fc / ((fa - fb) * (fa - fc))
                + b * fa * fc / ((fb - fa) * (fb - fc))
                + c * fa * fb / ((fc - fa) * (fc - fb))
        } else {
            b - fb * (b - a) / (fb - fa)
        };
        let lo = (3.0 * a + b) / 4.0;
        let between = if lo < b {
            s > lo && s < b
        } else {
            s > b && s < lo
        };
        if !between
            || (mflag && (s - b).abs() >= (b - c).abs() / 2.0)
            || (!mflag && (s - b).abs() >= (c - d).abs() / 2.0)
            || (mflag && (b - c).abs() < xtol)
            || (!mflag && (c - d).abs() < xtol)
        {
            s = 0.5 * (a + b);
            mflag = true;
        } else {
            mflag = false;
        }
        let fs = f(s)?;
        d = c;
        c = b;
        fc = fb;
        if fa * fs < 0.0 {
            b = s;
            fb = fs;
        } else {
            a = s;
            fa = fs;
        }
        if fa.abs() < fb.abs() {
            std::mem::swap(&mut a, &mut b);
            std::mem::swap(&mut fa, &mut fb);
        }
    }
    Err(ModelError::unconverged(format!("Brent's method: no root to {xtol} after {max_iter} iterations in [{a}, {b}] (f = {fa}, {fb})"))
    .into())
}

/// The largest value of `f` on `[lo, hi]` (assumed unimodal there) by golden-section
/// search, until the bracket is at most `width` wide or a value evaluated satisfies
/// `enough`: the point and its value, the one that satisfied `enough` if any (the first of
/// the two interior points), else the larger of the two. An error of `f` ends the search.
pub fn golden_max<E>(
    mut f: impl FnMut(f64) -> Result<f64, E>,
    (lo, hi): (f64, f64),
    width: f64,
    enough: impl Fn(f64) -> bool,
) -> Result<(f64, f64), E> {
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut a, mut b) = (lo, hi);
    let (mut c, mut d) = (b - g * (b - a), a + g * (b - a));
    let (mut fc, mut fd) = (f(c)?, f(d)?);
    for _ in 0..60 {
        if enough(fc) || enough(fd) || b - a <= width {
            break;
        }
        if fc > fd {
            (b, d, fd) = (d, c, fc);
            c = b - g * (b - a);
            fc = f(c)?;
        } else {
            (a, c, fc) = (c, d, fd);
            d = a + g * (b - a);
            fd = f(d)?;
        }
    }
    Ok(if enough(fc) {
        (c, fc)
    } else if enough(fd) || !(fc > fd) {
        (d, fd)
    } else {
        (c, fc)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The golden-section search finds a parabola's top to its width, and stops at the
    /// first value that is enough (searched no further) with that point.
    #[test]
    fn golden_max_finds_the_top_or_stops_at_enough() {
        let top = |w: f64| Ok::<f64, ()>(1.0 - (w - 0.3) * (w - 0.3));
        let (w, v) = golden_max(top, (0.0, 1.0), 1e-10, |_| false).unwrap();
        // (Near the top the values differ by (w − 0.3)², so w is found to about √ε.)
        assert!((w - 0.3).abs() < 1e-7 && (v - 1.0).abs() < 1e-15, "{w} {v}");
        let mut calls = 0;
        let counted = |w: f64| {
            calls += 1;
            top(w)
        };
        let (w, v) = golden_max(counted, (0.0, 1.0), 1e-10, |v| v > 0.9).unwrap();
        assert!(v > 0.9 && (1.0 - v - (w - 0.3).powi(2)).abs() < 1e-15);
        assert!(calls < 10, "{calls} evaluations");
        assert_eq!(
            golden_max(|_| Err::<f64, ()>(()), (0.0, 1.0), 1e-10, |_| false),
            Err(())
        );
    }

    #[test]
    fn finds_roots_and_counts_few_evaluations() {
        let mut evals = 0;
        let r = brent(
            |x: f64| {
                evals += 1;
                Ok::<f64, ModelError>(x.powi(3) - 2.0 * x - 5.0)
            },
            Bracket::new(2.0, -1.0, 3.0, 16.0),
            1e-14,
            100,
        )
        .unwrap();
        assert!((r - 2.0945514815423265).abs() < 1e-13);
        assert!(evals < 15, "{evals}");
    }

    #[test]
    fn refuses_a_missing_bracket() {
        let r = brent(
            |x: f64| Ok::<f64, ModelError>(x * x + 1.0),
            Bracket::new(-1.0, 2.0, 1.0, 2.0),
            1e-12,
            50,
        );
        assert!(r.is_err());
    }

    #[test]
    fn converges_on_a_jump_to_the_jump() {
        // A discontinuous function: the bracket shrinks onto the jump.
        let r = brent(
            |x: f64| Ok::<f64, ModelError>(if x < 0.3 { -1.0 } else { 1.0 }),
            Bracket::new(0.0, -1.0, 1.0, 1.0),
            1e-12,
            200,
        )
        .unwrap();
        assert!((r - 0.3).abs() < 1e-11);
    }
}
