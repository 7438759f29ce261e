//! The side profile of the tube as it is to be cut, in the cut-file frame of
//! docs/formats.md §4: X along the axis from the distal tip (X = 0) towards the base, Y
//! across the tube from the beam-side wall (Y = 0) to the wire-side wall (Y = OD). Notch j
//! removes X ∈ [start_j, start_j + L_j], Y ∈ [OD − g_j, OD], with its bottom corners
//! rounded by the wire.

use sidenotch_model::{Cut, Instrument, MaterialChoice};

use crate::error::{ExportError, Result};
use crate::geometry::{Pt, Segment, Turn};
use crate::limits::{
    MAX_NOTCHES, MAX_OUTER_DIAMETER_MM, MAX_PART_LENGTH_MM, MAX_WIRE_PATH_MM, shown_mm,
};
use crate::settings::CutSettings;

/// One notch as cut.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct NotchCut {
    /// j (1 = the most distal notch).
    pub index: usize,
    /// Distal edge of the notch, from the tip \[mm\].
    pub start_mm: f64,
    /// Proximal edge of the notch, from the tip \[mm\].
    pub end_mm: f64,
    /// Depth from the wire-side wall g_j \[mm\].
    pub depth_mm: f64,
    /// Height of the tooth distal of the notch h_j \[mm\].
    pub tooth_height_mm: f64,
}

impl NotchCut {
    /// Opening along the axis L_j \[mm\].
    pub fn opening_mm(&self) -> f64 {
        self.end_mm - self.start_mm
    }
}

/// The instrument's side profile with the settings of the cut.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    /// Instrument name (from the config).
    pub name: String,
    /// The config's file name (without its folder, so that the files do not depend on
    /// where the command was run from).
    pub source: String,
    /// Tube outer diameter \[mm\].
    pub outer_diameter_mm: f64,
    /// Tube inner diameter \[mm\].
    pub inner_diameter_mm: f64,
    /// Notches from the tip.
    pub notches: Vec<NotchCut>,
    /// Cut settings (wire, gap, approach, clamp, compensation).
    pub settings: CutSettings,
    /// Material, as the sheet states it.
    pub material: String,
    /// The EDM depth offset the config models (`depth_offset` effect), if any \[mm\].
    pub modelled_depth_offset_mm: Option<f64>,
}

impl Profile {
    /// The profile of a validated instrument; refuses notches the wire cannot cut as
    /// drawn (an opening narrower than the cut, a depth shallower than the corner radius).
    pub fn new(inst: &Instrument, settings: &CutSettings) -> Result<Profile> {
        settings.validate()?;
        if inst.cut() == Cut::OnAxis {
            return Err(ExportError::Input {
                field: format!("{}: tube.cut", inst.source()),
                message: "\"on-axis\" notches have radial cut faces (a laser pointing at the tube axis); a wire-EDM cut is a plane through the tube, so these files would cut a different beam: export a planar design (cut = \"planar\"), or send the laser shop the notch table of `sidenotch info`".into(),
            });
        }
        let od = inst.outer_diameter_mm();
        if !(od.is_finite() && od > 0.0 && od <= MAX_OUTER_DIAMETER_MM) {
            return Err(ExportError::input(
                format!("{}: tube.outer_diameter_mm", inst.source()),
                format!(
                    "a {} mm tube: at most {MAX_OUTER_DIAMETER_MM} mm can be cut",
                    shown_mm(od)
                ),
            ));
        }
        if inst.notches().len() > MAX_NOTCHES {
            return Err(ExportError::input(
                format!("{}: notches", inst.source()),
                format!("{} notches: at most {MAX_NOTCHES}", inst.notches().len()),
            ));
        }
        let rho = settings.corner_radius_mm();
        let r = settings.kerf_radius_mm();
        // Every length is bounded before anything is built from it (limits.rs).
        for (k, n) in inst.notches().iter().enumerate() {
            let field = |f: &str| format!("{}: notches[{}].{f}", inst.source(), k + 1);
            for (f, what, v) in [
                ("beam_length_mm", "opening", n.beam_length_mm),
                ("tooth_height_mm", "tooth height", n.tooth_height_mm),
            ] {
                if !(v.is_finite() && v >= 0.0) {
                    return Err(ExportError::input(
                        field(f),
                        format!("{what} {v} mm: must be zero or a positive number of mm"),
                    ));
                }
                if v > MAX_PART_LENGTH_MM {
                    return Err(ExportError::input(
                        field(f),
                        format!(
                            "{what} {} mm: at most {MAX_PART_LENGTH_MM} mm (the longest part that is cut)",
                            shown_mm(v)
                        ),
                    ));
                }
            }
            if !n.depth_mm.is_finite() {
                return Err(ExportError::input(
                    field("depth_mm"),
                    format!("depth {} mm is not a number of mm", n.depth_mm),
                ));
            }
        }
        let notched: f64 = inst
            .notches()
            .iter()
            .map(|n| n.tooth_height_mm + n.beam_length_mm)
            .sum();
        let part = notched + settings.clamp_length_mm;
        if part > MAX_PART_LENGTH_MM {
            return Err(ExportError::input(
                format!("{}: notches", inst.source()),
                format!(
                    "part length {} mm ({} mm of notches and teeth + {} mm clamp): at most {MAX_PART_LENGTH_MM} mm",
                    shown_mm(part),
                    shown_mm(notched),
                    shown_mm(settings.clamp_length_mm)
                ),
            ));
        }
        let mut x = 0.0;
        let mut notches = Vec::with_capacity(inst.notches().len());
        for (k, n) in inst.notches().iter().enumerate() {
            let j = k + 1;
            let field = |f: &str| format!("{}: notches[{j}].{f}", inst.source());
            if n.beam_length_mm < 2.0 * rho - 1e-12 {
                let why = if rho > r + 1e-12 {
                    format!("two corners of radius {rho:.3} mm (--corner-radius)")
                } else {
                    format!(
                        "the cut of a {:.3} mm wire with {:.3} mm spark gap on each side",
                        settings.wire_diameter_mm, settings.spark_gap_mm
                    )
                };
                return Err(ExportError::input(
                    field("beam_length_mm"),
                    format!(
                        "opening {:.3} mm is narrower than {why}: {:.3} mm",
                        n.beam_length_mm,
                        2.0 * rho
                    ),
                ));
            }
            if n.depth_mm < rho - 1e-12 {
                return Err(ExportError::input(
                    field("depth_mm"),
                    format!(
                        "depth {:.3} mm is less than the corner radius {rho:.3} mm the wire leaves at the notch bottom",
                        n.depth_mm
                    ),
                ));
            }
            if n.depth_mm >= od {
                return Err(ExportError::input(
                    field("depth_mm"),
                    format!("depth {:.3} mm cuts the {od:.3} mm tube in two", n.depth_mm),
                ));
            }
            x += n.tooth_height_mm;
            notches.push(NotchCut {
                index: j,
                start_mm: x,
                end_mm: x + n.beam_length_mm,
                depth_mm: n.depth_mm,
                tooth_height_mm: n.tooth_height_mm,
            });
            x += n.beam_length_mm;
        }
        if notches.is_empty() {
            return Err(ExportError::input(
                format!("{}: notches", inst.source()),
                "an instrument without notches has nothing to cut",
            ));
        }
        let material = match &inst.material() {
            MaterialChoice::Linear { youngs_modulus_mpa } => {
                format!("linear elastic, E = {youngs_modulus_mpa} MPa")
            }
            MaterialChoice::Preset {
                name,
                plateau_scale,
            } => {
                let mut m = format!("superelastic NiTi (model preset `{name}`");
                if (*plateau_scale - 1.0).abs() > 1e-12 {
                    m += &format!(", plateau scale {plateau_scale}");
                }
                m + ")"
            }
            MaterialChoice::Curve { path, .. } => {
                format!("superelastic NiTi (measured curve `{path}`)")
            }
        };
        let modelled_depth_offset_mm = inst.effect("depth_offset").and_then(|e| {
            e.params()
                .iter()
                .find(|p| p.name == "dg_mm")
                .map(|p| p.value)
        });
        let profile = Profile {
            name: inst.name().to_string(),
            source: std::path::Path::new(&inst.source())
                .file_name()
                .map(|f| f.to_string_lossy().into_owned())
                .unwrap_or_else(|| inst.source().to_string()),
            outer_diameter_mm: od,
            inner_diameter_mm: inst.inner_diameter_mm(),
            notches,
            settings: settings.clone(),
            material,
            modelled_depth_offset_mm,
        };
        profile.check_wire_path(&crate::toolpath::toolpath(&profile), inst.source())?;
        Ok(profile)
    }

    /// The programmed wire path within [`MAX_WIRE_PATH_MM`]; the message breaks it down
    /// and names the largest part (every part is bounded on its own already, so only many
    /// deep notches with a large clearance get here). `source` names the config.
    pub(crate) fn check_wire_path(&self, path: &crate::Toolpath, source: &str) -> Result<()> {
        let total: f64 = path.blocks.iter().map(|b| b.seg.length()).sum();
        if total <= MAX_WIRE_PATH_MM {
            return Ok(());
        }
        let s = &self.settings;
        let n = self.notches.len() as f64;
        let leads = s.lead_in_mm + s.lead_out_mm;
        let air = 2.0 * n * s.clearance_mm;
        let walls: f64 = self.notches.iter().map(|c| 2.0 * c.depth_mm).sum();
        let along = (total - leads - air - walls).max(0.0);
        let parts = [
            ("--lead-in", leads),
            ("--clearance", air),
            ("notches[].depth_mm", walls),
            ("notches", along),
        ];
        let field = parts
            .iter()
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .map(|p| p.0)
            .unwrap_or("notches");
        let field = if field.starts_with("--") {
            field.to_string()
        } else {
            format!("{source}: {field}")
        };
        Err(ExportError::input(
            field,
            format!(
                "wire path {total:.0} mm: at most {MAX_WIRE_PATH_MM} mm (the program would hold {} moves): lead-in + lead-out {leads:.0} mm, {} notches entered through the {:.3} mm clearance {air:.0} mm, notch walls {walls:.0} mm, along the tube {along:.0} mm",
                path.blocks.len(),
                self.notches.len(),
                s.clearance_mm
            ),
        ))
    }

    /// True when the material is a superelastic preset whose name says it is annealed.
    pub fn is_annealed_preset(&self) -> bool {
        self.material.contains("annealed")
    }

    /// Radius of the notch-bottom corners \[mm\].
    pub fn corner_radius_mm(&self) -> f64 {
        self.settings.corner_radius_mm()
    }

    /// Wire radius + spark gap \[mm\].
    pub fn kerf_radius_mm(&self) -> f64 {
        self.settings.kerf_radius_mm()
    }

    /// Proximal end of the last notch \[mm\].
    pub fn notched_length_mm(&self) -> f64 {
        self.notches.last().map(|n| n.end_mm).unwrap_or(0.0)
    }

    /// Length of the part: notched length + clamp \[mm\].
    pub fn length_mm(&self) -> f64 {
        self.notched_length_mm() + self.settings.clamp_length_mm
    }

    /// Y of the bottom of notch j (0-based index) \[mm\].
    pub fn bottom_y_mm(&self, k: usize) -> f64 {
        self.outer_diameter_mm - self.notches[k].depth_mm
    }

    /// The edge of notch `k` (0-based) as it is to be cut, travelled from the tip side:
    /// down the distal wall, round the corner, along the bottom, round the corner, up the
    /// proximal wall, from the wire-side wall back to it. Zero-length pieces are left out.
    pub fn notch_contour(&self, k: usize) -> Vec<Segment> {
        let n = &self.notches[k];
        let od = self.outer_diameter_mm;
        let yb = self.bottom_y_mm(k);
        let rho = self.corner_radius_mm();
        let (s, e) = (n.start_mm, n.end_mm);
        let pieces = [
            Segment::line(Pt::new(s, od), Pt::new(s, yb + rho)),
            Segment::arc(
                Pt::new(s, yb + rho),
                Pt::new(s + rho, yb),
                Pt::new(s + rho, yb + rho),
                Turn::Ccw,
            ),
            Segment::line(Pt::new(s + rho, yb), Pt::new(e - rho, yb)),
            Segment::arc(
                Pt::new(e - rho, yb),
                Pt::new(e, yb + rho),
                Pt::new(e - rho, yb + rho),
                Turn::Ccw,
            ),
            Segment::line(Pt::new(e, yb + rho), Pt::new(e, od)),
        ];
        pieces.into_iter().filter(|p| p.length() > 1e-12).collect()
    }

    /// The closed side outline of the finished part, counter-clockwise from the tip's
    /// beam-side corner: along the beam-side wall to the base, up, and back along the
    /// wire-side wall through every notch.
    pub fn outline(&self) -> Vec<Segment> {
        let od = self.outer_diameter_mm;
        let len = self.length_mm();
        let mut out = vec![
            Segment::line(Pt::new(0.0, 0.0), Pt::new(len, 0.0)),
            Segment::line(Pt::new(len, 0.0), Pt::new(len, od)),
        ];
        let mut x = len;
        for k in (0..self.notches.len()).rev() {
            let n = &self.notches[k];
            out.push(Segment::line(Pt::new(x, od), Pt::new(n.end_mm, od)));
            out.extend(self.notch_contour(k).iter().rev().map(Segment::reversed));
            x = n.start_mm;
        }
        out.push(Segment::line(Pt::new(x, od), Pt::new(0.0, od)));
        out.push(Segment::line(Pt::new(0.0, od), Pt::new(0.0, 0.0)));
        out
    }

    /// X of the notch wall at height `y` (on the corner arc below its straight part).
    fn wall_x(&self, k: usize, y: f64, distal: bool) -> f64 {
        let n = &self.notches[k];
        let rho = self.corner_radius_mm();
        let yc = self.bottom_y_mm(k) + rho;
        let inset = if y >= yc {
            0.0
        } else {
            rho - (rho * rho - (yc - y) * (yc - y)).max(0.0).sqrt()
        };
        if distal {
            n.start_mm + inset
        } else {
            n.end_mm - inset
        }
    }

    /// The tube's inner walls (hidden in the side view) as lines, interrupted where a
    /// notch cuts through them.
    pub fn lumen_lines(&self) -> Vec<Segment> {
        let od = self.outer_diameter_mm;
        let t = 0.5 * (od - self.inner_diameter_mm);
        let mut out = Vec::new();
        for y in [t, od - t] {
            let mut x0 = 0.0;
            for k in 0..self.notches.len() {
                if self.bottom_y_mm(k) < y {
                    let x1 = self.wall_x(k, y, true);
                    if x1 > x0 + 1e-12 {
                        out.push(Segment::line(Pt::new(x0, y), Pt::new(x1, y)));
                    }
                    x0 = self.wall_x(k, y, false);
                }
            }
            out.push(Segment::line(Pt::new(x0, y), Pt::new(self.length_mm(), y)));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn sample(name: &str) -> Instrument {
        sidenotch_model::samples::instrument(name).unwrap()
    }

    #[test]
    fn notches_sit_where_the_frame_puts_them() {
        let p = Profile::new(&sample("sample-1"), &CutSettings::default()).unwrap();
        // Tooth 1 spans [0, h1], notch 1 [h1, h1 + L1], tooth 2 next.
        assert_relative_eq!(p.notches[0].start_mm, 2.19, epsilon = 1e-12);
        assert_relative_eq!(p.notches[0].end_mm, 2.19 + 1.14, epsilon = 1e-12);
        assert_relative_eq!(p.notches[1].start_mm, 2.19 + 1.14 + 0.77, epsilon = 1e-12);
        let total: f64 = [
            2.19, 1.14, 0.77, 1.14, 0.75, 1.17, 0.79, 1.3, 0.77, 1.29, 0.81, 1.32,
        ]
        .iter()
        .sum();
        assert_relative_eq!(p.notched_length_mm(), total, epsilon = 1e-12);
        assert_relative_eq!(p.length_mm(), total + 10.0, epsilon = 1e-12);
    }

    #[test]
    fn the_outline_is_closed_and_encloses_the_tube_minus_the_notches() {
        let p = Profile::new(&sample("sample-2"), &CutSettings::default()).unwrap();
        let o = p.outline();
        for w in o.windows(2) {
            assert!(w[0].end().dist(w[1].start()) < 1e-12);
        }
        assert!(o.last().unwrap().end().dist(o[0].start()) < 1e-12);
        // Shoelace area with the arcs' segments: tube rectangle minus notch areas, each
        // notch losing ρ²(1 − π/4) per rounded corner.
        let mut pts = Vec::new();
        for s in &o {
            s.sample(1e-3, &mut pts);
        }
        let area: f64 = pts.windows(2).map(|w| w[0].cross(w[1])).sum::<f64>() * 0.5;
        let rho = p.corner_radius_mm();
        let notch_area: f64 = p
            .notches
            .iter()
            .map(|n| {
                n.opening_mm() * n.depth_mm - 2.0 * rho * rho * (1.0 - std::f64::consts::FRAC_PI_4)
            })
            .sum();
        // Chords of 1 µm under-count each arc by about 10⁻⁸ mm².
        assert_relative_eq!(area, p.length_mm() * 2.3 - notch_area, epsilon = 1e-5);
    }

    #[test]
    fn wires_too_wide_or_corners_too_deep_are_refused_with_the_field() {
        let mut file = sample("sample-2").to_file();
        file.notches[2].beam_length_mm = 0.25;
        let text = toml::to_string(&file).unwrap();
        let inst =
            Instrument::from_toml_str(&text, "narrow.toml", std::path::Path::new("."), "narrow")
                .unwrap();
        let wide = CutSettings::default();
        let e = Profile::new(&inst, &wide).unwrap_err().to_string();
        assert!(
            e.starts_with("narrow.toml: notches[3].beam_length_mm: opening 0.250 mm is narrower"),
            "{e}"
        );
        let neg = CutSettings {
            spark_gap_mm: -0.01,
            ..CutSettings::default()
        };
        let e = Profile::new(&inst, &neg).unwrap_err().to_string();
        assert!(e.starts_with("--spark-gap"), "{e}");
    }
}
