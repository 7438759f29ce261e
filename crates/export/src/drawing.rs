//! The SVG shop drawing: the side profile (wire-side wall up, the notches opening
//! upwards), the hidden inner walls, the wire-centre path, ordinate dimensions of every
//! notch edge from the distal tip, notch depths, the corner radius the wire leaves, tube
//! diameter and length, a notch table and the cut notes. Written by hand (plain SVG 1.1),
//! deterministic.

use std::fmt::Write;

use crate::Format;
use crate::geometry::{Pt, Segment, Turn};
use crate::profile::Profile;
use crate::safe_text::{self, Sanitized};

struct Frame {
    scale: f64,
    left: f64,
    top: f64,
    od: f64,
}

impl Frame {
    fn x(&self, x: f64) -> f64 {
        self.left + self.scale * x
    }
    fn y(&self, y: f64) -> f64 {
        self.top + self.scale * (self.od - y)
    }
    fn p(&self, p: Pt) -> String {
        format!("{:.2},{:.2}", self.x(p.x), self.y(p.y))
    }
    /// SVG path data of a chain of segments (Y flipped: counter-clockwise becomes clockwise).
    fn path(&self, segs: &[Segment], close: bool) -> String {
        let mut d = String::new();
        let mut at: Option<Pt> = None;
        for s in segs {
            if at.is_none_or(|a| a.dist(s.start()) > 1e-9) {
                d += &format!("M{} ", self.p(s.start()));
            }
            match *s {
                Segment::Line { to, .. } => d += &format!("L{} ", self.p(to)),
                Segment::Arc { to, turn, .. } => {
                    let r = s.radius().unwrap_or(0.0) * self.scale;
                    let large = u8::from(s.sweep_rad() > std::f64::consts::PI);
                    // SVG's sweep flag 1 = clockwise on screen = counter-clockwise in the part frame.
                    let sweep = u8::from(turn == Turn::Ccw);
                    d += &format!("A{r:.2},{r:.2} 0 {large} {sweep} {} ", self.p(to));
                }
            }
            at = Some(s.end());
        }
        if close {
            d.push('Z');
        }
        d.trim_end().to_string()
    }
}

fn text(out: &mut String, x: f64, y: f64, size: f64, anchor: &str, rotate: bool, body: &str) {
    let rot = if rotate {
        format!(" transform=\"rotate(-90 {x:.2} {y:.2})\"")
    } else {
        String::new()
    };
    let body = safe_text::xml_escape(body);
    let _ = writeln!(
        out,
        "<text x=\"{x:.2}\" y=\"{y:.2}\" font-size=\"{size}\" text-anchor=\"{anchor}\"{rot}>{body}</text>"
    );
}

fn line(out: &mut String, x0: f64, y0: f64, x1: f64, y1: f64, class: &str) {
    let _ = writeln!(
        out,
        "<line class=\"{class}\" x1=\"{x0:.2}\" y1=\"{y0:.2}\" x2=\"{x1:.2}\" y2=\"{y1:.2}\"/>"
    );
}

/// The drawing of a profile with its wire-centre path. User text (the design's name, the
/// material) enters through [`safe_text::clean`] (printable ASCII, replacements added to
/// `report`), and every text is XML-escaped.
pub fn svg(p: &Profile, wire: &[Segment], report: &mut Vec<Sanitized>) -> String {
    let name = safe_text::clean(
        Format::Svg,
        "name",
        &p.name,
        safe_text::SVG_RESERVED,
        report,
    );
    let material = safe_text::clean(
        Format::Svg,
        "material",
        &p.material,
        safe_text::SVG_RESERVED,
        report,
    );
    let od = p.outer_diameter_mm;
    let len = p.length_mm();
    // Edges from the tip, sorted: the scale keeps neighbouring ordinate labels apart.
    let mut edges: Vec<f64> = vec![0.0];
    for n in &p.notches {
        edges.push(n.start_mm);
        edges.push(n.end_mm);
    }
    let min_gap = edges
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::INFINITY, f64::min)
        .max(1e-3);
    let scale = (13.0 / min_gap).clamp(40.0, 150.0);
    let table_rows = p.notches.len() as f64 + 1.0;
    let top = 150.0;
    let f = Frame {
        scale,
        left: 70.0,
        top,
        od,
    };
    let width = (f.x(len) + 90.0).max(760.0);
    let part_bottom = f.y(0.0);
    let height = part_bottom + 110.0 + 16.0 * table_rows + 16.0 * 6.0;
    let mut o = String::new();
    let _ = writeln!(
        o,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width:.0}\" height=\"{height:.0}\" viewBox=\"0 0 {width:.0} {height:.0}\" font-family=\"DejaVu Sans, Arial, sans-serif\">"
    );
    o += "<style>\n.part{fill:#e8ecf2;stroke:#000;stroke-width:1.2}\n.lumen{stroke:#777;stroke-width:0.8;stroke-dasharray:6 3;fill:none}\n.wire{stroke:#1a8f3a;stroke-width:0.8;stroke-dasharray:2 2;fill:none}\n.dim{stroke:#1f4e9c;stroke-width:0.6;fill:none}\n.ext{stroke:#1f4e9c;stroke-width:0.4;fill:none}\ntext{fill:#111}\n</style>\n";
    o += "<defs><marker id=\"a\" viewBox=\"0 0 10 10\" refX=\"10\" refY=\"5\" markerWidth=\"7\" markerHeight=\"7\" orient=\"auto-start-reverse\"><path d=\"M0,0 L10,5 L0,10 z\" fill=\"#1f4e9c\"/></marker></defs>\n";
    o += "<rect width=\"100%\" height=\"100%\" fill=\"#fff\"/>\n";
    text(
        &mut o,
        20.0,
        24.0,
        15.0,
        "start",
        false,
        &format!(
            "{name}: side profile for wire-EDM, mm, geometry id {}",
            crate::sheet::geometry_id(p)
        ),
    );
    text(
        &mut o,
        20.0,
        42.0,
        11.0,
        "start",
        false,
        "X from the distal tip towards the base, Y from the beam-side wall; the wire-side wall is up",
    );
    let _ = writeln!(
        o,
        "<path class=\"part\" d=\"{}\"/>",
        f.path(&p.outline(), true)
    );
    for s in p.lumen_lines() {
        let _ = writeln!(o, "<path class=\"lumen\" d=\"{}\"/>", f.path(&[s], false));
    }
    let _ = writeln!(o, "<path class=\"wire\" d=\"{}\"/>", f.path(wire, false));
    // Ordinate dimensions from the tip, above the part.
    let dim_y = f.y(od) - 40.0;
    line(&mut o, f.x(0.0), f.y(0.0), f.x(0.0), dim_y - 4.0, "ext");
    text(
        &mut o,
        f.x(0.0) + 3.0,
        dim_y - 8.0,
        10.0,
        "start",
        true,
        "0 (tip)",
    );
    for &x in edges.iter().skip(1) {
        line(&mut o, f.x(x), f.y(od) - 3.0, f.x(x), dim_y - 4.0, "ext");
        text(
            &mut o,
            f.x(x) + 3.5,
            dim_y - 8.0,
            10.0,
            "start",
            true,
            &format!("{x:.3}"),
        );
    }
    // Depth of every notch, numbered.
    for (k, n) in p.notches.iter().enumerate() {
        let xm = 0.5 * (n.start_mm + n.end_mm);
        let yb = p.bottom_y_mm(k);
        let _ = writeln!(
            o,
            "<path class=\"dim\" marker-start=\"url(#a)\" marker-end=\"url(#a)\" d=\"M{:.2},{:.2} L{:.2},{:.2}\"/>",
            f.x(xm),
            f.y(od),
            f.x(xm),
            f.y(yb)
        );
        text(
            &mut o,
            f.x(xm),
            f.y(od) - 8.0,
            11.0,
            "middle",
            false,
            &n.index.to_string(),
        );
        let label_x = f.x(xm) - 3.0;
        text(
            &mut o,
            label_x,
            f.y(od) + 0.5 * (f.y(yb) - f.y(od)),
            9.0,
            "middle",
            true,
            &format!("g{} {:.3}", n.index, n.depth_mm),
        );
    }
    // Corner radius callout at notch 1.
    let rho = p.corner_radius_mm();
    let n1 = &p.notches[0];
    let corner = Pt::new(
        n1.start_mm + rho * (1.0 - std::f64::consts::FRAC_1_SQRT_2),
        p.bottom_y_mm(0) + rho * (1.0 - std::f64::consts::FRAC_1_SQRT_2),
    );
    let (cx, cy) = (f.x(corner.x), f.y(corner.y));
    let call_y = part_bottom + 50.0;
    line(&mut o, cx, cy, cx + 12.0, call_y - 4.0, "dim");
    text(
        &mut o,
        cx + 14.0,
        call_y,
        10.0,
        "start",
        false,
        &if rho > p.kerf_radius_mm() + 1e-12 {
            format!(
                "R{rho:.3} typ. (the wire alone leaves R{:.3})",
                p.kerf_radius_mm()
            )
        } else {
            format!("R{rho:.3} typ. = wire radius + spark gap")
        },
    );
    // Tube diameter at the clamp end and the part length below.
    let xr = f.x(len) + 25.0;
    let _ = writeln!(
        o,
        "<path class=\"dim\" marker-start=\"url(#a)\" marker-end=\"url(#a)\" d=\"M{xr:.2},{:.2} L{xr:.2},{:.2}\"/>",
        f.y(od),
        f.y(0.0)
    );
    text(
        &mut o,
        xr + 12.0,
        0.5 * (f.y(od) + f.y(0.0)),
        10.0,
        "middle",
        true,
        &format!("OD {od:.3}"),
    );
    let yl = part_bottom + 28.0;
    let _ = writeln!(
        o,
        "<path class=\"dim\" marker-start=\"url(#a)\" marker-end=\"url(#a)\" d=\"M{:.2},{yl:.2} L{:.2},{yl:.2}\"/>",
        f.x(0.0),
        f.x(len)
    );
    text(
        &mut o,
        0.5 * (f.x(0.0) + f.x(len)),
        yl - 4.0,
        10.0,
        "middle",
        false,
        &format!(
            "{len:.3} (clamp {:.3} from {:.3})",
            p.settings.clamp_length_mm,
            p.notched_length_mm()
        ),
    );
    // Notch table.
    let mut ty = call_y + 36.0;
    let columns = [20.0, 80.0, 150.0, 220.0, 310.0, 390.0, 480.0];
    let head = [
        "notch",
        "start",
        "end",
        "opening L",
        "depth g",
        "beam OD−g",
        "tooth h",
    ];
    for (x, h) in columns.iter().zip(head) {
        text(&mut o, *x, ty, 10.5, "start", false, h);
    }
    for n in &p.notches {
        ty += 16.0;
        let cells = [
            n.index.to_string(),
            format!("{:.3}", n.start_mm),
            format!("{:.3}", n.end_mm),
            format!("{:.3}", n.opening_mm()),
            format!("{:.3}", n.depth_mm),
            format!("{:.3}", od - n.depth_mm),
            format!("{:.3}", n.tooth_height_mm),
        ];
        for (x, c) in columns.iter().zip(cells) {
            text(&mut o, *x, ty, 10.5, "start", false, &c);
        }
    }
    let s = &p.settings;
    let notes = [
        format!(
            "Tube OD {od:.3} / ID {:.3} mm, {material}. Tolerance ±{:.3} mm unless stated.",
            p.inner_diameter_mm, s.tolerance_mm
        ),
        format!(
            "Wire {:.3} mm, spark gap {:.3} mm, kerf radius {:.3} mm; compensation {}.",
            s.wire_diameter_mm,
            s.spark_gap_mm,
            p.kerf_radius_mm(),
            s.compensation.as_str()
        ),
        "Every notch cuts through the whole tube, perpendicular to this view, from the wire-side wall.".to_string(),
        "Dashed grey: inner walls (hidden). Dotted green: wire-centre path with lead-in, air moves and lead-out.".to_string(),
    ];
    ty += 10.0;
    for n in notes {
        ty += 16.0;
        text(&mut o, 20.0, ty, 10.5, "start", false, &n);
    }
    o += "</svg>\n";
    o
}
