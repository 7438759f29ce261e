//! The DXF drawing: R12 `LINE`/`ARC` entities in mm, 1:1, in the cut-file frame. Layers:
//! `CUT` the notch edges as the part is to be cut (not the wire centre), `OUTLINE` the
//! closed side outline of the finished part, `LUMEN` the hidden inner walls, `WIRE` the
//! wire-centre path with lead-in, air moves and lead-out (for reference; CAM ignores it).
//! No timestamps: the drawing's dates are fixed, so the same input gives the same bytes.

use dxf::entities::{Arc, Entity, EntityType, Line};
use dxf::enums::AcadVersion;
use dxf::tables::Layer;
use dxf::{Color, Drawing, Point};

use crate::Format;
use crate::error::{ExportError, Result};
use crate::geometry::{Pt, Segment, Turn};
use crate::profile::Profile;
use crate::safe_text::{self, Sanitized};

/// Layer names and their ACI colours.
pub const LAYERS: [(&str, u8); 4] = [("CUT", 1), ("OUTLINE", 7), ("LUMEN", 8), ("WIRE", 3)];

/// A segment with its layer, as written and as read back.
#[derive(Debug, Clone, PartialEq)]
pub struct LayerSegment {
    /// Layer name.
    pub layer: String,
    /// Geometry (arcs counter-clockwise, as DXF stores them).
    pub seg: Segment,
}

fn entity(layer: &str, seg: &Segment) -> Entity {
    let specific = match *seg {
        Segment::Line { from, to } => EntityType::Line(Line::new(
            Point::new(from.x, from.y, 0.0),
            Point::new(to.x, to.y, 0.0),
        )),
        Segment::Arc { .. } => {
            // DXF arcs run counter-clockwise from the start angle to the end angle.
            let ccw = match *seg {
                Segment::Arc { turn: Turn::Cw, .. } => seg.reversed(),
                _ => *seg,
            };
            let (from, to, c) = match ccw {
                Segment::Arc {
                    from, to, centre, ..
                } => (from, to, centre),
                Segment::Line { from, to } => (from, to, from),
            };
            let a0 = (from.y - c.y).atan2(from.x - c.x).to_degrees();
            let a1 = (to.y - c.y).atan2(to.x - c.x).to_degrees();
            EntityType::Arc(Arc::new(
                Point::new(c.x, c.y, 0.0),
                seg.radius().unwrap_or(0.0),
                a0.rem_euclid(360.0),
                a1.rem_euclid(360.0),
            ))
        }
    };
    let mut e = Entity::new(specific);
    e.common.layer = layer.to_string();
    e
}

/// The segments of every layer, in the order they are written.
pub fn layers(p: &Profile, wire: &[Segment]) -> Vec<LayerSegment> {
    let mut out = Vec::new();
    // An arc is stored as centre, radius and angles: its ends are put on the circle of
    // its mean radius (program coordinates are rounded), so the file reads back exactly.
    let on_circle = |s: &Segment| match *s {
        Segment::Arc {
            from,
            to,
            centre,
            turn,
        } => {
            let r = s.radius().unwrap_or(0.0);
            let put = |p: Pt| centre.plus(p.minus(centre).unit().scale(r));
            Segment::arc(put(from), put(to), centre, turn)
        }
        line => line,
    };
    let mut add = |layer: &str, segs: &[Segment]| {
        out.extend(segs.iter().map(|s| LayerSegment {
            layer: layer.to_string(),
            seg: on_circle(s),
        }))
    };
    for k in 0..p.notches.len() {
        add("CUT", &p.notch_contour(k));
    }
    add("OUTLINE", &p.outline());
    add("LUMEN", &p.lumen_lines());
    add("WIRE", wire);
    out
}

/// Write the drawing. Layer names are the only text the drawing holds (no text
/// entities; the header has fixed values only); each enters through
/// [`safe_text::clean`] (printable ASCII without the characters AutoCAD refuses in a
/// name), replacements added to `report`.
pub fn write(segments: &[LayerSegment], report: &mut Vec<Sanitized>) -> Result<Vec<u8>> {
    let mut d = Drawing::new();
    d.header.version = AcadVersion::R12;
    // Fixed dates (the DXF epoch, the same in every time zone) instead of "now".
    let epoch = |_: ()| {
        use chrono::TimeZone;
        chrono::Local
            .with_ymd_and_hms(1900, 1, 1, 0, 0, 0)
            .earliest()
    };
    if let Some(t) = epoch(()) {
        d.header.creation_date = t;
        d.header.update_date = t;
    }
    d.header.default_drawing_units = dxf::enums::Units::Millimeters;
    d.header.drawing_units = dxf::enums::DrawingUnits::Metric;
    let mut layer_name = |name: &str| {
        safe_text::clean(
            Format::Dxf,
            "layer",
            name,
            safe_text::DXF_NAME_RESERVED,
            report,
        )
        .into_owned()
    };
    for (name, aci) in LAYERS {
        d.add_layer(Layer {
            name: layer_name(name),
            color: Color::from_index(aci),
            ..Default::default()
        });
    }
    for s in segments {
        d.add_entity(entity(&layer_name(&s.layer), &s.seg));
    }
    let mut bytes = Vec::new();
    d.save(&mut bytes)
        .map_err(|e| ExportError::Dxf(e.to_string()))?;
    Ok(bytes)
}

/// Read a drawing back: its `LINE` and `ARC` entities with their layers (other entities
/// are reported as an error, so nothing is dropped silently).
pub fn read(bytes: &[u8]) -> Result<Vec<LayerSegment>> {
    let mut cursor = std::io::Cursor::new(bytes);
    let d = Drawing::load(&mut cursor).map_err(|e| ExportError::Dxf(e.to_string()))?;
    let mut out = Vec::new();
    for e in d.entities() {
        let seg = match &e.specific {
            EntityType::Line(l) => Segment::line(Pt::new(l.p1.x, l.p1.y), Pt::new(l.p2.x, l.p2.y)),
            EntityType::Arc(a) => {
                let c = Pt::new(a.center.x, a.center.y);
                let at = |deg: f64| {
                    let t = deg.to_radians();
                    Pt::new(c.x + a.radius * t.cos(), c.y + a.radius * t.sin())
                };
                Segment::arc(at(a.start_angle), at(a.end_angle), c, Turn::Ccw)
            }
            other => {
                return Err(ExportError::Dxf(format!(
                    "unexpected entity on layer {}: {other:?}",
                    e.common.layer
                )));
            }
        };
        out.push(LayerSegment {
            layer: e.common.layer.clone(),
            seg,
        });
    }
    Ok(out)
}

/// The largest distance between corresponding points of two segment lists (arcs compared
/// counter-clockwise, as DXF stores them); `None` if they differ in count, layer or kind.
pub fn max_difference(a: &[LayerSegment], b: &[LayerSegment]) -> Option<f64> {
    if a.len() != b.len() {
        return None;
    }
    let norm = |s: &Segment| match *s {
        Segment::Arc { turn: Turn::Cw, .. } => s.reversed(),
        _ => *s,
    };
    let mut worst: f64 = 0.0;
    for (x, y) in a.iter().zip(b) {
        if x.layer != y.layer {
            return None;
        }
        let (sx, sy) = (norm(&x.seg), norm(&y.seg));
        match (sx, sy) {
            (Segment::Line { .. }, Segment::Line { .. }) => {}
            (Segment::Arc { centre: c0, .. }, Segment::Arc { centre: c1, .. }) => {
                worst = worst.max(c0.dist(c1));
            }
            _ => return None,
        }
        worst = worst
            .max(sx.start().dist(sy.start()))
            .max(sx.end().dist(sy.end()));
    }
    Some(worst)
}
