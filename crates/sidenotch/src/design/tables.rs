//! evaluations.csv and pareto.csv of a design run.

use sidenotch_measure::data::num;
use sidenotch_optimizer::{DesignOutcome, DesignProblem, constraint_names};

use crate::error::{Error, Result};

/// The bytes of a table built in memory.
fn finish(w: csv::Writer<Vec<u8>>, table: &'static str) -> Result<Vec<u8>> {
    w.into_inner().map_err(|e| Error::table(table, e))
}

/// evaluations.csv: every design evaluated, one row each (its origin, feasibility, the
/// responses, the most violated constraint, the dimensions of every notch).
pub fn evaluations_csv(problem: &DesignProblem, outcome: &DesignOutcome) -> Result<Vec<u8>> {
    let n_max = outcome.layouts.iter().map(|l| l.n).max().unwrap_or(0);
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header: Vec<String> = [
        "id",
        "origin",
        "n",
        "feasible",
        "violation",
        "force_N",
        "force_merit_N",
        "length_mm",
        "peak_strain",
        "theta_max_deg",
        "envelope_mm",
        "extent_mm",
        "o23_max_mm",
        "closure_strain_max",
        "snap",
        "most_violated",
        "failure",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for d in ["depth", "beam_length", "tooth_height"] {
        header.extend((1..=n_max).map(|j| format!("{d}_{j}_mm")));
    }
    w.write_record(&header)
        .map_err(|e| Error::table("evaluations.csv", e))?;
    for (id, rec) in outcome.records.iter().enumerate() {
        let e = &rec.evaluation;
        let names = constraint_names(problem, e.n);
        let worst =
            e.g.iter()
                .enumerate()
                .filter(|(_, g)| **g > 0.0)
                .max_by(|a, b| a.1.total_cmp(b.1))
                .map(|(i, _)| names[i].clone())
                .unwrap_or_default();
        let r = e.responses.as_ref();
        let opt = |v: Option<f64>| v.map(num).unwrap_or_default();
        let mut row = vec![
            id.to_string(),
            rec.origin.as_str().to_string(),
            e.n.to_string(),
            e.feasible().to_string(),
            num(e.violation()),
            opt(r.and_then(|r| r.force_n)),
            opt(r.map(|r| r.force_merit_n)),
            opt(r.map(|r| r.length_mm)),
            opt(r.map(|r| r.peak_strain)),
            opt(r.map(|r| r.theta_max_rad.to_degrees())),
            opt(r.map(|r| r.envelope.measure(problem.envelope))),
            opt(r.map(|r| r.envelope.extent_mm)),
            opt(r.map(|r| r.envelope.o23_mm)),
            opt(r.map(|r| r.closure_strain.iter().cloned().fold(0.0, f64::max))),
            r.map(|r| r.snap.to_string()).unwrap_or_default(),
            worst,
            e.failure.clone().unwrap_or_default(),
        ];
        for k in 0..3 {
            for j in 0..n_max {
                row.push(if j < e.n {
                    num(e.x[k * e.n + j])
                } else {
                    String::new()
                });
            }
        }
        w.write_record(&row)
            .map_err(|e| Error::table("evaluations.csv", e))?;
    }
    finish(w, "evaluations.csv")
}

/// pareto.csv: the Pareto front (`front`: indices into the outcome's records), one row
/// per design with its dimensions as `depth/beam/tooth` per notch.
pub fn pareto_csv(outcome: &DesignOutcome, front: &[usize]) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record([
        "evaluation_id",
        "n",
        "force_N",
        "length_mm",
        "peak_strain",
        "design",
    ])
    .map_err(|e| Error::table("pareto.csv", e))?;
    for &i in front {
        let e = &outcome.records[i].evaluation;
        let r = e.responses.as_ref().expect("feasible");
        let dims: Vec<String> = (0..e.n)
            .map(|j| {
                format!(
                    "{}/{}/{}",
                    num(e.x[j]),
                    num(e.x[e.n + j]),
                    num(e.x[2 * e.n + j])
                )
            })
            .collect();
        w.write_record([
            i.to_string(),
            e.n.to_string(),
            num(r.force_merit_n),
            num(r.length_mm),
            num(r.peak_strain),
            dims.join(" "),
        ])
        .map_err(|e| Error::table("pareto.csv", e))?;
    }
    finish(w, "pareto.csv")
}
