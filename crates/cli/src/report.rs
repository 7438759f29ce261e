//! The self-contained HTML report of `compare --report`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::Result;
use sidenotch_measure::{Comparison, Diagnosis, Measurements};
use sidenotch_model::Instrument;

use crate::compare::{ignored_text, metrics_text};
use crate::files::Session;

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// An SVG file's content, to be placed inline.
fn inline_svg(session: &Session, path: &Path) -> String {
    let text = std::fs::read_to_string(session.current(path)).unwrap_or_default();
    match text.find("<svg") {
        Some(k) => text[k..].to_string(),
        None => String::new(),
    }
}

/// Write the report: metrics, plots (inline SVG), residual map, diagnosis.
pub fn write(
    session: &Session,
    path: &Path,
    inst: &Instrument,
    data: &Measurements,
    c: &Comparison,
    d: &Diagnosis,
    figures: &[PathBuf],
) -> Result<()> {
    let svgs: Vec<&PathBuf> = figures
        .iter()
        .filter(|p| p.extension().is_some_and(|e| e == "svg"))
        .collect();
    let mut h = String::new();
    let title = format!("{} against {}", inst.name(), data.file);
    let _ = write!(
        h,
        "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>sidenotch: {t}</title>\n<style>body{{font-family:sans-serif;max-width:1600px;margin:2em auto;padding:0 1em;color:#222}}pre{{background:#f6f6f6;padding:1em;overflow-x:auto}}table{{border-collapse:collapse}}td,th{{border:1px solid #ccc;padding:.3em .6em;text-align:right}}th{{background:#eee}}td:first-child,th:first-child{{text-align:left}}svg{{max-width:100%;height:auto}}.verdict{{font-size:1.1em;background:#eef6ee;padding:.8em;border-left:4px solid #4a4}}</style></head><body>\n<h1>{t}</h1>\n<p>sidenotch {v}; config {src}; {g} tensions, {q} measured quantities.</p>\n",
        t = esc(&title),
        v = env!("CARGO_PKG_VERSION"),
        src = esc(inst.source()),
        g = data.groups.len(),
        q = c.residual_count
    );
    let _ = write!(
        h,
        "<h2>Metrics</h2>\n<pre>{}</pre>\n<p><b>{}</b></p>\n",
        esc(&metrics_text(c)),
        esc(&c.summary.text)
    );
    for note in ignored_text(data) {
        let _ = writeln!(h, "<p>{}</p>", esc(&note));
    }
    for svg in &svgs {
        let stem = svg
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let caption = match stem.as_str() {
            "residual-map" => "Residual map (notch × tension)",
            "residual-map-angle" => "Residual map (notch × bend angle Θ)",
            _ => "Shapes and Θ(F)",
        };
        let _ = write!(h, "<h2>{caption}</h2>\n{}\n", inline_svg(session, svg));
    }
    for p in [&d.features.vs_tension, &d.features.vs_angle]
        .into_iter()
        .flatten()
    {
        let (axis, unit) = if p.axis == "tension_n" {
            ("tension", "N")
        } else {
            ("bend angle Θ", "°")
        };
        let _ = write!(
            h,
            "<h3>Θ residual along {axis}</h3>\n<table><tr><th>{axis} [{unit}]</th><th>mean residual [°]</th><th>tensions</th><th>significant</th></tr>\n"
        );
        for b in &p.bins {
            let _ = writeln!(
                h,
                "<tr><td>{:.2}–{:.2}</td><td>{:+.2}</td><td>{}</td><td>{}</td></tr>",
                b.range[0],
                b.range[1],
                b.mean_residual_deg,
                b.count,
                if b.significant { "yes" } else { "" }
            );
        }
        let changes: Vec<String> = p
            .sign_changes
            .iter()
            .map(|x| format!("{x:.2} {unit}"))
            .collect();
        let _ = writeln!(
            h,
            "</table>\n<p>Sign changes: {}.</p>",
            if changes.is_empty() {
                "none".to_string()
            } else {
                changes.join(", ")
            }
        );
    }
    let _ = write!(
        h,
        "<h2>Diagnosis</h2>\n<p class=\"verdict\">{}</p>\n<p>Residual: {}</p>\n",
        esc(&d.verdict),
        esc(&d.features.text)
    );
    for w in &d.warnings {
        let _ = writeln!(h, "<p><b>Warning:</b> {}</p>", esc(w));
    }
    if let Some(p) = &d.baseline.predictive {
        let _ = writeln!(h, "<p>Config as given: {}.</p>", esc(&p.describe()));
    }
    h += "<table><tr><th>candidate</th><th>ΔBIC</th><th>position RMSE [mm]</th><th>angle RMSE [°]</th><th>parameters</th><th>credited</th><th>signature</th></tr>\n";
    for cand in &d.candidates {
        let params: Vec<String> = cand
            .params
            .iter()
            .map(|(k, v)| format!("{k} = {v:.4}"))
            .collect();
        let _ = writeln!(
            h,
            "<tr><td>{}</td><td>{:.1}</td><td>{}</td><td>{}</td><td>{}</td><td style=\"text-align:left\">{}</td><td style=\"text-align:left\">{}</td></tr>",
            esc(&cand.effect),
            cand.delta_bic,
            cand.metrics
                .all
                .position_rmse_mm
                .map(|p| format!("{p:.3}"))
                .unwrap_or_default(),
            cand.metrics
                .all
                .angle_rmse_deg
                .map(|a| format!("{a:.2}"))
                .unwrap_or_default(),
            esc(&params.join(", ")),
            esc(&match cand.why_not() {
                Some(w) => format!("no: {w}"),
                None if cand.eligible => "yes".to_string(),
                None => "not significant".to_string(),
            }),
            esc(&cand.signature)
        );
    }
    h += "</table>\n";
    for sk in &d.skipped {
        let _ = writeln!(
            h,
            "<p>Not tried: {} ({}).</p>",
            esc(&sk.effect),
            esc(&sk.reason)
        );
    }
    h += "</body></html>\n";
    session.write(path, h)
}
