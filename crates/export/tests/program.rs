//! The G-code reader executes every exported program and reconstructs the region the wire
//! removes: each notch's depth, opening and position must match the config within 1 µm
//! after compensation, with the right count and no cut into a tooth or beam. The reader
//! must also catch programs that are wrong.

use proptest::prelude::*;
use sidenotch_export::geometry::Segment;
use sidenotch_export::{
    Compensation, CutSettings, Dialect, Format, Machine, PROGRAM_TOLERANCE_MM, Profile, export,
    gcode, inspect, toolpath,
};
use sidenotch_model::Instrument;

const SAMPLES: [&str; 4] = ["sample-1", "sample-2", "sample-3", "sample-4"];

fn sample(name: &str) -> Instrument {
    sidenotch_model::samples::instrument(name).unwrap()
}

fn program(p: &Profile, d: &Dialect) -> String {
    gcode::write(p, &toolpath::toolpath(p), d, &mut Vec::new())
}

fn read(p: &Profile, text: &str) -> sidenotch_export::Inspection {
    let run = Machine::new()
        .with_offset(p.settings.offset_register, p.kerf_radius_mm())
        .run(text)
        .unwrap();
    inspect::inspect(p, &run)
}

fn assert_matches_config(p: &Profile, text: &str, what: &str) {
    let ins = read(p, text);
    let dev = ins.deviation(p);
    assert_eq!(dev.count.0, dev.count.1, "{what}: notch count");
    assert!(dev.within(PROGRAM_TOLERANCE_MM), "{what}: {dev:?}");
    assert!(
        ins.worst_intrusion.depth_mm <= PROGRAM_TOLERANCE_MM,
        "{what}: cut enters the part: {:?}",
        ins.worst_intrusion
    );
    assert!(
        ins.rapids_in_tube.is_empty(),
        "{what}: rapid through the tube at {:?}",
        ins.rapids_in_tube
    );
    // Positions from the tip, one by one.
    for (m, n) in ins.notches.iter().zip(&p.notches) {
        assert!(
            (m.start_mm - n.start_mm).abs() < 1e-3 && (m.end_mm - n.end_mm).abs() < 1e-3,
            "{what}: notch {}",
            n.index
        );
        assert!(
            (m.depth_mm - n.depth_mm).abs() < 1e-3,
            "{what}: depth of notch {}",
            n.index
        );
    }
}

#[test]
fn every_sample_in_every_compensation_mode_cuts_the_config_within_a_micrometre() {
    for name in SAMPLES {
        let inst = sample(name);
        for comp in [Compensation::Path, Compensation::G41, Compensation::G42] {
            for corner in [None, Some(0.2)] {
                for dialect in ["iso", "fanuc"] {
                    let s = CutSettings {
                        compensation: comp,
                        corner_radius_mm: corner,
                        ..CutSettings::default()
                    };
                    let p = Profile::new(&inst, &s).unwrap();
                    let d = Dialect::built_in(dialect).unwrap();
                    let text = program(&p, &d);
                    assert_matches_config(
                        &p,
                        &text,
                        &format!("{name} {comp:?} corner {corner:?} {dialect}"),
                    );
                }
            }
        }
    }
}

#[test]
fn programs_use_arcs_for_rounder_corners_and_the_compensation_words_only_when_asked() {
    let inst = sample("sample-2");
    let path = Profile::new(&inst, &CutSettings::default()).unwrap();
    let text = program(&path, &Dialect::default());
    assert!(
        text.starts_with(
            "(sidenotch wire_diameter_mm=0.250 spark_gap_mm=0.020 compensation=path)\n"
        )
    );
    let code: String = text
        .lines()
        .filter(|l| !l.starts_with('('))
        .collect::<Vec<_>>()
        .join("\n");
    assert!(
        !code.contains("G41")
            && !code.contains("G42")
            && !code.contains("G02")
            && !code.contains("G03")
    );
    assert!(text.contains("G90") && text.contains("G92 X") && text.trim_end().ends_with("M02"));
    let round = Profile::new(
        &inst,
        &CutSettings {
            corner_radius_mm: Some(0.25),
            compensation: Compensation::G42,
            ..CutSettings::default()
        },
    )
    .unwrap();
    let text = program(&round, &Dialect::default());
    assert!(text.starts_with("(sidenotch wire_diameter_mm=0.250 spark_gap_mm=0.020 compensation=G42 register=D1 offset_mm=0.1450)\n"), "{text}");
    // G42 cuts base to tip: the arcs turn clockwise; one G42 and one G40.
    assert_eq!(text.matches("G02 ").count(), 2 * inst.notches().len());
    assert_eq!(text.matches("G42 D1").count(), 1);
    assert_eq!(text.matches("G40").count(), 1);
    // The path-mode program with the same corners has arcs of radius ρ − r about the same centres.
    let round_path = Profile::new(
        &inst,
        &CutSettings {
            corner_radius_mm: Some(0.25),
            ..CutSettings::default()
        },
    )
    .unwrap();
    let run = Machine::new()
        .run(&program(&round_path, &Dialect::default()))
        .unwrap();
    let radii: Vec<f64> = run.moves.iter().filter_map(|m| m.seg.radius()).collect();
    assert_eq!(radii.len(), 2 * inst.notches().len());
    assert!(
        radii.iter().all(|r| (r - (0.25 - 0.145)).abs() < 1e-4),
        "{radii:?}"
    );
}

#[test]
fn the_reader_finds_a_program_that_is_wrong() {
    let inst = sample("sample-3");
    let p = Profile::new(&inst, &CutSettings::default()).unwrap();
    let good = program(&p, &Dialect::default());
    // Notch 2's bottom 10 µm too deep: its depth is off, the others not.
    let bottom = format!("Y{:.4}", p.bottom_y_mm(1) + p.kerf_radius_mm());
    let deeper = format!("Y{:.4}", p.bottom_y_mm(1) + p.kerf_radius_mm() - 0.01);
    assert_eq!(good.matches(&bottom).count(), 2, "{bottom}");
    let bad = good.replace(&bottom, &deeper);
    let ins = read(&p, &bad);
    let dev = ins.deviation(&p);
    assert!((dev.depth_mm - 0.01).abs() < 1e-6, "{dev:?}");
    assert!(
        ins.worst_intrusion.depth_mm > 0.009 && ins.worst_intrusion.into == "beam",
        "{:?}",
        ins.worst_intrusion
    );
    // Notch 1's distal wall 20 µm towards the tip: the cut enters tooth 1.
    let wall = format!("X{:.4}", p.notches[0].start_mm + p.kerf_radius_mm());
    let shifted = format!("X{:.4}", p.notches[0].start_mm + p.kerf_radius_mm() - 0.02);
    let bad = good.replace(&wall, &shifted);
    let ins = read(&p, &bad);
    assert!(
        ins.worst_intrusion.into == "tooth" && ins.worst_intrusion.depth_mm > 0.019,
        "{:?}",
        ins.worst_intrusion
    );
    assert!(!ins.deviation(&p).within(PROGRAM_TOLERANCE_MM));
    // An air move dropped to the wall height drags the wire through a tooth.
    let air = format!("G00 X{:.4} Y", p.notches[1].start_mm + p.kerf_radius_mm());
    let line = good
        .lines()
        .find(|l| l.starts_with(&air))
        .unwrap()
        .to_string();
    let low = format!("{air}2.0000");
    assert_ne!(good.replace(&line, &low), good);
    let ins = read(&p, &good.replace(&line, &low));
    assert!(!ins.rapids_in_tube.is_empty(), "{low}");
    // A notch left out is counted.
    let p5 = Profile::new(&inst, &CutSettings::default()).unwrap();
    let ins = read(&p5, &good);
    let mut fewer = p5.clone();
    fewer.notches.pop();
    assert_eq!(
        ins.deviation(&fewer).count,
        (p5.notches.len(), p5.notches.len() - 1)
    );
}

#[test]
fn export_refuses_what_the_wire_cannot_cut() {
    let inst = sample("sample-2");
    let wide = CutSettings {
        wire_diameter_mm: 0.8,
        corner_radius_mm: Some(0.6),
        ..CutSettings::default()
    };
    let e = Profile::new(&inst, &wide).unwrap_err();
    assert!(e.is_input_error());
    assert!(e.to_string().contains("notches[1].beam_length_mm: opening 1.110 mm is narrower than two corners of radius 0.600"), "{e}");
    let short = CutSettings {
        compensation: Compensation::G41,
        lead_in_mm: 0.1,
        ..CutSettings::default()
    };
    assert!(
        Profile::new(&inst, &short)
            .unwrap_err()
            .to_string()
            .starts_with("--lead-in")
    );
    let low = CutSettings {
        clearance_mm: 0.1,
        ..CutSettings::default()
    };
    assert!(
        Profile::new(&inst, &low)
            .unwrap_err()
            .to_string()
            .starts_with("--clearance")
    );
    let sharp = CutSettings {
        corner_radius_mm: Some(0.05),
        ..CutSettings::default()
    };
    assert!(
        Profile::new(&inst, &sharp)
            .unwrap_err()
            .to_string()
            .contains("sharper than the wire")
    );
}

#[test]
fn the_dxf_reads_back_as_the_same_geometry_on_the_layers_of_the_spec() {
    for name in SAMPLES {
        let p = Profile::new(
            &sample(name),
            &CutSettings {
                corner_radius_mm: Some(0.18),
                ..CutSettings::default()
            },
        )
        .unwrap();
        let e = export(&p, &Dialect::default(), &[Format::Dxf], name).unwrap();
        let bytes = &e.files[0].bytes;
        let text = String::from_utf8_lossy(bytes);
        assert!(text.contains("AC1009"), "R12 header");
        // Only LINE and ARC entities (R12 readers drop LWPOLYLINE; no splines for CAM).
        let lines: Vec<&str> = text.lines().map(str::trim).collect();
        let from = lines.iter().position(|l| *l == "ENTITIES").unwrap();
        let to = from + lines[from..].iter().position(|l| *l == "ENDSEC").unwrap();
        let kinds: std::collections::BTreeSet<&str> = lines[from..to]
            .windows(2)
            .filter(|w| w[0] == "0")
            .map(|w| w[1])
            .collect();
        assert_eq!(kinds.into_iter().collect::<Vec<_>>(), ["ARC", "LINE"]);
        let back = sidenotch_export::dxf_file::read(bytes).unwrap();
        let written = sidenotch_export::dxf_file::layers(&p, &[]);
        // Every layer but the wire path (which comes from the program) is the profile's.
        let back_part: Vec<_> = back.iter().filter(|s| s.layer != "WIRE").cloned().collect();
        let d = sidenotch_export::dxf_file::max_difference(&written, &back_part).unwrap();
        assert!(d < 1e-9, "{name}: {d}");
        // CUT: the notch edges, 5 pieces each (two arcs); OUTLINE closed within 1 µm.
        let cut: Vec<_> = back.iter().filter(|s| s.layer == "CUT").collect();
        assert_eq!(cut.len(), 5 * p.notches.len());
        assert_eq!(
            cut.iter()
                .filter(|s| matches!(s.seg, Segment::Arc { .. }))
                .count(),
            2 * p.notches.len()
        );
        let outline: Vec<_> = back
            .iter()
            .filter(|s| s.layer == "OUTLINE")
            .map(|s| s.seg)
            .collect();
        let mut ends: Vec<_> = outline.iter().flat_map(|s| [s.start(), s.end()]).collect();
        // Every end point meets another one (arcs are stored counter-clockwise, so the
        // chain's direction is not kept): a closed contour.
        while let Some(a) = ends.pop() {
            let k = ends
                .iter()
                .position(|b| b.dist(a) < 1e-3)
                .unwrap_or_else(|| panic!("{name}: open end {a:?}"));
            ends.remove(k);
        }
        // The depth of each notch is on the CUT layer: lowest point = OD − g.
        for (k, n) in p.notches.iter().enumerate() {
            let lowest = cut[5 * k..5 * k + 5]
                .iter()
                .map(|s| s.seg.min_y())
                .fold(f64::INFINITY, f64::min);
            assert!((lowest - (p.outer_diameter_mm - n.depth_mm)).abs() < 1e-9);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, failure_persistence: None, rng_seed: proptest::test_runner::RngSeed::Fixed(5), ..ProptestConfig::default() })]
    #[test]
    fn random_cuttable_designs_export_and_inspect_clean(
        n in 1usize..9,
        seed in proptest::collection::vec((0.0f64..1.0, 0.0f64..1.0, 0.0f64..1.0), 9),
        comp in 0usize..3,
        wire in 0.1f64..0.3,
        gap in 0.0f64..0.04,
        extra_corner in 0.0f64..0.1,
    ) {
        let r = 0.5 * wire + gap;
        let rho = r + extra_corner;
        let mut toml = String::from("name = \"random\"\n[tube]\nouter_diameter_mm = 2.3\ninner_diameter_mm = 2.0\n");
        for &(a, b, c) in seed.iter().take(n) {
            // Depth beyond the wall (0.15) and at least ρ; opening at least 2ρ.
            let g = (0.16f64).max(rho) + a * (2.1 - (0.16f64).max(rho));
            let l = 2.0 * rho + b * 1.5;
            let h = 0.3 + c * 2.0;
            toml += &format!("[[notches]]\ndepth_mm = {g}\nbeam_length_mm = {l}\ntooth_height_mm = {h}\n");
        }
        toml += "[material]\nkind = \"linear\"\nyoungs_modulus_mpa = 40000\n";
        let inst = Instrument::from_toml_str(&toml, "random.toml", std::path::Path::new("."), "random").unwrap();
        let s = CutSettings {
            wire_diameter_mm: wire,
            spark_gap_mm: gap,
            corner_radius_mm: (extra_corner > 0.01).then_some(rho),
            compensation: [Compensation::Path, Compensation::G41, Compensation::G42][comp],
            ..CutSettings::default()
        };
        let p = Profile::new(&inst, &s).unwrap();
        let e = export(&p, &Dialect::default(), &Format::ALL, "random").unwrap();
        prop_assert!(e.deviation.within(PROGRAM_TOLERANCE_MM));
        prop_assert!(e.inspection.worst_intrusion.depth_mm <= PROGRAM_TOLERANCE_MM);
        prop_assert_eq!(e.inspection.notches.len(), n);
    }
}
