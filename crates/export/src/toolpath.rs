//! The wire's route: one comb-shaped path that enters every notch from the air above the
//! wire-side wall, cuts down its distal wall, along its bottom and up its proximal wall,
//! and moves through the air to the next notch. Built either as the wire-centre path
//! (compensation computed into the path) or as the part contour for the controller to
//! offset (`G41`/`G42`).

use crate::geometry::{Pt, Segment, Turn};
use crate::profile::Profile;
use crate::settings::Compensation;

/// How a block moves the wire.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Motion {
    /// Positioning through the air (`G00`).
    Rapid,
    /// Cutting feed (`G01`/`G02`/`G03`).
    Cut,
}

/// A compensation word carried by a block.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CompWord {
    /// None on this block.
    None,
    /// `G41`/`G42` switched on by this (linear lead-in) block.
    Start,
    /// `G40` on this (linear lead-out) block.
    Cancel,
}

/// One programmed move.
#[derive(Debug, Clone, PartialEq)]
pub struct Block {
    /// Rapid or cut.
    pub motion: Motion,
    /// The programmed geometry (wire centre in path mode, part contour otherwise).
    pub seg: Segment,
    /// Compensation word on this block.
    pub comp: CompWord,
    /// A comment written before the block.
    pub note: Option<String>,
}

/// The whole route.
#[derive(Debug, Clone, PartialEq)]
pub struct Toolpath {
    /// Start (threading) point: the wire centre, declared by `G92`.
    pub start: Pt,
    /// The moves in order.
    pub blocks: Vec<Block>,
    /// Compensation mode the blocks are programmed for.
    pub compensation: Compensation,
}

impl Toolpath {
    /// End point of the programmed route.
    pub fn end(&self) -> Pt {
        self.blocks
            .last()
            .map(|b| b.seg.end())
            .unwrap_or(self.start)
    }
}

fn notch_note(p: &Profile, k: usize) -> String {
    let n = &p.notches[k];
    format!(
        "notch {}: X {:.4} to {:.4} from the tip, opening {:.4}, depth {:.4}",
        n.index,
        n.start_mm,
        n.end_mm,
        n.opening_mm(),
        n.depth_mm
    )
}

fn push(blocks: &mut Vec<Block>, motion: Motion, seg: Segment, note: Option<String>) {
    if seg.length() > 1e-12 {
        blocks.push(Block {
            motion,
            seg,
            comp: CompWord::None,
            note,
        });
    } else if let (Some(note), Some(last)) = (note, blocks.last_mut()) {
        last.note.get_or_insert(note);
    }
}

/// The wire-centre path: the notch edges offset by the kerf radius r into the notch.
/// With the minimum corner radius (ρ = r) the centre turns sharply at (start + r,
/// bottom + r); with ρ > r it follows an arc of radius ρ − r.
fn centre_path(p: &Profile) -> Toolpath {
    let od = p.outer_diameter_mm;
    let r = p.kerf_radius_mm();
    let rho = p.corner_radius_mm();
    let s = &p.settings;
    let y_air = od + s.clearance_mm;
    let first = &p.notches[0];
    let start = Pt::new(first.start_mm + r, y_air + s.lead_in_mm);
    let mut blocks = Vec::new();
    let mut at = start;
    for (k, n) in p.notches.iter().enumerate() {
        let yb = p.bottom_y_mm(k);
        let (xl, xr) = (n.start_mm + r, n.end_mm - r);
        let above = Pt::new(xl, y_air);
        if k == 0 {
            push(
                &mut blocks,
                Motion::Cut,
                Segment::line(at, above),
                Some("lead-in".into()),
            );
        } else {
            push(
                &mut blocks,
                Motion::Rapid,
                Segment::line(at, above),
                Some("air move".into()),
            );
        }
        let note = Some(notch_note(p, k));
        let down = Pt::new(xl, yb + rho);
        push(&mut blocks, Motion::Cut, Segment::line(above, down), note);
        // The corner arcs have radius ρ − r: zero with the minimum corner, and `push`
        // leaves zero-length pieces out (the centre then turns sharply).
        let c1 = Pt::new(n.start_mm + rho, yb + rho);
        let bottom_start = Pt::new(c1.x, yb + r);
        push(
            &mut blocks,
            Motion::Cut,
            Segment::arc(down, bottom_start, c1, Turn::Ccw),
            None,
        );
        let bottom_end = Pt::new(n.end_mm - rho, yb + r);
        push(
            &mut blocks,
            Motion::Cut,
            Segment::line(bottom_start, bottom_end),
            None,
        );
        let c2 = Pt::new(n.end_mm - rho, yb + rho);
        let here = Pt::new(xr, c2.y);
        push(
            &mut blocks,
            Motion::Cut,
            Segment::arc(bottom_end, here, c2, Turn::Ccw),
            None,
        );
        let up = Pt::new(xr, y_air);
        push(&mut blocks, Motion::Cut, Segment::line(here, up), None);
        at = up;
    }
    let end = Pt::new(at.x, y_air + s.lead_out_mm);
    push(
        &mut blocks,
        Motion::Cut,
        Segment::line(at, end),
        Some("lead-out".into()),
    );
    Toolpath {
        start,
        blocks,
        compensation: Compensation::Path,
    }
}

/// The part contour of notch `k` as programmed under compensation: the drawn edge, or
/// with the minimum corner radius the sharp rectangle whose inside corners the controller
/// rounds by exactly the offset (an arc of the offset's radius would leave the wire a
/// zero-radius move, which controllers refuse).
fn programmed_notch(p: &Profile, k: usize) -> Vec<Segment> {
    let rho = p.corner_radius_mm();
    if rho > p.kerf_radius_mm() + 1e-12 {
        return p.notch_contour(k);
    }
    let n = &p.notches[k];
    let od = p.outer_diameter_mm;
    let yb = p.bottom_y_mm(k);
    vec![
        Segment::line(Pt::new(n.start_mm, od), Pt::new(n.start_mm, yb)),
        Segment::line(Pt::new(n.start_mm, yb), Pt::new(n.end_mm, yb)),
        Segment::line(Pt::new(n.end_mm, yb), Pt::new(n.end_mm, od)),
    ]
}

/// The part contour for `G41` (tip to base, wire left of travel) or `G42` (base to tip,
/// wire right of travel): vertical lead-in on which the offset is taken up, air moves at
/// the clearance level, `G40` on the lead-out.
fn contour_path(p: &Profile, comp: Compensation) -> Toolpath {
    let od = p.outer_diameter_mm;
    let s = &p.settings;
    let y_air = od + s.clearance_mm;
    let reverse = comp == Compensation::G42;
    let order: Vec<usize> = if reverse {
        (0..p.notches.len()).rev().collect()
    } else {
        (0..p.notches.len()).collect()
    };
    // The wall each notch is entered by: the distal one for G41, the proximal for G42.
    let entry_x = |k: usize| {
        if reverse {
            p.notches[k].end_mm
        } else {
            p.notches[k].start_mm
        }
    };
    let start = Pt::new(entry_x(order[0]), y_air + s.lead_in_mm);
    let mut blocks = Vec::new();
    let mut at = start;
    for (i, &k) in order.iter().enumerate() {
        let above = Pt::new(entry_x(k), y_air);
        if i == 0 {
            blocks.push(Block {
                motion: Motion::Cut,
                seg: Segment::line(at, above),
                comp: CompWord::Start,
                note: Some("lead-in, compensation on".into()),
            });
        } else {
            push(
                &mut blocks,
                Motion::Rapid,
                Segment::line(at, above),
                Some("air move".into()),
            );
        }
        let mut edge = programmed_notch(p, k);
        if reverse {
            edge = edge.iter().rev().map(Segment::reversed).collect();
        }
        let first = edge[0].start();
        let mut note = Some(notch_note(p, k));
        push(
            &mut blocks,
            Motion::Cut,
            Segment::line(above, first),
            note.take(),
        );
        for seg in edge {
            push(&mut blocks, Motion::Cut, seg, note.take());
        }
        let last = blocks.last().map(|b| b.seg.end()).unwrap_or(above);
        let up = Pt::new(last.x, y_air);
        push(&mut blocks, Motion::Cut, Segment::line(last, up), None);
        at = up;
    }
    let end = Pt::new(at.x, y_air + s.lead_out_mm);
    blocks.push(Block {
        motion: Motion::Cut,
        seg: Segment::line(at, end),
        comp: CompWord::Cancel,
        note: Some("lead-out, compensation off".into()),
    });
    Toolpath {
        start,
        blocks,
        compensation: comp,
    }
}

/// The route for the profile's compensation mode.
pub fn toolpath(p: &Profile) -> Toolpath {
    match p.settings.compensation {
        Compensation::Path => centre_path(p),
        c => contour_path(p, c),
    }
}
