//! The guess of a force query from the queries before it on the same segment.
//!
//! A query's Hermite guess on a segment misses the curve by an error that vanishes at
//! both ends of the segment (the cubic meets the stored points there) and varies smoothly
//! along it. Along a curve of many tensions, consecutive queries fall on the same segment,
//! and the converged states of the last two tell that error where the next one lies: the
//! guess corrected by it starts Newton close enough to converge in one update instead of
//! two. Only the guess changes: the state found is checked against the plain Hermite guess
//! as before, and a corrected guess that fails falls back to the plain one.

use super::Path;

/// The last queries on each segment of one path (up to [`STORED`]): where they were
/// asked (the Hermite parameter w) and their guess's error divided by `w (1 − w)`.
pub(super) struct RecentQueries {
    /// The path the slots belong to.
    path: Option<PathKey>,
    /// Per segment: the queries stored (slot 0 the latest) and their w.
    slots: Vec<(usize, [f64; STORED])>,
    /// Per segment, [`STORED`] rows of `dim` entries: (converged − Hermite guess) / (w (1 − w)).
    scaled_error: Vec<f64>,
    dim: usize,
}

/// Queries stored per segment: the error at a new one is extrapolated by the polynomial
/// through them (quadratic along a curve of tensions).
const STORED: usize = 3;

/// Which path the stored queries belong to: its id (drawn when it was finished, shared
/// by its clones only) and its segment count.
#[derive(Clone, Copy, PartialEq)]
struct PathKey {
    id: u64,
    segments: usize,
}

impl PathKey {
    fn of(path: &Path) -> Self {
        PathKey {
            id: path.id,
            segments: path.segs.len(),
        }
    }
}

/// Largest sum of the magnitudes of the extrapolation's Lagrange weights (how much it
/// amplifies the stored errors' noise and its own error): a new query too far from the
/// stored ones for that uses fewer of them, the latest first (one step ahead along evenly
/// spaced tensions the weights are 3, −3, 1).
const MAX_AMPLIFICATION: f64 = 10.0;

/// `w (1 − w)`: the shape of the Hermite guess's error along a segment to first order.
fn bubble(w: f64) -> f64 {
    w * (1.0 - w)
}

/// Smallest `w (1 − w)` of a query whose error is stored (nearer an end the error is
/// round-off, and dividing by the bubble would amplify it).
const MIN_BUBBLE: f64 = 1e-6;

impl RecentQueries {
    pub(super) fn new(dim: usize) -> Self {
        RecentQueries {
            path: None,
            slots: Vec::new(),
            scaled_error: Vec::new(),
            dim,
        }
    }

    /// Add to `y` the error expected at `w` of segment `k` of `path`; false (nothing
    /// added) when no query on that segment is stored.
    pub(super) fn correct_guess(&self, path: &Path, k: usize, w: f64, y: &mut [f64]) -> bool {
        if self.path != Some(PathKey::of(path)) {
            return false;
        }
        let Some(&(count, ws)) = self.slots.get(k) else {
            return false;
        };
        if count == 0 {
            return false;
        }
        let d = self.dim;
        let rows = &self.scaled_error[STORED * d * k..STORED * d * (k + 1)];
        let weights = (1..=count)
            .rev()
            .map(|m| lagrange(&ws[..m], w))
            .find(|l| l[..].iter().map(|v| v.abs()).sum::<f64>() <= MAX_AMPLIFICATION)
            .unwrap_or([1.0, 0.0, 0.0]);
        let b = bubble(w);
        for (row, weight) in rows.chunks_exact(d).zip(weights).take(count) {
            let c = b * weight;
            for (yi, q) in y.iter_mut().zip(row) {
                *yi += c * q;
            }
        }
        true
    }

    /// Store the query at `w` of segment `k` of `path` whose Hermite guess was `guess` and
    /// whose converged state is `found`.
    pub(super) fn record(&mut self, path: &Path, k: usize, w: f64, guess: &[f64], found: &[f64]) {
        let b = bubble(w);
        if !(b >= MIN_BUBBLE) {
            return;
        }
        let key = PathKey::of(path);
        let d = self.dim;
        if self.path != Some(key) {
            self.path = Some(key);
            self.slots.clear();
            self.slots.resize(path.segs.len(), (0, [0.0; STORED]));
            self.scaled_error.clear();
            self.scaled_error.resize(STORED * d * path.segs.len(), 0.0);
        }
        let Some(slot) = self.slots.get_mut(k) else {
            return;
        };
        // A query at a w already stored replaces it (two equal nodes have no polynomial).
        let rows = &mut self.scaled_error[STORED * d * k..STORED * d * (k + 1)];
        let (keep, count) = match slot.1[..slot.0].iter().position(|&v| v == w) {
            Some(r) => (r, slot.0),
            None => (slot.0.min(STORED - 1), (slot.0 + 1).min(STORED)),
        };
        rows.copy_within(0..keep * d, d);
        slot.1.copy_within(0..keep, 1);
        slot.1[0] = w;
        slot.0 = count;
        let inv = 1.0 / b;
        for ((r, f), g) in rows[..d].iter_mut().zip(found).zip(guess) {
            *r = (f - g) * inv;
        }
    }
}

/// The Lagrange weights at `w` of the polynomial through the nodes `ws` (1 to [`STORED`]
/// distinct values); unused entries 0.
fn lagrange(ws: &[f64], w: f64) -> [f64; STORED] {
    let mut l = [0.0; STORED];
    for (i, li) in l.iter_mut().enumerate().take(ws.len()) {
        *li = ws
            .iter()
            .enumerate()
            .filter(|&(j, _)| j != i)
            .map(|(_, &wj)| (w - wj) / (ws[i] - wj))
            .product();
    }
    l
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::chain::Chain;
    use crate::friction::Phase;
    use crate::path::{Continuation, Crossing, PathSettings};
    use crate::samples;

    #[test]
    fn lagrange_weights_reproduce_a_quadratic() {
        // One step ahead of evenly spaced nodes: 3, −3, 1.
        let l = lagrange(&[2.0, 1.0, 0.0], 3.0);
        assert_eq!(l, [3.0, -3.0, 1.0]);
        // Any quadratic is reproduced, at uneven nodes too.
        let q = |w: f64| 0.7 - 1.3 * w + 2.9 * w * w;
        let ws = [0.41, 0.37, 0.30];
        for w in [0.0, 0.45, 0.9] {
            let l = lagrange(&ws, w);
            let got: f64 = (0..3).map(|i| l[i] * q(ws[i])).sum();
            assert!((got - q(w)).abs() < 1e-12, "{got} vs {}", q(w));
        }
        assert_eq!(lagrange(&[0.5], 0.9), [1.0, 0.0, 0.0]);
    }

    /// An error `w (1 − w) (a + b w + c w²)` stored at three queries is extrapolated
    /// exactly; a query at a stored w replaces it; another segment or path gets nothing.
    #[test]
    fn stored_errors_extrapolate_along_a_segment() {
        let model = samples::instrument("sample-2").unwrap().model().clone();
        let chain = Chain::loading(&model, Phase::Load);
        let path = Continuation::new(&chain, PathSettings::default())
            .trace()
            .unwrap();
        // The same path traced again is another path.
        let other = Continuation::new(&chain, PathSettings::default())
            .trace()
            .unwrap();
        let d = chain.len() + 1;
        let err = |w: f64, i: usize| bubble(w) * (0.1 * i as f64 + 0.3 * w - 0.2 * w * w);
        let guess = vec![0.0; d];
        let mut r = RecentQueries::new(d);
        let mut y = vec![0.0; d];
        assert!(!r.correct_guess(&path, 3, 0.5, &mut y));
        for w in [0.2, 0.25, 0.3, 0.3] {
            let found: Vec<f64> = (0..d).map(|i| err(w, i)).collect();
            r.record(&path, 3, w, &guess, &found);
        }
        assert!(r.correct_guess(&path, 3, 0.34, &mut y));
        for (i, v) in y.iter().enumerate() {
            assert!(
                (v - err(0.34, i)).abs() < 1e-14,
                "{i}: {v} vs {}",
                err(0.34, i)
            );
        }
        // Far from the stored queries the weights would amplify: fewer are used.
        assert!(
            lagrange(&[0.3, 0.25, 0.2], 0.95)
                .iter()
                .map(|v| v.abs())
                .sum::<f64>()
                > MAX_AMPLIFICATION
        );
        let mut far = vec![0.0; d];
        assert!(r.correct_guess(&path, 3, 0.95, &mut far));
        assert!(far.iter().all(|v| v.is_finite()));
        let mut y = vec![0.0; d];
        assert!(!r.correct_guess(&path, 4, 0.34, &mut y));
        assert!(!r.correct_guess(&other, 3, 0.34, &mut y));
        assert!(y.iter().all(|&v| v == 0.0));
    }

    /// Along a curve of tensions the corrected guesses save about one chain evaluation a
    /// query and find the same states; guesses made wrong on purpose cost evaluations but
    /// not the states (the plain guess takes over).
    #[test]
    fn recent_queries_save_an_evaluation_and_keep_the_states() {
        let model = samples::instrument("sample-2").unwrap().model().clone();
        let chain = Chain::loading(&model, Phase::Load);
        let settings = PathSettings::default();
        let path = Continuation::new(&chain, settings).trace().unwrap();
        let forces: Vec<f64> = (1..400).map(|k| 1.2 * k as f64 / 400.0).collect();
        let run = |remember: bool, poison: bool| {
            let mut c = Continuation::new(&chain, settings);
            if remember {
                c.remember_queries();
            }
            let mut states = Vec::new();
            for &f in &forces {
                let cr = path.first_crossing(f).unwrap();
                if let (true, Some(r), Crossing::Segment(k)) = (poison, c.recent.as_mut(), cr) {
                    let d = chain.len() + 1;
                    r.record(&path, k, 0.5, &vec![0.0; d], &vec![0.3; d]);
                }
                states.push(c.state_at(&path, cr, f).unwrap());
            }
            (states, c.ev.evaluations as f64 / forces.len() as f64)
        };
        let (plain, e_plain) = run(false, false);
        let (guessed, e_guessed) = run(true, false);
        let (poisoned, e_poisoned) = run(true, true);
        assert!(
            e_plain > 2.6 && e_guessed < e_plain - 0.4,
            "{e_plain} vs {e_guessed}"
        );
        assert!(e_poisoned > e_guessed, "{e_poisoned}");
        for (states, what) in [(&guessed, "guessed"), (&poisoned, "poisoned")] {
            for (a, b) in states.iter().zip(&plain) {
                assert_eq!(a.closed, b.closed);
                for (x, y) in a.theta.iter().zip(&b.theta) {
                    assert!((x - y).abs() < 1e-10, "{what}: {x} vs {y}");
                }
            }
        }
    }
}
