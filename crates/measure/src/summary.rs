//! Where the model fails most, in plain language: which phase, which notches, which
//! tensions, and whether the model bends too much or too little there.

use serde::Serialize;
use sidenotch_model::Phase;

use crate::metrics::{Residuals, position_error_per_force};

/// Share of the largest error above which a notch or a tension counts as "failing".
const HOT: f64 = 0.7;

/// The region of the largest errors.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// Phase with the larger error.
    pub phase: Option<Phase>,
    /// Notches `[first, last]` with the largest point errors.
    pub notches: Option<[usize; 2]>,
    /// Tensions `[lowest, highest]` with the largest errors \[N\].
    pub forces_n: Option<[f64; 2]>,
    /// Mean Θ residual (model − measured) at those tensions \[deg\].
    pub angle_residual_deg: Option<f64>,
    /// Mean point distance at those tensions \[mm\].
    pub distance_mm: Option<f64>,
    /// The sentence.
    pub text: String,
}

fn mean(v: impl Iterator<Item = f64>) -> Option<f64> {
    let (s, n) = v.fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
    (n > 0).then(|| s / n as f64)
}

/// Describe a set of tensions among all tensions of the phase.
fn describe_forces(hot: &[f64], all: &[f64]) -> String {
    let (lo, hi) = (hot[0], hot[hot.len() - 1]);
    let (amin, amax) = (all[0], all[all.len() - 1]);
    if hot.len() == all.len() {
        "at every tension".to_string()
    } else if lo == hi {
        format!("at {} N", short(lo))
    } else if hi == amax && lo > amin {
        format!("tensions from {} N up", short(lo))
    } else if lo == amin && hi < amax {
        format!("tensions up to {} N", short(hi))
    } else {
        format!("tensions {}–{} N", short(lo), short(hi))
    }
}

fn short(x: f64) -> String {
    let s = format!("{x:.3}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// Find the region of the largest errors.
pub fn summarize(r: &Residuals) -> Summary {
    // Worst phase by position error, else by angle error.
    let worst = |phase: Phase| -> Option<f64> {
        let pts: Vec<f64> = position_error_per_force(r, Some(phase))
            .iter()
            .map(|p| p.2)
            .collect();
        if !pts.is_empty() {
            return mean(pts.into_iter().map(|x| x * x)).map(f64::sqrt);
        }
        mean(
            r.angles
                .iter()
                .filter(|a| a.phase == phase)
                .map(|a| a.residual_deg.powi(2)),
        )
        .map(|x| x.sqrt() * 1e-3)
    };
    let phase = match (worst(Phase::Load), worst(Phase::Unload)) {
        (Some(a), Some(b)) => Some(if b > a { Phase::Unload } else { Phase::Load }),
        (Some(_), None) => Some(Phase::Load),
        (None, Some(_)) => Some(Phase::Unload),
        (None, None) => None,
    };
    let Some(phase) = phase else {
        return Summary {
            phase: None,
            notches: None,
            forces_n: None,
            angle_residual_deg: None,
            distance_mm: None,
            text: "no measured quantity could be compared".into(),
        };
    };
    // Tensions: by point error when there are points, else by |Θ residual|.
    let per_force = position_error_per_force(r, Some(phase));
    let mut errs: Vec<(f64, f64)> = if !per_force.is_empty() {
        per_force.iter().map(|p| (p.1, p.2)).collect()
    } else {
        r.angles
            .iter()
            .filter(|a| a.phase == phase)
            .map(|a| (a.force_n, a.residual_deg.abs()))
            .collect()
    };
    errs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let all_forces: Vec<f64> = errs.iter().map(|e| e.0).collect();
    let top = errs.iter().map(|e| e.1).fold(0.0, f64::max);
    let hot_forces: Vec<f64> = errs
        .iter()
        .filter(|e| e.1 >= HOT * top)
        .map(|e| e.0)
        .collect();
    let hot_set: std::collections::HashSet<u64> =
        hot_forces.iter().map(|f| (f + 0.0).to_bits()).collect();
    let in_hot = |f: f64| hot_set.contains(&(f + 0.0).to_bits());
    // Notches: mean distance per notch at the hot tensions.
    let n = r.points.iter().map(|p| p.notch).max().unwrap_or(0);
    let per_notch: Vec<Option<f64>> = (1..=n)
        .map(|j| {
            mean(
                r.points
                    .iter()
                    .filter(|p| p.phase == phase && p.notch == j && in_hot(p.force_n))
                    .map(|p| p.distance_mm),
            )
        })
        .collect();
    let ntop = per_notch.iter().flatten().copied().fold(0.0, f64::max);
    let notches = if ntop > 0.0 {
        let hot: Vec<usize> = per_notch
            .iter()
            .enumerate()
            .filter(|(_, e)| e.is_some_and(|e| e >= HOT * ntop))
            .map(|(j, _)| j + 1)
            .collect();
        Some([hot[0], hot[hot.len() - 1]])
    } else {
        None
    };
    let angle_residual_deg = mean(
        r.angles
            .iter()
            .filter(|a| a.phase == phase && in_hot(a.force_n))
            .map(|a| a.residual_deg),
    )
    .or_else(|| {
        mean(
            r.notch_angles
                .iter()
                .filter(|a| a.phase == phase && in_hot(a.force_n))
                .map(|a| a.residual_deg),
        )
    });
    let distance_mm = mean(
        r.points
            .iter()
            .filter(|p| p.phase == phase && in_hot(p.force_n))
            .map(|p| p.distance_mm),
    );
    let mut parts = Vec::new();
    if let Some([a, b]) = notches {
        parts.push(if a == b {
            format!("notch {a}")
        } else {
            format!("notches {a}–{b}")
        });
    }
    if !hot_forces.is_empty() {
        parts.push(describe_forces(&hot_forces, &all_forces));
    }
    parts.push(if phase == Phase::Load {
        "loading".into()
    } else {
        "unloading".into()
    });
    let mut text = format!("largest errors: {}", parts.join(", "));
    if let Some(a) = angle_residual_deg {
        let how = if a < 0.0 {
            "model bends too little"
        } else {
            "model bends too much"
        };
        text += &format!("; {how} (Θ {a:+.1}° there)");
    }
    if let Some(d) = distance_mm {
        text += &format!("; points {d:.3} mm off");
    }
    Summary {
        phase: Some(phase),
        notches,
        forces_n: (!hot_forces.is_empty())
            .then(|| [hot_forces[0], hot_forces[hot_forces.len() - 1]]),
        angle_residual_deg,
        distance_mm,
        text,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::{AngleResidual, PointResidual};

    fn point(phase: Phase, f: f64, j: usize, d: f64) -> PointResidual {
        PointResidual {
            phase,
            force_n: f,
            notch: j,
            corner: "O3",
            model_mm: [0.0, 0.0],
            measured_mm: [d, 0.0],
            trials: 1,
            distance_mm: d,
        }
    }

    #[test]
    fn names_the_notches_tensions_phase_and_direction() {
        let mut r = Residuals::default();
        for (k, f) in [0.2, 0.4, 0.6, 0.8, 1.0, 1.2].iter().enumerate() {
            for j in 1..=6 {
                let d = if j >= 5 && k >= 4 { 1.0 } else { 0.05 };
                r.points.push(point(Phase::Load, *f, j, d));
                r.points.push(point(Phase::Unload, *f, j, 0.04));
            }
            r.angles.push(AngleResidual {
                phase: Phase::Load,
                force_n: *f,
                model_deg: 0.0,
                measured_deg: 10.0,
                spread_deg: None,
                trials: 1,
                residual_deg: if k >= 4 { -12.0 } else { -1.0 },
            });
        }
        let s = summarize(&r);
        assert_eq!(s.phase, Some(Phase::Load));
        assert_eq!(s.notches, Some([5, 6]));
        assert_eq!(s.forces_n, Some([1.0, 1.2]));
        assert!(s.text.starts_with("largest errors: notches 5–6, tensions from 1 N up, loading; model bends too little (Θ -12.0° there)"), "{}", s.text);
    }

    #[test]
    fn describes_ranges() {
        let all = [0.1, 0.2, 0.3, 0.4];
        assert_eq!(describe_forces(&[0.1, 0.2], &all), "tensions up to 0.2 N");
        assert_eq!(describe_forces(&[0.4], &all), "at 0.4 N");
        assert_eq!(describe_forces(&all, &all), "at every tension");
        assert_eq!(describe_forces(&[0.2, 0.3], &all), "tensions 0.2–0.3 N");
        assert_eq!(describe_forces(&[0.3], &all), "at 0.3 N");
    }
}
