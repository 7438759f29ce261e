//! `sidenotch info`: the derived geometry of an instrument.

use std::path::PathBuf;

use crate::args::load_instrument;
use anyhow::Result;
use clap::Args;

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

/// Run `info`: the derived geometry of the config, as text or JSON.
pub fn run(a: InfoArgs) -> Result<()> {
    let inst = load_instrument(a.config.as_deref())?;
    let info = sidenotch::info::info(&inst);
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
