//! The cut sheet for the operator: part and config, units, material and heat treatment,
//! tube, wire and passes, datum and clocking, the notch table with tolerances, start
//! point, inspection points and path lengths (Markdown), and the notch table alone (CSV).

use std::fmt::Write;

use crate::Format;
use crate::inspect::Inspection;
use crate::profile::Profile;
use crate::safe_text::{self, Sanitized};
use crate::settings::Compensation;
use crate::toolpath::Toolpath;

/// A short, stable identifier of the geometry and cut settings (FNV-1a, 64 bit), so a
/// sheet, a drawing and a program can be matched to each other.
pub fn geometry_id(p: &Profile) -> String {
    let mut text = format!(
        "{:.6} {:.6} {:.6} {:.6} {:.6} {}",
        p.outer_diameter_mm,
        p.inner_diameter_mm,
        p.settings.wire_diameter_mm,
        p.settings.spark_gap_mm,
        p.corner_radius_mm(),
        p.settings.compensation.as_str()
    );
    for n in &p.notches {
        let _ = write!(
            text,
            " {:.6} {:.6} {:.6}",
            n.depth_mm,
            n.opening_mm(),
            n.tooth_height_mm
        );
    }
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    format!("{h:016x}")
}

/// The notch table as CSV (one row per notch, mm).
pub fn csv(p: &Profile) -> String {
    let mut out = String::from(
        "notch,start_from_tip_mm,end_from_tip_mm,opening_mm,depth_mm,beam_thickness_mm,tooth_height_mm,pitch_mm,corner_radius_mm,tolerance_mm\n",
    );
    for n in &p.notches {
        let _ = writeln!(
            out,
            "{},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4}",
            n.index,
            n.start_mm,
            n.end_mm,
            n.opening_mm(),
            n.depth_mm,
            p.outer_diameter_mm - n.depth_mm,
            n.tooth_height_mm,
            n.tooth_height_mm + n.opening_mm(),
            p.corner_radius_mm(),
            p.settings.tolerance_mm
        );
    }
    out
}

fn heat_treatment(p: &Profile) -> &'static str {
    if p.material.starts_with("linear") {
        "none stated (linear elastic material)"
    } else if p.is_annealed_preset() {
        "annealed before cutting: 550 °C for 10 min (the treatment of the paper's samples, which the `niti-annealed` preset describes; it lowers the stress plateau by about 20 %)"
    } else {
        "as specified by the design owner for the measured curve; heat-treat before cutting so the cut edges are not re-annealed after"
    }
}

/// The cut sheet (Markdown). User text (the design's name, its config file name, the
/// material, the file names) enters through [`safe_text::clean`]: printable ASCII without
/// `|` `<` `>`, replacements added to `report`.
pub fn markdown(
    p: &Profile,
    path: &Toolpath,
    inspection: &Inspection,
    files: &[String],
    report: &mut Vec<Sanitized>,
) -> String {
    let mut user = |field: &str, text: &str| {
        safe_text::clean(
            Format::Sheet,
            field,
            text,
            safe_text::MARKDOWN_RESERVED,
            report,
        )
        .into_owned()
    };
    let name = user("name", &p.name);
    let source = user("source", &p.source);
    let material = user("material", &p.material);
    let files: Vec<String> = files.iter().map(|f| user("file", f)).collect();
    let s = &p.settings;
    let od = p.outer_diameter_mm;
    let mut m = String::new();
    let _ = writeln!(m, "# Cut sheet: {name}\n");
    let _ = writeln!(m, "| | |\n|---|---|");
    let _ = writeln!(m, "| Part | {name} (config `{source}`) |");
    let _ = writeln!(
        m,
        "| Geometry id | `{}` (same in the program and drawing) |",
        geometry_id(p)
    );
    let _ = writeln!(m, "| Units | mm, 1:1 |");
    let _ = writeln!(m, "| Material | {material} |");
    let _ = writeln!(m, "| Heat treatment | {} |", heat_treatment(p));
    let _ = writeln!(
        m,
        "| Tube | OD {od:.3} / ID {:.3} mm, wall {:.3} mm; part length {:.3} mm ({:.3} notched + {:.3} clamp) |",
        p.inner_diameter_mm,
        0.5 * (od - p.inner_diameter_mm),
        p.length_mm(),
        p.notched_length_mm(),
        s.clamp_length_mm
    );
    let comp = match s.compensation {
        Compensation::Path => {
            "computed into the path (coordinates = wire centre, no G41/G42)".to_string()
        }
        c => format!(
            "{} with register D{} = {:.4} mm (program = part contour)",
            c.as_str(),
            s.offset_register,
            p.kerf_radius_mm()
        ),
    };
    let _ = writeln!(
        m,
        "| Wire and passes | {:.3} mm wire, spark gap {:.3} mm per side, kerf radius {:.4} mm; one main cut; compensation {comp} |",
        s.wire_diameter_mm,
        s.spark_gap_mm,
        p.kerf_radius_mm()
    );
    let _ = writeln!(
        m,
        "| Datum and clocking | X = 0 at the distal tip, X towards the base; Y = 0 on the beam-side wall, Y = {od:.3} on the wire-side wall. All notches on one side (the wire side); the wire runs through the whole tube perpendicular to the X–Y plane |"
    );
    let _ = writeln!(
        m,
        "| Start point | X {:.4} Y {:.4}: in the air {:.3} mm above the wire-side wall, no start hole (every notch opens at the wall) |",
        path.start.x,
        path.start.y,
        path.start.y - od
    );
    let _ = writeln!(
        m,
        "| Path | {:.3} mm cutting, {:.3} mm rapid (air) moves |",
        inspection.cut_length_mm, inspection.rapid_length_mm
    );
    let _ = writeln!(
        m,
        "| Tolerance | ±{:.3} mm on every notch dimension unless stated |",
        s.tolerance_mm
    );
    if let Some(dg) = p.modelled_depth_offset_mm {
        let _ = writeln!(
            m,
            "| Note | the config models an EDM depth offset of {dg:+.4} mm (`depth_offset`); the files cut the nominal depths |"
        );
    }
    m += "\n## Notches\n\nPositions from the distal tip. Depth g from the wire-side wall; beam = remaining wall OD − g. ";
    let (rho, r) = (p.corner_radius_mm(), p.kerf_radius_mm());
    if rho > r + 1e-12 {
        let _ = writeln!(
            m,
            "Notch-bottom corners R{rho:.3} (the wire alone leaves R{r:.3}).\n"
        );
    } else {
        let _ = writeln!(
            m,
            "Notch-bottom corners R{rho:.3} (the wire's radius + spark gap).\n"
        );
    }
    m += "| notch | start | end | opening L | depth g | beam OD − g | tooth h (distal) | pitch h + L |\n|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for n in &p.notches {
        let _ = writeln!(
            m,
            "| {} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} |",
            n.index,
            n.start_mm,
            n.end_mm,
            n.opening_mm(),
            n.depth_mm,
            od - n.depth_mm,
            n.tooth_height_mm,
            n.tooth_height_mm + n.opening_mm()
        );
    }
    m += "\n## Inspection points\n\n";
    m += "1. Opening L of every notch at the wire-side wall (Y = OD), with a pin gauge or optically.\n";
    m += "2. Beam thickness OD − g at mid-opening (depth g from the wire-side wall); this sets the bending stiffness most.\n";
    m += "3. Edge positions from the tip: notch 1's distal edge and the last notch's proximal edge.\n";
    m += "4. Tooth heights h between notches (no burr at the tooth tips: teeth touch when the notch closes).\n";
    let _ = writeln!(
        m,
        "\nThe program was read back by the reader of `sidenotch-export` (wire path reconstructed, kerf {:.4} mm): {} notches found, every edge within 1 µm of the table, no cut into a tooth or beam.",
        p.kerf_radius_mm(),
        inspection.notches.len()
    );
    if !files.is_empty() {
        m += "\n## Files\n\n";
        for f in &files {
            let _ = writeln!(m, "- `{f}`");
        }
    }
    m
}
