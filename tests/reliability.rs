//! Reliability of the binary: the measurement corpus (every bad file refused with its
//! message, the valid ones accepted), huge files refused before they exhaust the machine,
//! no file overwritten without `--force`, outputs written whole (no temporary file left),
//! and the same inputs giving byte-identical outputs.

mod common;

use std::path::Path;

use common::{assert_refused, root, sidenotch, stderr, stdout};

#[test]
fn every_measurement_file_of_the_corpus_gets_its_answer() {
    let corpus = root().join("tests/corpus/measurements");
    let mut rdr = csv::Reader::from_path(corpus.join("expected.csv")).unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let mut count = 0;
    for row in rdr.records() {
        let row = row.unwrap();
        let (file, code, needle) = (&row[0], &row[1], &row[2]);
        let out = tmp.path().join(file);
        let o = sidenotch(
            tmp.path(),
            &[
                "compare",
                "--data",
                corpus.join(file).to_str().unwrap(),
                "--no-plot",
                "--out",
                out.to_str().unwrap(),
            ],
        );
        if code == "2" {
            assert_refused(&o, &[file, needle]);
            assert!(!out.exists(), "{file}: nothing written");
        } else {
            assert_eq!(o.status.code(), Some(0), "{file}: {}", stderr(&o));
            assert!(
                stdout(&o).contains(needle) || stderr(&o).contains(needle),
                "{file}"
            );
        }
        count += 1;
    }
    assert!(count >= 15, "{count}");
}

#[test]
fn huge_files_are_refused_with_the_limit() {
    let tmp = tempfile::tempdir().unwrap();
    // More rows than a measurement file may have.
    let mut text = String::from("phase,trial,force_N,quantity,notch,value\n");
    for i in 0..200_001 {
        text += &format!("load,1,{},theta_deg,,1\n", i as f64 * 1e-6);
    }
    let rows = tmp.path().join("rows.csv");
    std::fs::write(&rows, text).unwrap();
    let o = sidenotch(
        tmp.path(),
        &["compare", "--data", rows.to_str().unwrap(), "--no-plot"],
    );
    assert_refused(&o, &["rows.csv", "more than 200000 rows"]);
    // A file larger than any measurement file, refused before it is read.
    let big = tmp.path().join("big.csv");
    let f = std::fs::File::create(&big).unwrap();
    f.set_len(40 << 20).unwrap();
    let o = sidenotch(
        tmp.path(),
        &["compare", "--data", big.to_str().unwrap(), "--no-plot"],
    );
    assert_refused(
        &o,
        &[
            "big.csv",
            "a measurement file may be at most 32 MB (this one has 40 MB)",
        ],
    );
    let cfg = tmp.path().join("big.toml");
    std::fs::File::create(&cfg)
        .unwrap()
        .set_len(5 << 20)
        .unwrap();
    let o = sidenotch(
        tmp.path(),
        &["simulate", "--config", cfg.to_str().unwrap(), "--no-plot"],
    );
    assert_refused(&o, &["big.toml", "a config may be at most 4 MB"]);
}

fn no_temporary_files(dir: &Path) {
    for e in std::fs::read_dir(dir).unwrap() {
        let name = e.unwrap().file_name().to_string_lossy().into_owned();
        assert!(!name.contains(".partial"), "left behind: {name}");
    }
}

#[test]
fn nothing_is_overwritten_without_force() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("s");
    let args = [
        "simulate",
        "--forces",
        "0:1:0.5",
        "--out",
        out.to_str().unwrap(),
    ];
    let o = sidenotch(tmp.path(), &args);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let table = out.join("table.csv");
    std::fs::write(&table, "mine\n").unwrap();
    let o = sidenotch(tmp.path(), &args);
    assert_refused(&o, &["table.csv", "exists; use --force"]);
    assert_eq!(
        std::fs::read_to_string(&table).unwrap(),
        "mine\n",
        "left as it was"
    );
    let mut forced = args.to_vec();
    forced.push("--force");
    let o = sidenotch(tmp.path(), &forced);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        std::fs::read_to_string(&table)
            .unwrap()
            .starts_with("phase,")
    );
    no_temporary_files(&out);
    // The same for the cut files and a fitted config.
    let cut = tmp.path().join("cut");
    let o = sidenotch(tmp.path(), &["export", "--out", cut.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let o = sidenotch(tmp.path(), &["export", "--out", cut.to_str().unwrap()]);
    assert_refused(&o, &["sample-1.dxf", "exists; use --force"]);
    let o = sidenotch(
        tmp.path(),
        &["export", "--out", cut.to_str().unwrap(), "--force"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    no_temporary_files(&cut);
}

fn read_all(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .map(|p| {
            (
                p.file_name().unwrap().to_string_lossy().into_owned(),
                std::fs::read(&p).unwrap(),
            )
        })
        .collect();
    v.sort();
    v
}

#[test]
fn the_same_inputs_give_the_same_bytes() {
    let tmp = tempfile::tempdir().unwrap();
    let data = tmp.path().join("data.csv");
    let runs: Vec<Vec<String>> = vec![
        vec![
            "simulate".into(),
            "--config".into(),
            root().join("configs/sample-2.toml").display().to_string(),
            "--forces".into(),
            "0:1.2:0.1".into(),
            "--unload".into(),
        ],
        vec![
            "synth".into(),
            "--config".into(),
            root().join("configs/sample-3.toml").display().to_string(),
            "--forces".into(),
            "0:2:0.5".into(),
            "--seed".into(),
            "7".into(),
            "--out".into(),
            data.display().to_string(),
        ],
    ];
    for (k, args) in runs.iter().enumerate() {
        let mut outs = Vec::new();
        for rep in 0..2 {
            let dir = tmp.path().join(format!("run{k}-{rep}"));
            let mut a: Vec<&str> = args.iter().map(String::as_str).collect();
            let data_rep = tmp.path().join(format!("data{k}-{rep}.csv"));
            let data_rep_s = data_rep.display().to_string();
            if a[0] == "synth" {
                let last = a.len() - 1;
                a[last] = &data_rep_s;
            }
            let dir_s = dir.display().to_string();
            if a[0] != "synth" {
                a.extend(["--out", &dir_s]);
            }
            let o = sidenotch(tmp.path(), &a);
            assert_eq!(o.status.code(), Some(0), "{a:?}: {}", stderr(&o));
            outs.push(if a[0] == "synth" {
                vec![("data.csv".to_string(), std::fs::read(&data_rep).unwrap())]
            } else {
                read_all(&dir)
            });
        }
        assert!(!outs[0].is_empty());
        assert_eq!(outs[0].len(), outs[1].len());
        for ((n, a), (_, b)) in outs[0].iter().zip(&outs[1]) {
            assert!(a == b, "{args:?}: {n} differs between two runs");
        }
    }
    // compare on the synthesized data, twice.
    std::fs::copy(tmp.path().join("data1-0.csv"), &data).unwrap();
    let mut outs = Vec::new();
    for rep in 0..2 {
        let dir = tmp.path().join(format!("cmp-{rep}"));
        let o = sidenotch(
            tmp.path(),
            &[
                "compare",
                "--config",
                root().join("configs/sample-3.toml").to_str().unwrap(),
                "--data",
                data.to_str().unwrap(),
                "--out",
                dir.to_str().unwrap(),
            ],
        );
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        outs.push(read_all(&dir));
    }
    for ((n, a), (_, b)) in outs[0].iter().zip(&outs[1]) {
        assert!(a == b, "compare: {n} differs between two runs");
    }
}
