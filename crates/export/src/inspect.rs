//! Inspection of a wire path against the part: the region the wire removes is the set of
//! points within the kerf radius (wire radius + spark gap) of its centre. From that region
//! alone each notch's position, opening and depth are measured, and every point of the
//! path is checked against the part's material (teeth, beams, clamp).

use crate::geometry::Pt;
use crate::machine::{Run, WireMove};
use crate::profile::Profile;

/// Sampling step along the wire path \[mm\] (the edge error it leaves is step²/(8 r),
/// below 10⁻⁶ µm).
const STEP_MM: f64 = 2e-4;

/// One notch as the wire cut it.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MeasuredNotch {
    /// Distal edge at the wire-side wall (Y = OD) \[mm\].
    pub start_mm: f64,
    /// Proximal edge at the wire-side wall \[mm\].
    pub end_mm: f64,
    /// Distal edge halfway down the straight part of the walls \[mm\].
    pub start_mid_mm: f64,
    /// Proximal edge halfway down the straight part of the walls \[mm\].
    pub end_mid_mm: f64,
    /// Depth from the wire-side wall \[mm\].
    pub depth_mm: f64,
    /// Program lines of the cut, first and last.
    pub lines: (usize, usize),
}

/// Where the wire came closest to cutting into the part.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Intrusion {
    /// How far the kerf reaches into material \[mm\] (≤ 0: it does not).
    pub depth_mm: f64,
    /// Program line.
    pub line: usize,
    /// Wire-centre position.
    pub at_mm: [f64; 2],
    /// `tooth`, `beam`, `clamp` or `none`.
    pub into: &'static str,
}

/// The inspection of a program.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Inspection {
    /// The notches found in the removed region, from the tip.
    pub notches: Vec<MeasuredNotch>,
    /// The deepest intrusion into material (cuts and rapid moves alike).
    pub worst_intrusion: Intrusion,
    /// Rapid (`G00`) moves that touch the tube, by line.
    pub rapids_in_tube: Vec<usize>,
    /// Cutting length \[mm\].
    pub cut_length_mm: f64,
    /// Rapid length \[mm\].
    pub rapid_length_mm: f64,
}

/// Largest differences between the measured notches and the profile.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Deviation {
    /// Notches found / notches in the profile.
    pub count: (usize, usize),
    /// Largest |measured − nominal| of any edge position \[mm\].
    pub position_mm: f64,
    /// Largest |measured − nominal| of any opening \[mm\].
    pub opening_mm: f64,
    /// Largest |measured − nominal| of any depth \[mm\].
    pub depth_mm: f64,
}

impl Deviation {
    /// True when the count matches and every deviation is within `tol_mm`.
    pub fn within(&self, tol_mm: f64) -> bool {
        self.count.0 == self.count.1
            && self.position_mm <= tol_mm
            && self.opening_mm <= tol_mm
            && self.depth_mm <= tol_mm
    }
}

/// Left and right edge of the removed region along the line Y = `y0`, gathered point by
/// point: a kerf of radius r centred at `p` covers X ∈ [p.x − h, p.x + h] there, with
/// h = √(r² − (p.y − y0)²).
#[derive(Clone, Copy)]
struct Edges {
    lo: f64,
    hi: f64,
}

impl Edges {
    const NONE: Edges = Edges {
        lo: f64::INFINITY,
        hi: f64::NEG_INFINITY,
    };
    fn add(&mut self, p: Pt, r: f64, y0: f64) {
        let dy = p.y - y0;
        if dy.abs() <= r {
            let h = (r * r - dy * dy).sqrt();
            self.lo = self.lo.min(p.x - h);
            self.hi = self.hi.max(p.x + h);
        }
    }
    fn get(self) -> Option<(f64, f64)> {
        (self.lo <= self.hi).then_some((self.lo, self.hi))
    }
}

/// How far a kerf of radius r centred at `p` reaches into the part's material, and into
/// what: the tube band Y ∈ [0, OD] for X ≥ 0 minus the notches (rounded by ρ); beyond the
/// tip (X < 0) is scrap. `sorted`: the notches are in order along X, so only those near
/// `c` are looked at.
fn intrusion(p: &Profile, c: Pt, sorted: bool) -> (f64, &'static str) {
    let r = p.kerf_radius_mm();
    let od = p.outer_diameter_mm;
    let rho = p.corner_radius_mm();
    // Clear of the tube band or beyond the tip.
    let air = (od + r - c.y).min(c.x + r);
    if air <= 0.0 {
        return (air, "none");
    }
    // A notch reaches no closer than max(start + r − c.x, c.x − end + r) (both branches
    // below), so one with that bound ≥ `air` cannot lower the best: skip it. The margin
    // keeps the skip exact under rounding; the rest are visited in order, so the result
    // is that of visiting all.
    let margin = 1e-6;
    let (from, to) = if sorted {
        (
            p.notches
                .partition_point(|n| n.end_mm <= c.x + r - air - margin),
            p.notches
                .partition_point(|n| n.start_mm < c.x - r + air + margin),
        )
    } else {
        (0, p.notches.len())
    };
    let mut best = (air, "tooth");
    for (k, n) in p.notches.iter().enumerate().take(to).skip(from) {
        // Distance outside the notch shrunk by r (a rectangle with corners of radius ρ − r).
        let yb = p.bottom_y_mm(k);
        let (x0, x1, y0) = (n.start_mm + rho, n.end_mm - rho, yb + rho);
        let q = rho - r;
        let dx = (x0 - c.x).max(c.x - x1).max(0.0);
        let dy = (y0 - c.y).max(0.0);
        let out = if dx > 0.0 && dy > 0.0 {
            dx.hypot(dy) - q
        } else {
            let dxs = (n.start_mm + r - c.x).max(c.x - (n.end_mm - r)).max(0.0);
            let dys = (yb + r - c.y).max(0.0);
            dxs.max(dys)
        };
        if out < best.0 {
            let into = if c.x < n.start_mm || c.x > n.end_mm {
                "tooth"
            } else {
                "beam"
            };
            best = (out, into);
        }
    }
    if best.0 > 0.0 && best.1 == "tooth" && c.x > p.notched_length_mm() {
        best.1 = "clamp";
    }
    best
}

/// The plunges of the wire into the tube: a cut point touching the tube opens one (or
/// continues the open one), a point clear above the wire-side wall closes it. Calls `f`
/// with every sampled point of every move, and the index of the plunge it belongs to.
/// Points are computed one by one (nothing grows with the path's length); the path is
/// bounded by the reader ([`crate::limits::MAX_READ_PATH_MM`]).
fn walk(p: &Profile, run: &Run, mut f: impl FnMut(&WireMove, Pt, Option<usize>)) {
    let r = p.kerf_radius_mm();
    let od = p.outer_diameter_mm;
    let mut inside = false;
    let mut plunges = 0;
    for m in &run.moves {
        let n = m.seg.sample_count(STEP_MM);
        for k in 0..=n {
            let c = m.seg.at(k as f64 / n as f64);
            let touches = c.y - r < od && c.x + r > 0.0;
            let mut plunge = None;
            if touches && !m.rapid {
                if !inside {
                    plunges += 1;
                    inside = true;
                }
                plunge = Some(plunges - 1);
            } else if c.y - r >= od {
                inside = false;
            }
            f(m, c, plunge);
        }
    }
}

struct Plunge {
    /// Lowest reach of the kerf, min(c.y − r) \[mm\].
    lowest: f64,
    /// Program lines, first and last.
    lines: (usize, usize),
    /// Edges at the wire-side wall.
    top: Edges,
    /// Edges halfway down the straight part of the walls (second pass).
    mid: Edges,
}

/// Inspect a run against the profile. Two passes over the sampled path, so that memory
/// does not grow with its length: the first measures each plunge's depth and top edges
/// and the intrusions, the second the edges halfway down (which depend on the depth).
pub fn inspect(p: &Profile, run: &Run) -> Inspection {
    let r = p.kerf_radius_mm();
    let od = p.outer_diameter_mm;
    let sorted = p
        .notches
        .windows(2)
        .all(|w| w[0].start_mm <= w[1].start_mm && w[0].end_mm <= w[1].end_mm);
    let mut plunges: Vec<Plunge> = Vec::new();
    let mut worst = Intrusion {
        depth_mm: f64::NEG_INFINITY,
        line: 0,
        at_mm: [0.0, 0.0],
        into: "none",
    };
    let mut rapids_in_tube = Vec::new();
    let (mut cut_length_mm, mut rapid_length_mm) = (0.0, 0.0);
    for m in &run.moves {
        let len = m.seg.length();
        if m.rapid {
            rapid_length_mm += len;
        } else {
            cut_length_mm += len;
        }
    }
    walk(p, run, |m, c, plunge| {
        let (depth, into) = intrusion(p, c, sorted);
        if depth > worst.depth_mm {
            worst = Intrusion {
                depth_mm: depth,
                line: m.line,
                at_mm: [c.x, c.y],
                into,
            };
        }
        let touches = c.y - r < od && c.x + r > 0.0;
        if m.rapid && touches && rapids_in_tube.last() != Some(&m.line) {
            rapids_in_tube.push(m.line);
        }
        if let Some(i) = plunge {
            if i == plunges.len() {
                plunges.push(Plunge {
                    lowest: f64::INFINITY,
                    lines: (m.line, m.line),
                    top: Edges::NONE,
                    mid: Edges::NONE,
                });
            }
            let pl = &mut plunges[i];
            pl.lowest = pl.lowest.min(c.y - r);
            pl.lines.1 = m.line;
            pl.top.add(c, r, od);
        }
    });
    let rho = p.corner_radius_mm();
    let mid_y = |pl: &Plunge| {
        let depth = od - pl.lowest;
        od - 0.5 * (depth - rho).max(0.0)
    };
    if !plunges.is_empty() {
        walk(p, run, |_, c, plunge| {
            if let Some(i) = plunge {
                let y = mid_y(&plunges[i]);
                plunges[i].mid.add(c, r, y);
            }
        });
    }
    let mut notches: Vec<MeasuredNotch> = plunges
        .iter()
        .filter_map(|pl| {
            let (s, e) = pl.top.get()?;
            let (sm, em) = pl.mid.get()?;
            Some(MeasuredNotch {
                start_mm: s,
                end_mm: e,
                start_mid_mm: sm,
                end_mid_mm: em,
                depth_mm: od - pl.lowest,
                lines: pl.lines,
            })
        })
        .collect();
    notches.sort_by(|a, b| a.start_mm.total_cmp(&b.start_mm));
    Inspection {
        notches,
        worst_intrusion: worst,
        rapids_in_tube,
        cut_length_mm,
        rapid_length_mm,
    }
}

impl Inspection {
    /// The measured notches against the profile's.
    pub fn deviation(&self, p: &Profile) -> Deviation {
        let mut d = Deviation {
            count: (self.notches.len(), p.notches.len()),
            position_mm: 0.0,
            opening_mm: 0.0,
            depth_mm: 0.0,
        };
        for (m, n) in self.notches.iter().zip(&p.notches) {
            for (a, b) in [
                (m.start_mm, n.start_mm),
                (m.end_mm, n.end_mm),
                (m.start_mid_mm, n.start_mm),
                (m.end_mid_mm, n.end_mm),
            ] {
                d.position_mm = d.position_mm.max((a - b).abs());
            }
            for w in [m.end_mm - m.start_mm, m.end_mid_mm - m.start_mid_mm] {
                d.opening_mm = d.opening_mm.max((w - n.opening_mm()).abs());
            }
            d.depth_mm = d.depth_mm.max((m.depth_mm - n.depth_mm).abs());
        }
        d
    }
}
