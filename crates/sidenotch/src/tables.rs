//! Tables of solved states: the CSV and JSON of `sidenotch simulate` (docs/formats.md §3)
//! and the measurement CSV of docs/formats.md §2.

use serde::Serialize;
use sidenotch_model::{LoadPoint, Model, Residuals, SnapThrough, State};

pub use sidenotch_measure::data::num;

fn closed_list(s: &State) -> String {
    s.closed_notches()
        .iter()
        .map(|j| j.to_string())
        .collect::<Vec<_>>()
        .join(";")
}

/// The per-force table: Θ, every θ_j, every point O0–O3, F_app1, closed notches; with
/// `strokes` (one per point) a first column `stroke_mm`.
pub fn table_csv(model: &Model, points: &[LoadPoint], strokes: Option<&[f64]>) -> String {
    let n = model.len();
    let mut head = Vec::new();
    if strokes.is_some() {
        head.push("stroke_mm".to_string());
    }
    head.extend([
        "phase".to_string(),
        "force_N".into(),
        "status".into(),
        "theta_deg".into(),
        "f_app1_N".into(),
        "closed".into(),
        "multiple_equilibria".into(),
        "stuck".into(),
    ]);
    head.extend((1..=n).map(|j| format!("theta_{j}_deg")));
    for j in 1..=n {
        for p in ["O0", "O1", "O2", "O3"] {
            head.push(format!("x_{p}_{j}_mm"));
            head.push(format!("y_{p}_{j}_mm"));
        }
    }
    let mut out = head.join(",");
    out.push('\n');
    for (i, lp) in points.iter().enumerate() {
        let mut row = Vec::with_capacity(head.len());
        if let Some(u) = strokes {
            row.push(num(u[i]));
        }
        row.push(lp.phase.as_str().to_string());
        row.push(num(lp.force_n));
        match &lp.state {
            Some(s) => {
                row.push("ok".into());
                row.push(num(s.theta_deg()));
                row.push(num(s.f_app1_n));
                row.push(closed_list(s));
                row.push(s.multiple_equilibria.to_string());
                row.push(s.stuck.to_string());
                row.extend(s.notches.iter().map(|nt| num(nt.theta_rad.to_degrees())));
                for nt in &s.notches {
                    for p in [nt.o0, nt.o1, nt.o2, nt.o3] {
                        row.push(num(p[0]));
                        row.push(num(p[1]));
                    }
                }
            }
            None => {
                row.push("no_solution".into());
                row.extend(std::iter::repeat_n(String::new(), 5 + n + 8 * n));
            }
        }
        out += &row.join(",");
        out.push('\n');
    }
    out
}

/// The states as measurements (docs/formats.md §2, trial 1): Θ, every θ_j and the corners
/// O2/O3 of every notch, so that a simulation can be fed to `compare`.
pub fn measurements_csv(points: &[LoadPoint]) -> String {
    let mut out = String::from("phase,trial,force_N,quantity,notch,value\n");
    for lp in points {
        let Some(s) = &lp.state else { continue };
        let (ph, f) = (lp.phase.as_str(), num(lp.force_n));
        out += &format!("{ph},1,{f},theta_deg,,{}\n", num(s.theta_deg()));
        for (j, nt) in s.notches.iter().enumerate() {
            let j = j + 1;
            out += &format!(
                "{ph},1,{f},theta_j_deg,{j},{}\n",
                num(nt.theta_rad.to_degrees())
            );
            out += &format!("{ph},1,{f},x_O2_mm,{j},{}\n", num(nt.o2[0]));
            out += &format!("{ph},1,{f},y_O2_mm,{j},{}\n", num(nt.o2[1]));
            out += &format!("{ph},1,{f},x_O3_mm,{j},{}\n", num(nt.o3[0]));
            out += &format!("{ph},1,{f},y_O3_mm,{j},{}\n", num(nt.o3[1]));
        }
    }
    out
}

#[derive(Serialize)]
struct NotchJson {
    notch: usize,
    theta_deg: f64,
    kappa_per_mm: f64,
    moment_nmm: f64,
    beam_moment_nmm: f64,
    contact_moment_nmm: f64,
    strain: f64,
    neutral_axis_mm: f64,
    peak_tension_strain: f64,
    peak_compression_strain: f64,
    e_eq_mpa: f64,
    beta_rad: f64,
    normal_force_n: f64,
    friction_force_n: f64,
    tension_n: f64,
    closed: bool,
    o0_mm: [f64; 2],
    o1_mm: [f64; 2],
    o2_mm: [f64; 2],
    o3_mm: [f64; 2],
}

#[derive(Serialize)]
struct StateJson {
    #[serde(skip_serializing_if = "Option::is_none")]
    stroke_mm: Option<f64>,
    phase: &'static str,
    force_n: f64,
    status: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    note: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    theta_deg: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    f_app1_n: Option<f64>,
    closed: Vec<usize>,
    multiple_equilibria: bool,
    stuck: bool,
    #[serde(skip_serializing_if = "Option::is_none")]
    residuals: Option<Residuals>,
    notches: Vec<NotchJson>,
}

#[derive(Serialize)]
struct SnapJson {
    force_n: f64,
    theta_before_deg: f64,
    theta_after_deg: f64,
}

#[derive(Serialize)]
struct ReportJson<'a> {
    name: &'a str,
    config: &'a str,
    solver: &'static str,
    theta_max_deg: f64,
    backbone_height_mm: f64,
    snap_throughs: Vec<SnapJson>,
    states: Vec<StateJson>,
}

/// The machine-readable report of `simulate --json` (with `strokes`, one per point, each
/// state also carries its `stroke_mm`).
pub fn table_json(
    model: &Model,
    config: &str,
    snaps: &[SnapThrough],
    points: &[LoadPoint],
    strokes: Option<&[f64]>,
) -> String {
    let states = points
        .iter()
        .enumerate()
        .map(|(i, lp)| {
            let s = lp.state.as_ref();
            StateJson {
                stroke_mm: strokes.map(|u| u[i]),
                phase: lp.phase.as_str(),
                force_n: lp.force_n,
                status: if s.is_some() { "ok" } else { "no_solution" },
                note: lp.note.as_ref().map(ToString::to_string),
                theta_deg: s.map(|s| s.theta_deg()),
                f_app1_n: s.map(|s| s.f_app1_n),
                closed: s.map(|s| s.closed_notches()).unwrap_or_default(),
                multiple_equilibria: s.is_some_and(|s| s.multiple_equilibria),
                stuck: s.is_some_and(|s| s.stuck),
                residuals: s.map(|s| s.residuals),
                notches: s
                    .map(|s| {
                        s.notches
                            .iter()
                            .enumerate()
                            .map(|(j, n)| NotchJson {
                                notch: j + 1,
                                theta_deg: n.theta_rad.to_degrees(),
                                kappa_per_mm: n.kappa_per_mm,
                                moment_nmm: n.moment_nmm,
                                beam_moment_nmm: n.beam_moment_nmm,
                                contact_moment_nmm: n.contact_moment_nmm,
                                strain: n.strain,
                                neutral_axis_mm: n.neutral_axis_mm,
                                peak_tension_strain: n.peak_tension_strain,
                                peak_compression_strain: n.peak_compression_strain,
                                e_eq_mpa: n.e_eq_mpa,
                                beta_rad: n.beta_rad,
                                normal_force_n: n.normal_force_n,
                                friction_force_n: n.friction_force_n,
                                tension_n: n.tension_n,
                                closed: n.closed,
                                o0_mm: n.o0,
                                o1_mm: n.o1,
                                o2_mm: n.o2,
                                o3_mm: n.o3,
                            })
                            .collect()
                    })
                    .unwrap_or_default(),
            }
        })
        .collect();
    let report = ReportJson {
        name: &model.spec.name,
        config,
        solver: match model.spec.options.solver {
            sidenotch_model::SolverKind::Path => "path",
            sidenotch_model::SolverKind::Sequential => "sequential",
        },
        theta_max_deg: model.theta_max_total().to_degrees(),
        backbone_height_mm: model.backbone_height_mm(),
        snap_throughs: snaps
            .iter()
            .map(|s| SnapJson {
                force_n: s.force_n,
                theta_before_deg: s.theta_before_rad.to_degrees(),
                theta_after_deg: s.theta_after_rad.to_degrees(),
            })
            .collect(),
        states,
    };
    serde_json::to_string_pretty(&report).expect("the report serializes") + "\n"
}

#[cfg(test)]
mod tests {
    use super::*;
    use sidenotch_model::{Solver, samples};

    fn history() -> (sidenotch_model::Instrument, Vec<LoadPoint>) {
        let inst = samples::instrument("sample-1").expect("embedded sample");
        let points = Solver::new(inst.model())
            .history(&[0.0, 0.5, 1.0, 1.5, 1.0, 0.5])
            .expect("sample 1 solves");
        (inst, points)
    }

    #[test]
    fn the_table_has_a_row_per_point_and_the_columns_of_every_notch() {
        let (inst, points) = history();
        let csv = table_csv(inst.model(), &points, None);
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines.len(), 1 + points.len());
        let columns = lines[0].split(',').count();
        assert!(lines[1..].iter().all(|l| l.split(',').count() == columns));
        let n = inst.notches().len();
        assert!(lines[0].contains(&format!("theta_{n}_deg")), "{}", lines[0]);
    }

    #[test]
    fn the_measurement_csv_reads_back_as_the_states_it_came_from() {
        let (_, points) = history();
        let text = measurements_csv(&points);
        let m = sidenotch_measure::Measurements::parse("simulated.csv", &text)
            .expect("the measurement CSV is a valid measurement file");
        let states = points.iter().filter(|p| p.state.is_some()).count();
        assert_eq!(m.groups.len(), states);
        let first = points[1].state.as_ref().expect("solved");
        let g = m
            .groups
            .iter()
            .find(|g| g.phase == points[1].phase && g.force_n == points[1].force_n)
            .expect("the group of the second point");
        let theta = g.values[&sidenotch_measure::Quantity::Theta][0].1;
        assert!(
            (theta - first.theta_deg()).abs() < 1e-6,
            "{theta} vs {}",
            first.theta_deg()
        );
    }

    #[test]
    fn numbers_are_short_and_exact_to_nine_decimals() {
        assert_eq!(num(0.5), "0.5");
        assert_eq!(num(2.0), "2");
        assert_eq!(num(-0.0), "0");
        assert_eq!(num(-1e-12), "0");
        assert_eq!(num(1.0 / 3.0), "0.333333333");
        assert_eq!(num(f64::NAN), "");
    }
}
