//! `sidenotch info`: the derived geometry of an instrument.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use serde::Serialize;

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
}

#[derive(Serialize)]
struct Info {
    name: String,
    material: String,
    mu: f64,
    hysteresis: bool,
    effects: Vec<String>,
    theta_max_deg: f64,
    backbone_height_mm: f64,
    notches: Vec<NotchInfo>,
}

pub fn run(a: InfoArgs) -> Result<()> {
    let inst = load_instrument(a.config.as_deref())?;
    let model = inst.model()?;
    let info = Info {
        name: model.spec.name.clone(),
        material: model.spec.material.source().to_string(),
        mu: model.spec.wire.mu,
        hysteresis: model.spec.hysteresis,
        effects: inst.effects.iter().map(|e| e.name().to_string()).collect(),
        theta_max_deg: model.theta_max_total().to_degrees(),
        backbone_height_mm: model.backbone_height_mm(),
        notches: model
            .notches
            .iter()
            .enumerate()
            .map(|(j, n)| NotchInfo {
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
                closure_strain: n.section.closure_strain(),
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
    if !info.effects.is_empty() {
        println!("effects: {}", info.effects.join(", "));
    }
    println!(
        "Θ_max = {:.2}° (Eq. 44), backbone height at rest {:.3} mm",
        info.theta_max_deg, info.backbone_height_mm
    );
    println!(
        " j   g[mm]  L[mm]  h[mm]   A[mm²]   C_A[mm]  I_CA[mm⁴]   l_c[mm]  y_max[mm]  θ_max[°]  ε_close"
    );
    for n in &info.notches {
        println!(
            "{:2} {:7.3} {:6.3} {:6.3} {:8.5} {:9.5} {:10.6} {:9.5} {:10.5} {:9.3} {:8.4}",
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
            n.closure_strain
        );
    }
    Ok(())
}
