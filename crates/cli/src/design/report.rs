//! The text report of a design run.

use std::path::PathBuf;

use sidenotch_model::Instrument;
use sidenotch_optimizer::{DesignOutcome, DesignProblem, Verification};

use super::args::short;
use sidenotch_measure::data::num;

pub(super) fn print_report(
    problem: &DesignProblem,
    outcome: &DesignOutcome,
    inst: &Instrument,
    v: &Verification,
    files: &[PathBuf],
) {
    let chosen = outcome.design();
    println!(
        "sidenotch-design: {:.1}° in a {} mm lumen; tube {} × {} mm, {}, μ = {}",
        problem.target_rad.to_degrees(),
        num(problem.lumen_mm),
        num(problem.base.outer_diameter_mm()),
        num(problem.base.inner_diameter_mm()),
        problem.material_name(),
        num((problem.mu() * 1e4).round() / 1e4)
    );
    let length: f64 = inst
        .notches()
        .iter()
        .map(|t| t.beam_length_mm + t.tooth_height_mm)
        .sum();
    match v.force_n {
        Some(f) => println!(
            "design: {} notches, bending length {:.2} mm, reaches {:.1}° at {:.3} N (limit {} N)",
            inst.notches().len(),
            length,
            problem.target_rad.to_degrees(),
            f,
            num(problem.max_force_n)
        ),
        None => println!(
            "design: {} notches, bending length {:.2} mm, does not reach the target below {} N",
            inst.notches().len(),
            length,
            num(problem.max_force_n)
        ),
    }
    println!("   j   depth g   opening L   tooth h   beam OD−g   [mm]");
    for (j, t) in inst.notches().iter().enumerate() {
        println!(
            "  {:>2}   {:>7.4}   {:>9.4}   {:>7.4}   {:>9.4}",
            j + 1,
            t.depth_mm,
            t.beam_length_mm,
            t.tooth_height_mm,
            inst.outer_diameter_mm() - t.depth_mm
        );
    }
    println!(
        "constraints, checked by the forward model on {} forces from the written design.toml:",
        v.forces_checked
    );
    for c in &v.constraints {
        let rel = match c.bound {
            sidenotch_optimizer::verify::Bound::Max => "≤",
            sidenotch_optimizer::verify::Bound::Min => "≥",
        };
        println!(
            "  {:<17} {:>9} {rel} {:<7} {:<4} margin {:>8}  {}",
            c.name,
            short(c.value),
            short(c.limit),
            c.unit.split(' ').next().unwrap_or(""),
            short(c.margin),
            if c.ok { "ok" } else { "VIOLATED" }
        );
    }
    if let Some(y) = &chosen.yield_estimate {
        let fails: Vec<String> = y.failures.iter().map(|(k, v)| format!("{k} {v}")).collect();
        println!(
            "yield under ±{} mm EDM errors on every notch dimension: {:.1} % ({}/{} parts, 95 % interval {:.1}–{:.1} %){}",
            num(y.tolerance_mm),
            100.0 * y.yield_fraction,
            y.passed,
            y.samples,
            100.0 * y.interval_95.0,
            100.0 * y.interval_95.1,
            if fails.is_empty() {
                String::new()
            } else {
                format!("; failing: {}", fails.join(", "))
            }
        );
    }
    println!("closing order under loading: {:?}", v.closing_order);
    let stages: Vec<String> = outcome
        .stages
        .iter()
        .map(|st| {
            format!(
                "{} {} in {:.1} s ({:.0}/s)",
                st.stage,
                st.evaluations,
                st.seconds,
                st.evaluations as f64 / st.seconds.max(1e-9)
            )
        })
        .collect();
    println!(
        "search: {} candidates in {:.1} s ({:.0}/s on {} threads: {}); {}",
        outcome.evaluations,
        outcome.seconds,
        outcome.evaluations as f64 / outcome.seconds.max(1e-9),
        outcome.threads,
        stages.join(", "),
        outcome.choice
    );
    let names: Vec<String> = files.iter().map(|p| p.display().to_string()).collect();
    println!("wrote {}", names.join(", "));
}
