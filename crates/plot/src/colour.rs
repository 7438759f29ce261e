//! Colours: a sequential palette, a diverging scale and distinct series colours.

use plotters::style::RGBColor;

/// A colour from a perceptually ordered palette (viridis anchors), `x ∈ [0, 1]`.
pub fn palette(x: f64) -> RGBColor {
    const ANCHORS: [(u8, u8, u8); 6] = [
        (68, 1, 84),
        (65, 68, 135),
        (42, 120, 142),
        (34, 168, 132),
        (122, 209, 81),
        (220, 200, 30),
    ];
    let x = if x.is_finite() {
        x.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let f = x * (ANCHORS.len() - 1) as f64;
    let i = (f.floor() as usize).min(ANCHORS.len() - 2);
    let w = f - i as f64;
    let (a, b) = (ANCHORS[i], ANCHORS[i + 1]);
    let mix = |p: u8, q: u8| (p as f64 + w * (q as f64 - p as f64)).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Distinct colours for series (loading, unloading, model, measured, …).
pub fn series_color(k: usize) -> RGBColor {
    const C: [RGBColor; 6] = [
        RGBColor(31, 119, 180),
        RGBColor(214, 39, 40),
        RGBColor(44, 160, 44),
        RGBColor(255, 127, 14),
        RGBColor(148, 103, 189),
        RGBColor(90, 90, 90),
    ];
    C[k % C.len()]
}

/// A diverging colour, `x ∈ [−1, 1]`: blue below zero, white at zero, red above.
pub fn diverging(x: f64) -> RGBColor {
    let x = if x.is_finite() {
        x.clamp(-1.0, 1.0)
    } else {
        0.0
    };
    let (end, w) = if x < 0.0 {
        ((33.0, 102.0, 172.0), -x)
    } else {
        ((178.0, 24.0, 43.0), x)
    };
    let mix = |e: f64| (247.0 + w * (e - 247.0)).round() as u8;
    RGBColor(mix(end.0), mix(end.1), mix(end.2))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn palette_runs_from_dark_to_light() {
        let (a, b) = (palette(0.0), palette(1.0));
        assert_eq!((a.0, a.1, a.2), (68, 1, 84));
        assert_eq!((b.0, b.1, b.2), (220, 200, 30));
        let m = palette(f64::NAN);
        assert_eq!((m.0, m.1, m.2), (68, 1, 84));
    }

    #[test]
    fn diverging_is_white_at_zero() {
        let z = diverging(0.0);
        assert_eq!((z.0, z.1, z.2), (247, 247, 247));
        let (lo, hi) = (diverging(-1.0), diverging(1.0));
        assert!(lo.2 > lo.0, "blue below zero");
        assert!(hi.0 > hi.2, "red above zero");
    }
}
