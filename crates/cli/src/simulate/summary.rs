//! The few lines `simulate` prints for a person at a terminal (`--print summary`): the
//! instrument, the series, Θ at its ends, the snap-throughs, full closure, the files.

use std::fmt::Write;
use std::path::PathBuf;

use sidenotch_model::{LoadPoint, Model, Phase, SnapThrough, StrokePoint, StrokeProfile};

/// `x` with at most `decimals` decimals, without trailing zeros (`3`, `0.49`, `2.775`).
fn short(x: f64, decimals: usize) -> String {
    let s = format!("{x:.decimals$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        &s
    };
    if s == "-0" { "0".into() } else { s.into() }
}

/// The lines naming the table and the figures written.
fn files(out: &mut String, written: &[PathBuf]) {
    let shown = |p: &PathBuf| p.display().to_string();
    let (figures, tables): (Vec<&PathBuf>, Vec<&PathBuf>) = written
        .iter()
        .partition(|p| p.extension().is_some_and(|e| e == "svg" || e == "png"));
    let tables: Vec<String> = tables.into_iter().map(shown).collect();
    let _ = writeln!(out, "  table: {}", tables.join(", "));
    if !figures.is_empty() {
        let figures: Vec<String> = figures.into_iter().map(shown).collect();
        let _ = writeln!(out, "  figures: {}", figures.join(", "));
    }
}

/// The snap-throughs under force control up to the series' largest tension `top`.
fn snap_line(out: &mut String, snaps: &[SnapThrough], top: f64) {
    let within: Vec<&SnapThrough> = snaps.iter().filter(|s| s.force_n <= top).collect();
    if within.is_empty() {
        let beyond = match snaps.first() {
            Some(s) => format!(" (the first is at {} N)", short(s.force_n, 3)),
            None => String::new(),
        };
        let _ = writeln!(
            out,
            "  no snap-through under force control up to {} N{beyond}",
            short(top, 4)
        );
        return;
    }
    let s: Vec<String> = within
        .iter()
        .map(|s| {
            format!(
                "{} N ({:.1}° → {:.1}°)",
                short(s.force_n, 3),
                s.theta_before_rad.to_degrees(),
                s.theta_after_rad.to_degrees()
            )
        })
        .collect();
    let _ = writeln!(
        out,
        "  snap-through under force control at {}",
        s.join(", ")
    );
}

/// The summary of a series of tensions (loading, and unloading with `--unload`).
pub fn forces(
    model: &Model,
    points: &[LoadPoint],
    snaps: &[SnapThrough],
    written: &[PathBuf],
) -> String {
    let name = &model.spec.name;
    let n = model.len();
    let load: Vec<&LoadPoint> = points.iter().filter(|p| p.phase == Phase::Load).collect();
    let unload: Vec<&LoadPoint> = points.iter().filter(|p| p.phase == Phase::Unload).collect();
    let mut out = String::new();
    let (lo, hi) = load
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p.force_n), hi.max(p.force_n))
        });
    let range = if load.is_empty() {
        String::new()
    } else {
        format!(" from {} to {} N", short(lo, 4), short(hi, 4))
    };
    let phases = if unload.is_empty() {
        String::from("loading")
    } else {
        format!("loading, and {} unloading back", unload.len())
    };
    let _ = writeln!(
        out,
        "{name}: {} tensions{range} ({phases}); {n} notches, Θ_max = {:.1}°",
        load.len(),
        model.theta_max_total().to_degrees()
    );
    let at = |p: &LoadPoint| match &p.state {
        Some(s) => format!("{:.1}° at {} N", s.theta_deg(), short(p.force_n, 4)),
        None => format!("no solution at {} N", short(p.force_n, 4)),
    };
    if let (Some(first), Some(last)) = (load.first(), load.last()) {
        let _ = writeln!(out, "  Θ = {} → {}", at(first), at(last));
    }
    if let Some(last) = unload.last() {
        let _ = writeln!(out, "  unloaded: Θ = {}", at(last));
    }
    snap_line(&mut out, snaps, hi);
    let closed = |p: &&&LoadPoint| {
        p.state
            .as_ref()
            .is_some_and(|s| n > 0 && s.closed_notches().len() == n)
    };
    match load.iter().find(closed) {
        Some(p) => {
            let _ = writeln!(
                out,
                "  full closure: every notch closed at {} N (Θ = {:.1}°)",
                short(p.force_n, 4),
                p.state.as_ref().map_or(0.0, |s| s.theta_deg())
            );
        }
        None => {
            let most = load
                .last()
                .and_then(|p| p.state.as_ref())
                .map_or(0, |s| s.closed_notches().len());
            let _ = writeln!(
                out,
                "  full closure not reached: {most} of {n} notches closed at the last tension"
            );
        }
    }
    let missing = points.iter().filter(|p| p.state.is_none()).count();
    if missing > 0 {
        let _ = writeln!(
            out,
            "  the sequential algorithm has no solution at {missing} of {} tensions (status = no_solution)",
            points.len()
        );
    }
    files(&mut out, written);
    out
}

/// The summary of a series of strokes (position control).
pub fn strokes(
    model: &Model,
    solved: &[StrokePoint],
    profile: &StrokeProfile,
    written: &[PathBuf],
) -> String {
    let name = &model.spec.name;
    let n = model.len();
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{name}: {} strokes (position control); {n} notches, Θ_max = {:.1}°",
        solved.len(),
        model.theta_max_total().to_degrees()
    );
    let at = |p: &StrokePoint| {
        format!(
            "{:.1}° at {} mm ({} N)",
            p.state.theta_deg(),
            short(p.stroke_mm, 4),
            short(p.state.force_n, 4)
        )
    };
    if let (Some(first), Some(last)) = (solved.first(), solved.last()) {
        let _ = writeln!(out, "  Θ = {} → {}", at(first), at(last));
    }
    let top = solved.iter().map(|p| p.stroke_mm).fold(0.0, f64::max);
    for (u0, u1, f0, low) in profile.falling_tension().into_iter().filter(|f| f.0 <= top) {
        let _ = writeln!(
            out,
            "  the tension falls from {} N to {} N between {} and {} mm of stroke, where force control snaps through",
            short(f0, 4),
            short(low, 4),
            short(u0, 4),
            short(u1, 4)
        );
    }
    match solved
        .iter()
        .find(|p| n > 0 && p.state.closed_notches().len() == n)
    {
        Some(p) => {
            let _ = writeln!(
                out,
                "  full closure: every notch closed at {} mm of stroke ({} N)",
                short(p.stroke_mm, 4),
                short(p.state.force_n, 4)
            );
        }
        None => {
            let most = solved.last().map_or(0, |p| p.state.closed_notches().len());
            let _ = writeln!(
                out,
                "  full closure not reached: {most} of {n} notches closed at the last stroke"
            );
        }
    }
    files(&mut out, written);
    out
}

#[cfg(test)]
mod tests {
    use super::short;

    #[test]
    fn short_numbers_drop_trailing_zeros_only() {
        assert_eq!(short(3.0, 4), "3");
        assert_eq!(short(0.49, 3), "0.49");
        assert_eq!(short(2.7751, 3), "2.775");
        assert_eq!(short(10.0, 0), "10");
        assert_eq!(short(-0.00001, 3), "0");
        assert_eq!(short(120.0, 2), "120");
    }
}
