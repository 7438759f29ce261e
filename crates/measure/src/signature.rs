//! Measured features of a residual, the evidence a diagnosis points to: a bend at zero
//! tension, a loading–unloading gap the model lacks, a bias and its trend with tension.

use serde::Serialize;
use sidenotch_model::Phase;

use crate::metrics::Residuals;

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
    /// The features in words.
    pub text: String,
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
    let mut gaps = Vec::new();
    for u in &unload {
        if let Some(l) = load.iter().find(|l| l.force_n == u.force_n) {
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
    let mut f = Features {
        rest_angle_deg: rest.map(|a| a.measured_deg),
        rest_model_deg: rest.map(|a| a.model_deg),
        extra_loop_deg: mean(&gaps),
        load_bias_deg: mean(&res),
        load_trend_deg_per_n: trend,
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

fn short(x: f64) -> String {
    let s = format!("{x:.3}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}
