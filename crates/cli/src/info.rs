//! `sidenotch info`: the derived geometry of an instrument.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use serde::Serialize;

use sidenotch_model::{Compression, Cut, SectionLaw};

use crate::args::load_instrument;

/// Arguments of `info`.
#[derive(Args, Debug)]
pub struct InfoArgs {
    /// Instrument config (TOML). Default: the paper's sample 1, embedded.
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

#[derive(Serialize)]
struct NotchInfo {
    notch: usize,
    depth_mm: f64,
    beam_length_mm: f64,
    tooth_height_mm: f64,
    area_mm2: f64,
    centroid_mm: f64,
    inertia_mm4: f64,
    l_c_mm: f64,
    y_max_mm: f64,
    closure_angle_deg: f64,
    closure_strain: f64,
    /// Neutral axis at closure, from the tube centre towards the beam (C_A for the
    /// paper's law; from axial balance for the fiber law) \[mm\].
    neutral_axis_at_closure_mm: f64,
    /// Peak tension strain at closure (beam side).
    peak_tension_strain_at_closure: f64,
    /// Peak compression strain at closure (cut side).
    peak_compression_strain_at_closure: f64,
}

#[derive(Serialize)]
struct Info {
    name: String,
    material: String,
    section_law: &'static str,
    cut: &'static str,
    temperature_c: f64,
    reference_temperature_c: f64,
    compression: String,
    wire_compliance_mm_per_n: f64,
    mu: f64,
    hysteresis: bool,
    effects: Vec<String>,
    theta_max_deg: f64,
    backbone_height_mm: f64,
    notches: Vec<NotchInfo>,
}

/// Run `info`: the derived geometry of the config, as text or JSON.
pub fn run(a: InfoArgs) -> Result<()> {
    let inst = load_instrument(a.config.as_deref())?;
    let model = inst.model();
    let info = Info {
        name: model.spec.name.clone(),
        material: model.spec.material.source().to_string(),
        section_law: match model.spec.options.section_law {
            SectionLaw::Paper => "paper",
            SectionLaw::Fiber => "fiber",
        },
        cut: match model.spec.cut {
            Cut::Planar => "planar",
            Cut::OnAxis => "on-axis",
        },
        temperature_c: inst.thermal().temperature_c(),
        reference_temperature_c: inst.thermal().reference_c(),
        compression: match &inst.compression() {
            Compression::Ratio(r) => format!("ratio {r}"),
            Compression::Curve { path, .. } => format!("curve {path}"),
        },
        wire_compliance_mm_per_n: model.wire_compliance_mm_per_n(),
        mu: model.spec.wire.mu,
        hysteresis: model.spec.hysteresis,
        effects: inst
            .effects()
            .iter()
            .map(|e| e.name().to_string())
            .collect(),
        theta_max_deg: model.theta_max_total().to_degrees(),
        backbone_height_mm: model.backbone_height_mm(),
        notches: model
            .notches
            .iter()
            .enumerate()
            .map(|(j, n)| {
                let axis = n.neutral_axis_mm(n.theta_max);
                let (tension, compression) = n.peak_strains(n.theta_max, axis);
                NotchInfo {
                    notch: j + 1,
                    depth_mm: n.spec.depth_mm,
                    beam_length_mm: n.spec.beam_length_mm,
                    tooth_height_mm: n.spec.tooth_height_mm,
                    area_mm2: n.section.area_mm2,
                    centroid_mm: n.section.centroid_mm,
                    inertia_mm4: n.section.inertia_mm4,
                    l_c_mm: n.section.l_c_mm,
                    y_max_mm: n.section.y_max_mm,
                    closure_angle_deg: n.theta_max.to_degrees(),
                    closure_strain: n.closure_strain(),
                    neutral_axis_at_closure_mm: axis,
                    peak_tension_strain_at_closure: tension,
                    peak_compression_strain_at_closure: compression,
                }
            })
            .collect(),
    };
    if a.json {
        println!("{}", serde_json::to_string_pretty(&info)?);
        return Ok(());
    }
    println!(
        "{}: {}, μ = {}, hysteresis {}",
        info.name,
        info.material,
        info.mu,
        if info.hysteresis { "on" } else { "off" }
    );
    println!(
        "section law {}, {} cut, {} °C (law at {} °C), compression {}{}",
        info.section_law,
        info.cut,
        info.temperature_c,
        info.reference_temperature_c,
        info.compression,
        if info.wire_compliance_mm_per_n > 0.0 {
            format!(", wire stretches {:.4} mm/N", info.wire_compliance_mm_per_n)
        } else {
            String::new()
        }
    );
    if !info.effects.is_empty() {
        println!("effects: {}", info.effects.join(", "));
    }
    println!(
        "Θ_max = {:.2}° (Eq. 44), backbone height at rest {:.3} mm",
        info.theta_max_deg, info.backbone_height_mm
    );
    println!(
        " j   g[mm]  L[mm]  h[mm]   A[mm²]   C_A[mm]  I_CA[mm⁴]   l_c[mm]  y_max[mm]  θ_max[°]  ε_close   u_n[mm]  ε_t,close  ε_c,close"
    );
    for n in &info.notches {
        println!(
            "{:2} {:7.3} {:6.3} {:6.3} {:8.5} {:9.5} {:10.6} {:9.5} {:10.5} {:9.3} {:8.4} {:9.5} {:10.4} {:10.4}",
            n.notch,
            n.depth_mm,
            n.beam_length_mm,
            n.tooth_height_mm,
            n.area_mm2,
            n.centroid_mm,
            n.inertia_mm4,
            n.l_c_mm,
            n.y_max_mm,
            n.closure_angle_deg,
            n.closure_strain,
            n.neutral_axis_at_closure_mm,
            n.peak_tension_strain_at_closure,
            n.peak_compression_strain_at_closure
        );
    }
    Ok(())
}
