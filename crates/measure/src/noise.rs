//! The measurement noise, estimated from the spread of the trials (pooled variance).

use serde::Serialize;

use crate::data::{Measurements, Quantity};

/// Standard deviation of one trial's reading, per kind of quantity.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Noise {
    /// Total angle Θ \[deg\].
    pub angle_deg: f64,
    /// Angle of one notch θ_j \[deg\].
    pub notch_angle_deg: f64,
    /// One coordinate of a point \[mm\].
    pub position_mm: f64,
    /// Degrees of freedom behind each estimate (0: assumed).
    pub dof: [usize; 3],
}

/// Used where the data have no repeated trials.
pub const ASSUMED_ANGLE_DEG: f64 = 1.0;
/// Used where the data have no repeated trials.
pub const ASSUMED_POSITION_MM: f64 = 0.05;

/// Pooled standard deviation over trials of every group and quantity of each kind:
/// `σ² = Σ_groups Σ_trials (v − v̄)² / Σ_groups (T − 1)`. A kind without repeated trials
/// gets the assumed value (`dof = 0`).
pub fn estimate(data: &Measurements) -> Noise {
    let mut ss = [0.0f64; 3];
    let mut dof = [0usize; 3];
    for g in &data.groups {
        for (q, v) in &g.values {
            if v.len() < 2 {
                continue;
            }
            let k = match q {
                Quantity::Theta => 0,
                Quantity::ThetaJ(_) => 1,
                _ => 2,
            };
            let m = v.iter().map(|x| x.1).sum::<f64>() / v.len() as f64;
            ss[k] += v.iter().map(|x| (x.1 - m).powi(2)).sum::<f64>();
            dof[k] += v.len() - 1;
        }
    }
    let sd = |k: usize, assumed: f64| {
        if dof[k] == 0 {
            assumed
        } else {
            // A floor keeps noiseless (synthetic) data from dividing by zero.
            (ss[k] / dof[k] as f64).sqrt().max(assumed * 1e-4)
        }
    };
    Noise {
        angle_deg: sd(0, ASSUMED_ANGLE_DEG),
        notch_angle_deg: sd(1, ASSUMED_ANGLE_DEG),
        position_mm: sd(2, ASSUMED_POSITION_MM),
        dof,
    }
}

impl Noise {
    /// True when every kind was estimated from repeated trials.
    pub fn from_trials(&self) -> bool {
        self.dof.iter().all(|&d| d > 0)
    }

    /// One-line description.
    pub fn describe(&self) -> String {
        let src = |d: usize| {
            if d > 0 {
                format!("from {d} dof")
            } else {
                "assumed".to_string()
            }
        };
        format!(
            "noise per trial: Θ {:.3}° ({}), positions {:.4} mm ({})",
            self.angle_deg,
            src(self.dof[0]),
            self.position_mm,
            src(self.dof[2])
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
        let n = estimate(&m);
        // Σ (v − v̄)² = 2 + 6 = 8 over 1 + 2 = 3 dof.
        assert!((n.angle_deg - (8.0f64 / 3.0).sqrt()).abs() < 1e-12);
        assert_eq!(n.dof, [3, 0, 0]);
        assert_eq!(n.position_mm, ASSUMED_POSITION_MM);
        assert!(!n.from_trials());
    }
}
