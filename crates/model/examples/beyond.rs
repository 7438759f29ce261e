//! The size of the physics beyond the paper on the paper's samples and a thin laser-cut
//! wrist (numbers quoted in docs/model.md):
//! - the fiber law's moment over Eq. 24's on the plateau and at closure, for r_c = 1 and 1.4;
//! - Θ at mid-load at 20 °C and 37 °C.
//!
//! `cargo run --release -p sidenotch-model --example beyond`

use sidenotch_model::FiberLaw;
use sidenotch_model::{Material, Section, SectionInertia, SegmentSeries, Solver, samples};

fn main() {
    let t = Material::niti_annealed(1.0);
    let c = t.compression_scaled(1.4);
    println!("fiber law / Eq. 24 moment (planar cut, niti-annealed):");
    println!(
        "  tube        g [mm]  ε_close   plateau (ε = 3 %)   closure   | r_c = 1.4: plateau  closure"
    );
    for &(od, id, g) in &[
        (2.3, 1.8, 2.14),
        (2.3, 2.0, 2.15),
        (1.62, 1.4, 1.45),
        (1.62, 1.4, 1.52),
    ] {
        let s = Section::new(
            od / 2.0,
            id / 2.0,
            g,
            SectionInertia::Centroidal,
            SegmentSeries::Exact,
        );
        let paper = |k: f64| t.moment_function(k * s.y_max_mm).0 * s.inertia_mm4 / s.y_max_mm;
        let ratio = |law: &FiberLaw, k: f64| {
            law.at(k, None)
                .map(|p| p.moment_nmm / paper(k))
                .unwrap_or(f64::NAN)
        };
        let (sym, asym) = (FiberLaw::new(&s, &t, None), FiberLaw::new(&s, &t, Some(&c)));
        let (kp, kc) = (0.03 / s.y_max_mm, 1.0 / s.l_c_mm);
        println!(
            "  {od}/{id}    {g:.2}    {:.4}      {:+.1} %              {:+.1} %    |           {:+.1} %   {:+.1} %",
            s.closure_strain(),
            100.0 * (ratio(&sym, kp) - 1.0),
            100.0 * (ratio(&sym, kc) - 1.0),
            100.0 * (ratio(&asym, kp) - 1.0),
            100.0 * (ratio(&asym, kc) - 1.0),
        );
    }
    println!("Θ at mid-load, 20 °C vs 37 °C (6.5 MPa/K):");
    for (name, text, fmax) in samples::SAMPLES {
        let f = 0.5 * fmax;
        let warm = text.replace(
            "preset = \"niti-annealed\"",
            "preset = \"niti-annealed\"\ntemperature_c = 37",
        );
        let at = |t: &str| {
            let inst = sidenotch_model::Instrument::from_toml_str(
                t,
                name,
                std::path::Path::new("."),
                name,
            )
            .unwrap();
            let m = inst.model();
            Solver::new(m).loading(f).unwrap().theta_deg()
        };
        let (a, b) = (at(text), at(&warm));
        println!("  {name} at {f:.2} N: {a:.1}° → {b:.1}° ({:+.1}°)", b - a);
    }
}
