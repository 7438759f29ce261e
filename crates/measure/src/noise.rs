//! The measurement noise: the standard deviation of one reading, per kind of quantity.
//!
//! Two estimators, chosen per kind by the degrees of freedom they have:
//! - **trial spread** (pooled variance over the trials of every (phase, tension)), the
//!   natural one when trials repeat their tensions;
//! - **smooth curve** (bench data whose tensions never repeat): the pseudo-residuals of
//!   Gasser, Sroka & Jennen-Steinmetz (1986), the distance of each reading from the line
//!   through its two neighbours in tension, over the readings of every trial of a phase
//!   merged and sorted by tension. Merging the trials keeps what the trial spread
//!   measures (trial-to-trial offsets count as noise) and makes the neighbours close, so
//!   that the curvature of Θ(F) and the kinks at tooth closure bias the estimate little;
//!   the few pseudo-residuals that a kink still inflates are rejected by a robust cut.
//!
//! A kind with neither gets an assumed value. Either way the degrees of freedom are
//! reported, and a verdict built on fewer than [`MIN_DOF`] says so.

use serde::Serialize;

use crate::data::{Measurements, Quantity};

/// How one kind's noise was obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum NoiseMethod {
    /// Pooled spread of the trials at each repeated tension.
    Trials,
    /// Pseudo-residuals about a local line through neighbouring tensions.
    Smooth,
    /// No data to estimate it: [`ASSUMED_ANGLE_DEG`] / [`ASSUMED_POSITION_MM`].
    Assumed,
}

/// Standard deviation of one trial's reading, per kind of quantity.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Noise {
    /// Total angle Θ \[deg\].
    pub angle_deg: f64,
    /// Angle of one notch θ_j \[deg\].
    pub notch_angle_deg: f64,
    /// One coordinate of a point \[mm\].
    pub position_mm: f64,
    /// Degrees of freedom behind each estimate (Θ, θ_j, positions; 0: assumed).
    pub dof: [usize; 3],
    /// The estimator of each kind (Θ, θ_j, positions).
    pub method: [NoiseMethod; 3],
}

/// Used where the data have nothing to estimate the noise from.
pub const ASSUMED_ANGLE_DEG: f64 = 1.0;
/// Used where the data have nothing to estimate the noise from.
pub const ASSUMED_POSITION_MM: f64 = 0.05;

/// Fewest degrees of freedom a noise estimate needs before a verdict rests on it without
/// a warning (the 90 % interval of σ from 10 dof spans about ±35 %).
pub const MIN_DOF: usize = 10;

/// Pseudo-residuals beyond this many robust standard deviations are taken for kinks of
/// the curve (tooth closure, snap-through), not noise, and left out (a normal sample
/// keeps 98.8 % of its values; the truncation is corrected for).
const REJECT_SIGMAS: f64 = 2.5;

fn kind(q: &Quantity) -> usize {
    match q {
        Quantity::Theta => 0,
        Quantity::ThetaJ(_) => 1,
        _ => 2,
    }
}

/// The noise of `data`: per kind, whichever of the two estimators has more degrees of
/// freedom (the trial spread on a tie: with trials repeating their tensions it wins; on
/// bench data whose tensions never repeat, where only the zero-tension readings are
/// shared, the smooth curve does), else the assumed value.
pub fn estimate(data: &Measurements) -> Noise {
    choose(data, smooth_curve(data))
}

fn choose(data: &Measurements, smooth: [(f64, usize); 3]) -> Noise {
    let trials = trial_spread(data);
    let mut out = Noise {
        angle_deg: ASSUMED_ANGLE_DEG,
        notch_angle_deg: ASSUMED_ANGLE_DEG,
        position_mm: ASSUMED_POSITION_MM,
        dof: [0; 3],
        method: [NoiseMethod::Assumed; 3],
    };
    for k in 0..3 {
        // An estimate that is not a finite number (sums of squares of readings near the
        // largest f64) counts as none: the noise is then assumed, never infinite.
        let usable = |e: (f64, usize)| if e.0.is_finite() { e } else { (f64::NAN, 0) };
        let (t, s) = (usable(trials[k]), usable(smooth[k]));
        let pick = if t.1 > 0 && t.1 >= s.1 {
            Some((t, NoiseMethod::Trials))
        } else if s.1 > 0 {
            Some((s, NoiseMethod::Smooth))
        } else {
            None
        };
        if let Some(((sd, dof), method)) = pick {
            let assumed = if k == 2 {
                ASSUMED_POSITION_MM
            } else {
                ASSUMED_ANGLE_DEG
            };
            // A floor keeps noiseless (synthetic) data from dividing by zero.
            let sd = sd.max(assumed * 1e-4);
            match k {
                0 => out.angle_deg = sd,
                1 => out.notch_angle_deg = sd,
                _ => out.position_mm = sd,
            }
            out.dof[k] = dof;
            out.method[k] = method;
        }
    }
    out
}

/// Pooled standard deviation over trials of every group and quantity of each kind:
/// `σ² = Σ_groups Σ_trials (v − v̄)² / Σ_groups (T − 1)`, with its degrees of freedom.
pub fn trial_spread(data: &Measurements) -> [(f64, usize); 3] {
    let mut ss = [0.0f64; 3];
    let mut dof = [0usize; 3];
    for g in &data.groups {
        for (q, v) in &g.values {
            if v.len() < 2 {
                continue;
            }
            let k = kind(q);
            let m = v.iter().map(|x| x.1).sum::<f64>() / v.len() as f64;
            ss[k] += v.iter().map(|x| (x.1 - m).powi(2)).sum::<f64>();
            dof[k] += v.len() - 1;
        }
    }
    std::array::from_fn(|k| {
        if dof[k] == 0 {
            (f64::NAN, 0)
        } else {
            ((ss[k] / dof[k] as f64).sqrt(), dof[k])
        }
    })
}

/// The smooth-curve estimate of each kind with its effective degrees of freedom.
///
/// For every (phase, quantity) the readings of all trials are sorted by tension; each
/// interior reading gives the pseudo-residual `ẽ_i = (a y_{i−1} + b y_{i+1} − y_i) /
/// √(a² + b² + 1)`, `a = (x_{i+1} − x_i)/(x_{i+1} − x_{i−1})`, `b = 1 − a` (Gasser et
/// al. 1986), of variance σ² where the curve is locally straight. The robust scale
/// `s₀ = 1.4826 · median |ẽ|` sets a cut at 2.5 s₀; σ² is the mean of ẽ² inside it,
/// divided by the variance of a unit normal truncated there. Neighbouring
/// pseudo-residuals share readings, so n of them carry about `n · 18/35` degrees of
/// freedom (the variance of their mean square is 35/18 times that of n independent
/// squares); that is the number reported.
pub fn smooth_curve(data: &Measurements) -> [(f64, usize); 3] {
    let mut series: std::collections::BTreeMap<(bool, Quantity), Vec<(f64, f64)>> =
        std::collections::BTreeMap::new();
    for g in &data.groups {
        for (q, v) in &g.values {
            let s = series
                .entry((g.phase == sidenotch_model::Phase::Unload, *q))
                .or_default();
            s.extend(v.iter().map(|&(_, y)| (g.force_n, y)));
        }
    }
    let mut pseudo: [Vec<f64>; 3] = Default::default();
    for ((_, q), mut s) in series {
        s.sort_by(|a, b| a.0.total_cmp(&b.0));
        let out = &mut pseudo[kind(&q)];
        for w in s.windows(3) {
            let ((x0, y0), (x1, y1), (x2, y2)) = (w[0], w[1], w[2]);
            let span = x2 - x0;
            let a = if span > 0.0 { (x2 - x1) / span } else { 0.5 };
            let b = 1.0 - a;
            out.push((a * y0 + b * y2 - y1) / (a * a + b * b + 1.0).sqrt());
        }
    }
    pseudo.map(|e| robust_rms(&e))
}

/// σ and effective dof of pseudo-residuals `e` (see [`smooth_curve`]).
fn robust_rms(e: &[f64]) -> (f64, usize) {
    if e.is_empty() {
        return (f64::NAN, 0);
    }
    let mut abs: Vec<f64> = e.iter().map(|x| x.abs()).collect();
    abs.sort_by(f64::total_cmp);
    let n = abs.len();
    let median = if n % 2 == 1 {
        abs[n / 2]
    } else {
        0.5 * (abs[n / 2 - 1] + abs[n / 2])
    };
    let s0 = 1.4826 * median;
    let (kept, c) = if s0 > 0.0 {
        let cut = REJECT_SIGMAS * s0;
        (
            abs.iter()
                .copied()
                .filter(|&x| x <= cut)
                .collect::<Vec<_>>(),
            REJECT_SIGMAS,
        )
    } else {
        (abs, f64::INFINITY)
    };
    let ms = kept.iter().map(|x| x * x).sum::<f64>() / kept.len() as f64;
    // Variance of a unit normal truncated to |z| ≤ c: 1 − 2cφ(c)/(2Φ(c) − 1).
    let truncated = if c.is_finite() {
        let phi = (-0.5 * c * c).exp() / (2.0 * std::f64::consts::PI).sqrt();
        1.0 - 2.0 * c * phi / erf(c / std::f64::consts::SQRT_2)
    } else {
        1.0
    };
    let dof = (kept.len() * 18) / 35;
    ((ms / truncated).sqrt(), dof.max(1))
}

/// The error function (Abramowitz & Stegun 7.1.26, |error| < 1.5e-7).
fn erf(x: f64) -> f64 {
    let t = 1.0 / (1.0 + 0.327_591_1 * x.abs());
    let poly = t
        * (0.254_829_592
            + t * (-0.284_496_736
                + t * (1.421_413_741 + t * (-1.453_152_027 + t * 1.061_405_429))));
    let y = 1.0 - poly * (-x * x).exp();
    if x < 0.0 { -y } else { y }
}

impl Noise {
    /// True when every kind was estimated from repeated trials.
    pub fn from_trials(&self) -> bool {
        self.method.iter().all(|&m| m == NoiseMethod::Trials)
    }

    /// Kinds a verdict uses whose estimate has fewer than [`MIN_DOF`] degrees of freedom
    /// (only kinds the data measure: `measured` = Θ, θ_j, positions present).
    pub fn thin(&self, measured: [bool; 3]) -> Vec<&'static str> {
        const NAMES: [&str; 3] = ["Θ", "θ_j", "positions"];
        (0..3)
            .filter(|&k| measured[k] && self.dof[k] < MIN_DOF)
            .map(|k| NAMES[k])
            .collect()
    }

    /// The caveat a verdict built on this noise needs, if any kind `data` measure rests on
    /// fewer than [`MIN_DOF`] degrees of freedom.
    pub fn caveat(&self, data: &Measurements) -> Option<String> {
        let thin = self.thin(measured_kinds(data));
        (!thin.is_empty()).then(|| {
            format!(
                "the noise of {} rests on fewer than {MIN_DOF} degrees of freedom ({}), so the noise floor and this verdict are uncertain",
                thin.join(" and "),
                self.describe()
            )
        })
    }

    /// One-line description.
    pub fn describe(&self) -> String {
        let src = |k: usize| match self.method[k] {
            NoiseMethod::Trials => format!("from {} dof", self.dof[k]),
            NoiseMethod::Smooth => format!("from {} dof about a smooth curve", self.dof[k]),
            NoiseMethod::Assumed => "assumed".to_string(),
        };
        let mut s = format!("noise per trial: Θ {:.3}° ({})", self.angle_deg, src(0));
        if self.method[2] != NoiseMethod::Assumed || self.method[1] == NoiseMethod::Assumed {
            s.push_str(&format!(
                ", positions {:.4} mm ({})",
                self.position_mm,
                src(2)
            ));
        }
        if self.method[1] != NoiseMethod::Assumed {
            s.push_str(&format!(", θ_j {:.3}° ({})", self.notch_angle_deg, src(1)));
        }
        s
    }
}

/// Which kinds `data` measure (Θ, θ_j, positions).
pub fn measured_kinds(data: &Measurements) -> [bool; 3] {
    let mut m = [false; 3];
    for g in &data.groups {
        for q in g.values.keys() {
            m[kind(q)] = true;
        }
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_distr::{Distribution, Normal};

    #[test]
    fn pooled_standard_deviation() {
        let text = "phase,trial,force_N,quantity,notch,value
load,1,0.5,theta_deg,,10
load,2,0.5,theta_deg,,12
load,1,1.0,theta_deg,,20
load,2,1.0,theta_deg,,20
load,3,1.0,theta_deg,,23
load,1,1.0,x_O2_mm,1,1
";
        let m = Measurements::parse("d.csv", text).unwrap();
        let t = trial_spread(&m);
        // Σ (v − v̄)² = 2 + 6 = 8 over 1 + 2 = 3 dof.
        assert!((t[0].0 - (8.0f64 / 3.0).sqrt()).abs() < 1e-12);
        assert_eq!(t[0].1, 3);
        let n = estimate(&m);
        // Three readings at two tensions give one pseudo-residual (< 3 dof): the trial
        // spread stays.
        assert_eq!(n.method[0], NoiseMethod::Trials);
        assert!((n.angle_deg - (8.0f64 / 3.0).sqrt()).abs() < 1e-12);
        assert_eq!(n.dof, [3, 0, 0]);
        assert_eq!(n.position_mm, ASSUMED_POSITION_MM);
        assert!(!n.from_trials());
        assert_eq!(n.thin([true, false, true]), vec!["Θ", "positions"]);
    }

    /// On a straight line the pseudo-residuals are exactly zero whatever the spacing.
    #[test]
    fn pseudo_residuals_vanish_on_a_line() {
        let mut text = String::from("phase,trial,force_N,quantity,notch,value\n");
        for (i, f) in [0.0, 0.13, 0.2, 0.41, 0.5, 0.77, 0.9].iter().enumerate() {
            text.push_str(&format!(
                "load,{},{f},theta_deg,,{}\n",
                i % 3 + 1,
                5.0 + 40.0 * f
            ));
        }
        let m = Measurements::parse("d.csv", &text).unwrap();
        let s = smooth_curve(&m);
        assert!(s[0].0.abs() < 1e-9, "{}", s[0].0);
        assert_eq!(s[0].1, 5 * 18 / 35);
    }

    /// Non-repeating tensions on a curved, kinked Θ(F): over 20 seeds the estimate is
    /// the per-reading noise (mean within 5 %), and no seed is off by a quarter.
    #[test]
    fn smooth_curve_recovers_the_noise_of_a_kinked_curve() {
        let truth = |f: f64| {
            // Curvature, and a slope change of 60°/N at 0.8 N (a tooth closing).
            80.0 * f - 12.0 * f * f - 60.0 * (f - 0.8).max(0.0)
        };
        let noise = Normal::new(0.0, 0.8).unwrap();
        let mut all = Vec::new();
        for seed in 1..=20 {
            let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(seed);
            let mut text = String::from("phase,trial,force_N,quantity,notch,value\n");
            for trial in 1..=4 {
                for k in 0..30 {
                    let f = 0.05 * k as f64 + 0.011 * trial as f64;
                    let v = truth(f) + noise.sample(&mut rng);
                    text.push_str(&format!("load,{trial},{f:.4},theta_deg,,{v:.4}\n"));
                }
            }
            let m = Measurements::parse("d.csv", &text).unwrap();
            let n = estimate(&m);
            assert_eq!(n.method[0], NoiseMethod::Smooth);
            assert!(n.dof[0] >= MIN_DOF);
            assert!(n.describe().contains("smooth curve"), "{}", n.describe());
            assert!(
                (n.angle_deg - 0.8).abs() < 0.25 * 0.8,
                "seed {seed}: {}",
                n.angle_deg
            );
            all.push(n.angle_deg);
        }
        let mean = all.iter().sum::<f64>() / all.len() as f64;
        assert!((mean - 0.8).abs() < 0.05 * 0.8, "{mean}: {all:?}");
    }

    #[test]
    fn erf_matches_known_values() {
        assert!((erf(1.0) - 0.842_700_79).abs() < 2e-7);
        assert!((erf(-0.5) + 0.520_499_88).abs() < 2e-7);
        assert!((erf(3.5 / std::f64::consts::SQRT_2) - 0.999_534_7).abs() < 2e-7);
    }
}
