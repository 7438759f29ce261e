//! Every config shipped in `configs/` runs: loading to full closure and unloading, every
//! state within the residual bounds.

mod common;

use common::{root, sidenotch, stderr, stdout};

fn configs(dir: &std::path::Path, out: &mut Vec<std::path::PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            configs(&p, out);
        } else if p.extension().is_some_and(|x| x == "toml") {
            out.push(p);
        }
    }
}

#[test]
fn every_shipped_config_solves_loading_and_unloading() {
    let mut files = Vec::new();
    configs(&root().join("configs"), &mut files);
    assert!(files.len() >= 8, "{files:?}");
    let tmp = tempfile::tempdir().unwrap();
    for f in files {
        let o = sidenotch(
            tmp.path(),
            &[
                "simulate",
                "--config",
                f.to_str().unwrap(),
                "--unload",
                "--json",
                "--no-plot",
                "--out",
                tmp.path().join(f.file_stem().unwrap()).to_str().unwrap(),
            ],
        );
        assert_eq!(o.status.code(), Some(0), "{}: {}", f.display(), stderr(&o));
        let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
        let states = v["states"].as_array().unwrap();
        assert_eq!(states.len(), 82, "{}", f.display());
        for s in states {
            assert_eq!(s["status"], "ok");
            let r = &s["residuals"];
            for k in ["force_n", "moment_nmm", "contact_nmm"] {
                assert!(
                    r[k].as_f64().unwrap() <= 1e-9,
                    "{}: {k} at {} N",
                    f.display(),
                    s["force_n"]
                );
            }
        }
        // The default series ends with every notch closed: Θ = Θ_max.
        let last_load = &states[40];
        let theta = last_load["theta_deg"].as_f64().unwrap();
        assert!(
            (theta - v["theta_max_deg"].as_f64().unwrap()).abs() < 1e-9,
            "{}",
            f.display()
        );
    }
}
