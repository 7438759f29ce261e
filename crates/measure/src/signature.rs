//! Measured features of a residual, the evidence a diagnosis points to: a bend at zero
//! tension, a loading–unloading gap the model lacks, a bias and its trend with tension,
//! and the residual's pattern along tension and along the bend angle Θ (binned means,
//! significant sign changes, the trend), which averages hide: a load fixed in the base
//! frame changes the sign of its effect as the tip turns past its direction, so the
//! residual changes sign with Θ rather than with tension.

use serde::Serialize;
use sidenotch_model::Phase;

use crate::metrics::{AngleResidual, Residuals};

/// Features of the Θ residuals (model − measured).
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct Features {
    /// Measured Θ at the lowest loading tension (≤ 2 % of the largest) \[deg\].
    pub rest_angle_deg: Option<f64>,
    /// Model Θ there \[deg\].
    pub rest_model_deg: Option<f64>,
    /// Mean over common tensions of the measured gap Θ_unload − Θ_load minus the model's \[deg\].
    pub extra_loop_deg: Option<f64>,
    /// Mean Θ residual in loading \[deg\].
    pub load_bias_deg: Option<f64>,
    /// Slope of the loading Θ residual against tension \[deg/N\].
    pub load_trend_deg_per_n: Option<f64>,
    /// The Θ residual along tension (both phases).
    pub vs_tension: Option<Pattern>,
    /// The Θ residual along the measured bend angle Θ (both phases).
    pub vs_angle: Option<Pattern>,
    /// The features in words.
    pub text: String,
}

/// One bin of a residual pattern.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Bin {
    /// Lowest and highest abscissa in the bin (N or deg).
    pub range: [f64; 2],
    /// Mean Θ residual (model − measured) \[deg\].
    pub mean_residual_deg: f64,
    /// Tensions in the bin.
    pub count: usize,
    /// |mean| above twice its noise (the angle floor / √count).
    pub significant: bool,
}

/// The Θ residual along one abscissa (tension or bend angle).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Pattern {
    /// `tension_n` or `theta_deg`.
    pub axis: &'static str,
    /// Equal-count bins, in increasing abscissa.
    pub bins: Vec<Bin>,
    /// Abscissae where the binned residual changes sign between significant bins.
    pub sign_changes: Vec<f64>,
    /// Least-squares slope of the residual against the abscissa (deg/N or deg/deg).
    pub slope: Option<f64>,
}

/// Least-squares slope of `y` against `x`.
fn slope(x: &[f64], y: &[f64]) -> Option<f64> {
    if x.len() < 3 {
        return None;
    }
    let n = x.len() as f64;
    let (xm, ym) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxx: f64 = x.iter().map(|a| (a - xm).powi(2)).sum();
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - xm) * (b - ym)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

/// The pattern of residuals `r` at abscissae `x`: up to 8 equal-count bins (about 4
/// tensions each), a bin significant when its mean exceeds twice `floor_deg/√count`.
pub fn pattern(axis: &'static str, x: &[f64], r: &[f64], floor_deg: f64) -> Option<Pattern> {
    if x.len() < 6 {
        return None;
    }
    let mut pts: Vec<(f64, f64)> = x.iter().copied().zip(r.iter().copied()).collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    let nb = (pts.len() / 4).clamp(2, 8);
    let bins: Vec<Bin> = (0..nb)
        .map(|b| {
            let part = &pts[b * pts.len() / nb..(b + 1) * pts.len() / nb];
            let mean = part.iter().map(|p| p.1).sum::<f64>() / part.len() as f64;
            Bin {
                range: [part[0].0, part[part.len() - 1].0],
                mean_residual_deg: mean,
                count: part.len(),
                significant: mean.abs() > 2.0 * floor_deg / (part.len() as f64).sqrt(),
            }
        })
        .collect();
    let mut sign_changes = Vec::new();
    let mut last: Option<&Bin> = None;
    for b in bins.iter().filter(|b| b.significant) {
        if let Some(l) = last
            && l.mean_residual_deg.signum() != b.mean_residual_deg.signum()
        {
            sign_changes.push(0.5 * (l.range[1] + b.range[0]));
        }
        last = Some(b);
    }
    let (xs, ys): (Vec<f64>, Vec<f64>) = pts.iter().copied().unzip();
    Some(Pattern {
        axis,
        bins,
        sign_changes,
        slope: slope(&xs, &ys),
    })
}

fn mean(v: &[f64]) -> Option<f64> {
    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
}

/// Features of the Θ residuals; those below twice `floor_deg` (the angle noise floor) are
/// measured but not put into words.
pub fn features(r: &Residuals, floor_deg: f64) -> Features {
    let load: Vec<_> = r.angles.iter().filter(|a| a.phase == Phase::Load).collect();
    let unload: Vec<_> = r
        .angles
        .iter()
        .filter(|a| a.phase == Phase::Unload)
        .collect();
    let fmax = r.angles.iter().map(|a| a.force_n).fold(0.0, f64::max);
    let rest = load
        .iter()
        .min_by(|a, b| a.force_n.total_cmp(&b.force_n))
        .filter(|a| a.force_n <= 0.02 * fmax);
    // The first loading residual at each tension, found by a map (linear in the tensions).
    let mut load_at: std::collections::HashMap<u64, &AngleResidual> =
        std::collections::HashMap::new();
    for l in &load {
        load_at.entry((l.force_n + 0.0).to_bits()).or_insert(*l);
    }
    let mut gaps = Vec::new();
    for u in &unload {
        if let Some(l) = load_at.get(&(u.force_n + 0.0).to_bits()) {
            gaps.push((u.measured_deg - l.measured_deg) - (u.model_deg - l.model_deg));
        }
    }
    let res: Vec<f64> = load.iter().map(|a| a.residual_deg).collect();
    let trend = if load.len() >= 3 {
        let fm = load.iter().map(|a| a.force_n).sum::<f64>() / load.len() as f64;
        let rm = res.iter().sum::<f64>() / res.len() as f64;
        let sxx: f64 = load.iter().map(|a| (a.force_n - fm).powi(2)).sum();
        let sxy: f64 = load
            .iter()
            .zip(&res)
            .map(|(a, r)| (a.force_n - fm) * (r - rm))
            .sum();
        (sxx > 0.0).then(|| sxy / sxx)
    } else {
        None
    };
    // Along tension and along Θ, both phases pooled: at one tension loading and
    // unloading stand at different bend angles, so a residual that follows the pose
    // (a load fixed in the base frame) stays sharp along Θ and blurs along tension.
    let both = !load.is_empty() && !unload.is_empty();
    let rs: Vec<f64> = r.angles.iter().map(|a| a.residual_deg).collect();
    let fs: Vec<f64> = r.angles.iter().map(|a| a.force_n).collect();
    let ths: Vec<f64> = r.angles.iter().map(|a| a.measured_deg).collect();
    let mut f = Features {
        rest_angle_deg: rest.map(|a| a.measured_deg),
        rest_model_deg: rest.map(|a| a.model_deg),
        extra_loop_deg: mean(&gaps),
        load_bias_deg: mean(&res),
        load_trend_deg_per_n: trend,
        vs_tension: pattern("tension_n", &fs, &rs, floor_deg),
        vs_angle: pattern("theta_deg", &ths, &rs, floor_deg),
        text: String::new(),
    };
    let mut parts = Vec::new();
    let clear = |x: f64| x.abs() > 2.0 * floor_deg;
    if let (Some(m), Some(md)) = (f.rest_angle_deg, f.rest_model_deg)
        && clear(m - md)
    {
        parts.push(format!(
            "at {} N the tube is bent by {m:.1}° (model {md:.1}°)",
            short(rest.map_or(0.0, |a| a.force_n))
        ));
    }
    if let Some(b) = f.load_bias_deg.filter(|b| clear(*b)) {
        let how = if b < 0.0 { "too little" } else { "too much" };
        let mut s = format!(
            "in loading the model bends {how} by {:.1}° on average",
            b.abs()
        );
        // Mention the trend when it changes the bias by half of it over the range.
        if let Some(t) = f.load_trend_deg_per_n
            && t.abs() * fmax > 0.5 * b.abs().max(1.0)
        {
            s += &format!(", {t:+.1}° per N");
        }
        parts.push(s);
    }
    if let Some(p) = &f.vs_angle
        && let Some(&at) = p.sign_changes.first()
    {
        let (below, above) = around(p, at);
        let in_tension = f.vs_tension.as_ref().map_or(0, |t| t.sign_changes.len());
        parts.push(format!(
            "the Θ residual changes sign with the bend angle near Θ = {at:.0}° ({below:+.1}° below, {above:+.1}° above{}){}",
            if p.sign_changes.len() > 1 {
                format!("; {} sign changes in all", p.sign_changes.len())
            } else {
                String::new()
            },
            if both && in_tension < p.sign_changes.len() {
                ": sharper along Θ than along tension, as from a load fixed in the base frame that the tip turns past"
            } else {
                ""
            }
        ));
    } else if let Some(p) = &f.vs_angle
        && p.bins.iter().any(|b| b.significant)
        && let (Some(lo), Some(hi)) = (p.bins.first(), p.bins.last())
        && clear(hi.mean_residual_deg - lo.mean_residual_deg)
    {
        let (a, b) = (
            0.5 * (lo.range[0] + lo.range[1]),
            0.5 * (hi.range[0] + hi.range[1]),
        );
        let per10 = if b > a {
            10.0 * (hi.mean_residual_deg - lo.mean_residual_deg) / (b - a)
        } else {
            0.0
        };
        parts.push(format!(
            "the Θ residual drifts with the bend angle, {per10:+.1}° per 10° of bend ({:+.1}° at Θ ≈ {a:.0}°, {:+.1}° at Θ ≈ {b:.0}°)",
            lo.mean_residual_deg, hi.mean_residual_deg
        ));
    }
    if let Some(g) = f.extra_loop_deg.filter(|g| clear(*g)) {
        let how = if g > 0.0 { "wider" } else { "narrower" };
        parts.push(format!(
            "the measured loading–unloading gap is {:.1}° {how} than the model's",
            g.abs()
        ));
    }
    f.text = if parts.is_empty() {
        "no angle measured".into()
    } else {
        parts.join("; ")
    };
    f
}

/// Mean residual of the significant bins below and above `at`.
fn around(p: &Pattern, at: f64) -> (f64, f64) {
    let side = |below: bool| {
        let v: Vec<f64> = p
            .bins
            .iter()
            .filter(|b| b.significant && ((b.range[1] < at) == below))
            .map(|b| b.mean_residual_deg)
            .collect();
        mean(&v).unwrap_or(0.0)
    };
    (side(true), side(false))
}

fn short(x: f64) -> String {
    let s = format!("{x:.3}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sign_changes_are_found_between_significant_bins_only() {
        // +3° below 60°, −3° above: one change, near 60°.
        let x: Vec<f64> = (0..24).map(|k| 5.0 * k as f64).collect();
        let r: Vec<f64> = x
            .iter()
            .map(|&t| if t < 60.0 { 3.0 } else { -3.0 })
            .collect();
        let p = pattern("theta_deg", &x, &r, 1.0).unwrap();
        assert_eq!(p.bins.len(), 6);
        assert_eq!(p.sign_changes.len(), 1);
        assert!(
            (p.sign_changes[0] - 57.5).abs() < 1e-9,
            "{:?}",
            p.sign_changes
        );
        assert!(p.slope.unwrap() < 0.0);
        // Noise-sized alternation is not a sign change.
        let wiggle: Vec<f64> = (0..24)
            .map(|k| if k % 8 < 4 { 0.3 } else { -0.3 })
            .collect();
        let q = pattern("theta_deg", &x, &wiggle, 1.0).unwrap();
        assert!(q.sign_changes.is_empty());
        assert!(q.bins.iter().all(|b| !b.significant));
        assert!(pattern("theta_deg", &x[..5], &r[..5], 1.0).is_none());
    }
}
