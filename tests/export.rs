//! `sidenotch export` end to end: the paper's four samples exported and compared byte for
//! byte with the committed files under results/export/ (regenerate with
//! `SIDENOTCH_BLESS=1 cargo test --test export` after a deliberate change), identical
//! bytes on a second run, every program read back within 1 µm, and bad requests refused.

mod common;

use std::path::Path;

use common::{assert_refused, root, sidenotch, stderr, stdout};

const SAMPLES: [&str; 4] = ["sample-1", "sample-2", "sample-3", "sample-4"];

fn export_into(cwd: &Path, config: &Path, out: &Path, extra: &[&str]) {
    let mut args = vec![
        "export",
        "--config",
        config.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let o = sidenotch(cwd, &args);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .map(|p| {
            (
                p.file_name().unwrap().to_string_lossy().into_owned(),
                std::fs::read(&p).unwrap(),
            )
        })
        .collect();
    out.sort();
    out
}

fn first_difference(a: &[u8], b: &[u8]) -> String {
    let (a, b) = (String::from_utf8_lossy(a), String::from_utf8_lossy(b));
    for (i, (x, y)) in a.lines().zip(b.lines()).enumerate() {
        if x != y {
            return format!("line {}: `{x}` vs `{y}`", i + 1);
        }
    }
    format!("lengths {} vs {}", a.len(), b.len())
}

#[test]
fn the_four_samples_export_to_the_committed_files_and_the_same_bytes_twice() {
    let bless = std::env::var_os("SIDENOTCH_BLESS").is_some();
    let tmp = tempfile::tempdir().unwrap();
    for name in SAMPLES {
        let config = root().join("configs").join(format!("{name}.toml"));
        let (a, b) = (
            tmp.path().join(format!("{name}-a")),
            tmp.path().join(format!("{name}-b")),
        );
        // Different working folders, same config: the same bytes.
        export_into(tmp.path(), &config, &a, &[]);
        export_into(&root(), &config, &b, &[]);
        let (fa, fb) = (files(&a), files(&b));
        assert_eq!(
            fa.len(),
            5,
            "{name}: {:?}",
            fa.iter().map(|f| &f.0).collect::<Vec<_>>()
        );
        for ((na, ba), (nb, bb)) in fa.iter().zip(&fb) {
            assert_eq!(na, nb);
            assert!(
                ba == bb,
                "{name}/{na} differs between runs: {}",
                first_difference(ba, bb)
            );
        }
        let golden = root().join("results").join("export").join(name);
        if bless {
            std::fs::create_dir_all(&golden).unwrap();
            for (n, bytes) in &fa {
                std::fs::write(golden.join(n), bytes).unwrap();
            }
            continue;
        }
        let committed = files(&golden);
        assert_eq!(
            committed.iter().map(|f| &f.0).collect::<Vec<_>>(),
            fa.iter().map(|f| &f.0).collect::<Vec<_>>(),
            "{name}: files"
        );
        for ((n, want), (_, got)) in committed.iter().zip(&fa) {
            assert!(
                want == got,
                "{name}/{n} differs from results/export: {}",
                first_difference(want, got)
            );
        }
    }
}

#[test]
fn the_committed_programs_cut_their_configs_within_a_micrometre() {
    // Independent of the writer: the committed G-code and DXF of each sample, read back.
    for name in SAMPLES {
        let inst = sidenotch_model::samples::instrument(name).unwrap();
        let profile =
            sidenotch_export::Profile::new(&inst, &sidenotch_export::CutSettings::default())
                .unwrap();
        let dir = root().join("results").join("export").join(name);
        let nc = std::fs::read_to_string(dir.join(format!("{name}.nc"))).unwrap();
        let run = sidenotch_export::Machine::new().run(&nc).unwrap();
        let ins = sidenotch_export::inspect::inspect(&profile, &run);
        let d = ins.deviation(&profile);
        assert!(d.within(1e-3), "{name}: {d:?}");
        assert!(
            ins.worst_intrusion.depth_mm <= 1e-3,
            "{name}: {:?}",
            ins.worst_intrusion
        );
        let dxf = std::fs::read(dir.join(format!("{name}.dxf"))).unwrap();
        let back = sidenotch_export::dxf_file::read(&dxf).unwrap();
        let cut: Vec<_> = back.iter().filter(|s| s.layer == "CUT").collect();
        for (k, n) in profile.notches.iter().enumerate() {
            let xs: Vec<f64> = cut
                .iter()
                .flat_map(|s| [s.seg.start(), s.seg.end()])
                .filter(|p| p.x > n.start_mm - 1e-6 && p.x < n.end_mm + 1e-6)
                .map(|p| p.x)
                .collect();
            let lo = xs.iter().cloned().fold(f64::INFINITY, f64::min);
            let hi = xs.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
            assert!(
                (lo - n.start_mm).abs() < 1e-9 && (hi - n.end_mm).abs() < 1e-9,
                "{name} notch {}",
                k + 1
            );
        }
        let sheet = std::fs::read_to_string(dir.join(format!("{name}-sheet.csv"))).unwrap();
        assert_eq!(sheet.lines().count(), profile.notches.len() + 1);
    }
}

#[test]
fn options_reach_the_files() {
    let tmp = tempfile::tempdir().unwrap();
    let config = root().join("configs").join("sample-3.toml");
    let out = tmp.path().join("o");
    let o = sidenotch(
        tmp.path(),
        &[
            "export",
            "--config",
            config.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--format",
            "gcode,sheet",
            "--wire",
            "0.15mm",
            "--spark-gap",
            "15um",
            "--compensation",
            "g42",
            "--offset-register",
            "7",
            "--dialect",
            "fanuc",
            "--corner-radius",
            "0.2mm",
            "--clamp",
            "12mm",
            "--json",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let s: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(s["compensation"], "G42");
    assert!((s["kerf_radius_mm"].as_f64().unwrap() - 0.09).abs() < 1e-12);
    let names: Vec<String> = files(&out).into_iter().map(|f| f.0).collect();
    assert_eq!(
        names,
        ["sample-3-sheet.csv", "sample-3-sheet.md", "sample-3.nc"]
    );
    let nc = std::fs::read_to_string(out.join("sample-3.nc")).unwrap();
    assert!(nc.starts_with("%\nO1000\n(sidenotch wire_diameter_mm=0.150 spark_gap_mm=0.015 compensation=G42 register=D7 offset_mm=0.0900)\n"), "{nc}");
    assert!(nc.contains("G42 D7 G01") && nc.contains("M30") && nc.contains("N10 "));
    let sheet = std::fs::read_to_string(out.join("sample-3-sheet.md")).unwrap();
    assert!(
        sheet.contains("12.000 clamp") && sheet.contains("R0.200 (the wire alone leaves R0.090)"),
        "{sheet}"
    );
    assert!(
        sheet.contains("config `sample-3.toml`"),
        "the sheet names the file, not the folder it was run from"
    );
    // A machine file with its own codes.
    let machine = tmp.path().join("machine.toml");
    std::fs::write(
        &machine,
        "name = \"shop-a\"\nbefore_cut = [\"M60\", \"E1001\"]\nafter_notch = [\"M00\"]\nend = \"M30\"\ndecimals = 3\n",
    )
    .unwrap();
    let out2 = tmp.path().join("m");
    export_into(
        tmp.path(),
        &config,
        &out2,
        &["--format", "gcode", "--dialect", machine.to_str().unwrap()],
    );
    let nc = std::fs::read_to_string(out2.join("sample-3.nc")).unwrap();
    let inst = sidenotch_model::samples::instrument("sample-3").unwrap();
    assert_eq!(nc.matches("\nM00\n").count(), inst.notches().len());
    assert!(
        nc.contains("\nM60\nE1001\n")
            && nc.contains("(dialect shop-a)")
            && nc.contains("G92 X2.015 Y3.800\n")
    );
}

#[test]
fn bad_requests_are_refused_with_the_field_and_the_rule() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("bad");
    let o = out.to_str().unwrap();
    // A notch narrower than the cut: the field, the opening and the cut width.
    let narrow = tmp.path().join("narrow.toml");
    let text = std::fs::read_to_string(root().join("configs").join("sample-2.toml"))
        .unwrap()
        .replacen("beam_length_mm = 1.18", "beam_length_mm = 0.2", 1);
    std::fs::write(&narrow, text).unwrap();
    let cases: Vec<(Vec<&str>, Vec<&str>)> = vec![
        (
            vec!["--config", narrow.to_str().unwrap()],
            vec![
                "narrow.toml: notches[2].beam_length_mm",
                "opening 0.200 mm is narrower than the cut of a 0.250 mm wire",
                "0.290 mm",
            ],
        ),
        (
            vec!["--spark-gap", "-0.01mm"],
            vec!["--spark-gap", "zero or a positive", "-0.01"],
        ),
        (vec!["--wire", "0"], vec!["--wire", "positive"]),
        (vec!["--wire", "2mm"], vec!["--wire", "not an EDM wire"]),
        (
            vec!["--format", "pdf"],
            vec!["--format", "unknown format `pdf`"],
        ),
        (
            vec!["--compensation", "left"],
            vec!["--compensation", "left"],
        ),
        (
            vec!["--dialect", "haas"],
            vec!["--dialect", "neither a built-in"],
        ),
        (vec!["--lead-in", "-1mm"], vec!["--lead-in", "positive"]),
        (vec!["--clearance", "0.1mm"], vec!["--clearance", "touch"]),
        (
            vec!["--corner-radius", "0.1mm"],
            vec!["--corner-radius", "sharper than the wire"],
        ),
        (
            vec!["--compensation", "g41", "--lead-in", "0.1mm"],
            vec!["--lead-in", "G41"],
        ),
        (vec!["--config", "missing.toml"], vec!["missing.toml"]),
    ];
    for (extra, needles) in cases {
        let mut args = vec!["export", "--out", o];
        args.extend(extra.iter().copied());
        let r = sidenotch(tmp.path(), &args);
        assert_refused(&r, &needles);
    }
    assert!(!out.exists(), "nothing is written for a refused request");
}
