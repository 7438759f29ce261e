//! Tick positions and labels of axes: linear (steps of 1, 2 or 5 × 10^k) and logarithmic
//! (decades, with 2 and 5 inside a decade on short spans), and an axis that draws its
//! grid and labels at given ticks.

use std::ops::Range;

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};

/// Tick positions of an axis, in data values: major ticks are labelled and carry the grid;
/// minor ticks carry a light grid line only.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct Ticks {
    /// Labelled ticks, ascending.
    pub major: Vec<f64>,
    /// Unlabelled grid positions, ascending, none of them a major tick.
    pub minor: Vec<f64>,
}

/// An axis from `lo` to `hi` whose grid lines and labels are at given [`Ticks`] (major:
/// labelled and bold, minor: light), for plotters.
pub(crate) struct TickedAxis {
    lo: f64,
    hi: f64,
    ticks: Ticks,
}

impl TickedAxis {
    /// The axis over `[lo, hi]` with `ticks` (those outside the range are left out).
    pub(crate) fn new(lo: f64, hi: f64, ticks: Ticks) -> Self {
        let keep = |v: &Vec<f64>| -> Vec<f64> {
            v.iter()
                .copied()
                .filter(|t| t.is_finite() && *t >= lo.min(hi) && *t <= hi.max(lo))
                .collect()
        };
        let ticks = Ticks {
            major: keep(&ticks.major),
            minor: keep(&ticks.minor),
        };
        TickedAxis { lo, hi, ticks }
    }
}

impl Ranged for TickedAxis {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        let length = limit.1 - limit.0;
        let f = (v - self.lo) / (self.hi - self.lo);
        if !f.is_finite() || length == 0 {
            return limit.0 + length / 2;
        }
        limit.0 + (length as f64 * f + 1e-3).floor() as i32
    }

    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.ticks.minor.clone()
        } else {
            self.ticks.major.clone()
        }
    }

    fn range(&self) -> Range<f64> {
        self.lo..self.hi
    }
}

/// Most labelled ticks of a linear axis.
pub(crate) const LINEAR_TICKS: usize = 10;

/// Below this many decades a logarithmic axis also labels 2 and 5 within a decade.
const SHORT_LOG_SPAN: f64 = 2.0;

/// Most labelled decades of a logarithmic axis; beyond, every second (third, …) decade.
const MAX_DECADES: usize = 10;

/// Up to this many decades a logarithmic axis draws light lines at 2…9 × 10^k.
const MINOR_LOG_SPAN: f64 = 6.0;

/// Relative slack of a tick at an end of the range (rounding of the range's ends).
const END_SLACK: f64 = 1e-9;

/// The smallest step `m × 10^k` with `m ∈ {1, 2, 5}` that is at least `x` (`x > 0`).
pub(crate) fn nice_step(x: f64) -> f64 {
    if !(x.is_finite() && x > 0.0) {
        return 1.0;
    }
    let k = x.log10().floor();
    let p = 10f64.powf(k);
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * p)
        .find(|s| *s >= x * (1.0 - END_SLACK))
        .unwrap_or(10.0 * p)
}

/// Every multiple of `step` in `[lo, hi]`, computed as `k × step` (no accumulated
/// rounding), zero exact.
fn multiples(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    let slack = END_SLACK * step.max((hi - lo).abs());
    let (k0, k1) = (
        ((lo - slack) / step).ceil() as i64,
        ((hi + slack) / step).floor() as i64,
    );
    (k0..=k1.max(k0 - 1)).map(|k| k as f64 * step).collect()
}

/// Linear ticks over `[lo, hi]`: at most `max_major` labelled ticks at multiples of a step
/// of 1, 2 or 5 × 10^k, and light ticks at a fifth of the step (a quarter for a step of 2).
pub(crate) fn linear_ticks(lo: f64, hi: f64, max_major: usize) -> Ticks {
    let span = hi - lo;
    if !(lo.is_finite() && hi.is_finite() && span > 0.0) {
        return Ticks::default();
    }
    let step = nice_step(span / max_major.max(1) as f64);
    let major = multiples(lo, hi, step);
    let mantissa = step / 10f64.powf(step.log10().floor());
    let sub = if (mantissa - 2.0).abs() < 0.5 {
        4.0
    } else {
        5.0
    };
    let minor = multiples(lo, hi, step / sub)
        .into_iter()
        .filter(|v| major.iter().all(|m| (m - v).abs() > 1e-6 * step))
        .collect();
    Ticks { major, minor }
}

/// Logarithmic ticks over `[lo, hi]` (data values, `0 < lo < hi`): at every decade; also
/// at 2 and 5 × 10^k when the range spans fewer than two decades; every n-th decade when
/// it spans more than ten. A range inside one decade with fewer than two such ticks gets
/// every 1…9 × 10^k, then linear ticks. Light ticks at the other 2…9 × 10^k up to six
/// decades.
pub(crate) fn log_ticks(lo: f64, hi: f64) -> Ticks {
    if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && hi > lo) {
        return Ticks::default();
    }
    let (a, b) = (lo.log10(), hi.log10());
    let span = b - a;
    let inside = |v: f64| v >= lo * (1.0 - END_SLACK) && v <= hi * (1.0 + END_SLACK);
    let (k0, k1) = (a.floor() as i32, b.ceil() as i32);
    let at = |mantissas: &[f64]| -> Vec<f64> {
        (k0..=k1)
            .flat_map(|k| mantissas.iter().map(move |m| m * 10f64.powi(k)))
            .filter(|v| inside(*v))
            .collect()
    };
    let mut major = if span < SHORT_LOG_SPAN {
        at(&[1.0, 2.0, 5.0])
    } else {
        let stride = (span / MAX_DECADES as f64).ceil().max(1.0) as i32;
        (k0..=k1)
            .filter(|k| k.rem_euclid(stride) == 0)
            .map(|k| 10f64.powi(k))
            .filter(|v| inside(*v))
            .collect()
    };
    if major.len() < 2 {
        major = at(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]);
    }
    if major.len() < 2 {
        major = linear_ticks(lo, hi, 5).major;
    }
    let is_major = |v: &f64| major.iter().any(|m| (m - v).abs() <= 1e-9 * v);
    let minor = if span <= MINOR_LOG_SPAN {
        at(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0])
    } else {
        at(&[1.0])
    }
    .into_iter()
    .filter(|v| !is_major(v))
    .collect();
    Ticks { major, minor }
}

/// The label of a linear tick: at most 6 decimals, trailing zeros trimmed (tick values
/// carry rounding, e.g. 0.49999999999999994), never `-0`.
pub(crate) fn tick(v: f64) -> String {
    let s = format!("{v:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}

/// Decades labelled in plain decimals (0.01 … 9000); beyond, `m e k` (`1e-3`, `2e4`).
const PLAIN_DECADES: std::ops::RangeInclusive<i32> = -2..=3;

/// The label of a logarithmic tick `v > 0`: `0.1`, `1`, `20`, `500` in the decades near
/// one, `1e-3`, `5e6` beyond; a value that is not a round `m × 10^k` gets three
/// significant digits.
pub(crate) fn log_label(v: f64) -> String {
    if !(v.is_finite() && v > 0.0) {
        return String::new();
    }
    let mut k = (v.log10() + END_SLACK).floor() as i32;
    let m = v / 10f64.powi(k);
    let mut mr = m.round();
    if (m - mr).abs() > 1e-6 * m {
        let digits = (2 - k).clamp(0, 9) as usize;
        return tick(format!("{v:.digits$}").parse().unwrap_or(v));
    }
    if mr >= 10.0 {
        mr = 1.0;
        k += 1;
    }
    if PLAIN_DECADES.contains(&k) {
        let digits = (-k).max(0) as usize;
        format!("{:.digits$}", mr * 10f64.powi(k))
    } else {
        format!("{}e{k}", mr as i64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use plotters::coord::ranged1d::BoldPoints;

    fn labels(t: &Ticks) -> Vec<String> {
        t.major.iter().map(|v| log_label(*v)).collect()
    }

    #[test]
    fn linear_ticks_are_short() {
        assert_eq!(tick(0.49999999999999994), "0.5");
        assert_eq!(tick(0.15000000000000002), "0.15");
        assert_eq!(tick(-1e-17), "0");
        assert_eq!(tick(120.0), "120");
    }

    #[test]
    fn nice_steps_are_one_two_five() {
        assert_eq!(nice_step(0.13), 0.2);
        assert_eq!(nice_step(0.2), 0.2);
        assert_eq!(nice_step(3.0), 5.0);
        assert_eq!(nice_step(6.0), 10.0);
        assert!((nice_step(0.0004) - 0.0005).abs() < 1e-15);
    }

    #[test]
    fn linear_ticks_land_on_round_values() {
        let t = linear_ticks(-0.21, 0.21, 10);
        let shown: Vec<String> = t.major.iter().map(|v| tick(*v)).collect();
        assert_eq!(
            shown,
            [
                "-0.2", "-0.15", "-0.1", "-0.05", "0", "0.05", "0.1", "0.15", "0.2"
            ]
        );
        assert!(t.major.len() <= 10);
        assert!(t.minor.iter().all(|v| !t.major.contains(v)));
        let t = linear_ticks(0.0, 4.6, 10);
        assert_eq!(t.major, [0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5]);
        assert!(linear_ticks(1.0, 1.0, 10).major.is_empty());
    }

    #[test]
    fn log_ticks_of_a_short_span_are_one_two_five() {
        // 0.03 to 1.5: under two decades, so 2 and 5 are labelled too; no 1.58 or 0.631.
        let t = log_ticks(0.03, 1.5);
        assert_eq!(labels(&t), ["0.05", "0.1", "0.2", "0.5", "1"]);
        assert!(t.minor.iter().any(|v| (v - 0.3).abs() < 1e-12));
        assert!(t.minor.iter().all(|v| !t.major.contains(v)));
    }

    #[test]
    fn log_ticks_of_a_long_span_are_decades() {
        let t = log_ticks(2e-4, 30.0);
        assert_eq!(labels(&t), ["1e-3", "0.01", "0.1", "1", "10"]);
        // Minor lines at 2…9 × 10^k, not at the decades.
        assert_eq!(t.minor.len(), 8 + 4 * 8 + 2);
        let t = log_ticks(1e-12, 1e12);
        assert!(t.major.len() <= MAX_DECADES + 1, "{:?}", labels(&t));
        assert_eq!(labels(&t).first().map(String::as_str), Some("1e-12"));
        assert!(t.minor.iter().all(|v| {
            let k = v.log10();
            (k - k.round()).abs() < 1e-9
        }));
    }

    #[test]
    fn log_ticks_inside_one_decade_still_label_the_axis() {
        let t = log_ticks(0.31, 0.79);
        assert_eq!(labels(&t), ["0.4", "0.5", "0.6", "0.7"]);
        let t = log_ticks(0.311, 0.319);
        assert!(t.major.len() >= 2, "{t:?}");
        assert!(log_ticks(-1.0, 3.0).major.is_empty());
        assert!(log_ticks(1.0, f64::NAN).major.is_empty());
    }

    #[test]
    fn a_ticked_axis_maps_linearly_and_keeps_its_ticks() {
        let t = Ticks {
            major: vec![-1.0, 0.0, 5.0, 11.0],
            minor: vec![2.5],
        };
        let axis = TickedAxis::new(0.0, 10.0, t);
        assert_eq!(axis.map(&0.0, (100, 200)), 100);
        assert_eq!(axis.map(&5.0, (100, 200)), 150);
        assert_eq!(axis.map(&10.0, (100, 200)), 200);
        assert_eq!(axis.key_points(BoldPoints(10)), [0.0, 5.0]);
        assert_eq!(axis.key_points(10usize), [2.5]);
        assert_eq!(
            TickedAxis::new(1.0, 1.0, Ticks::default()).map(&1.0, (0, 10)),
            5
        );
    }

    #[test]
    fn log_labels_are_clean() {
        assert_eq!(log_label(1.0), "1");
        assert_eq!(log_label(0.1), "0.1");
        assert_eq!(log_label(10.0), "10");
        assert_eq!(log_label(0.05), "0.05");
        assert_eq!(log_label(5000.0), "5000");
        assert_eq!(log_label(1e-3), "1e-3");
        assert_eq!(log_label(2e4), "2e4");
        assert_eq!(log_label(0.09999999999999999), "0.1");
        assert_eq!(log_label(0.315), "0.315");
        assert_eq!(log_label(0.0), "");
    }
}
