//! Hardening, round 2: outputs as one transaction per command, regular files only,
//! resource budgets checked before the work. Each test runs the real binaries.

mod common;

use std::path::Path;
use std::process::Command;

use common::*;

/// Every entry under `dir`, recursively, as relative paths.
fn tree(dir: &Path) -> Vec<String> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in entries {
            let p = e.unwrap().path();
            out.push(p.strip_prefix(dir).unwrap().display().to_string());
            if p.is_dir() {
                stack.push(p);
            }
        }
    }
    out.sort();
    out
}

/// Make a FIFO at `path` (false where `mkfifo` is missing or refuses).
fn mkfifo(path: &Path) -> bool {
    Command::new("mkfifo")
        .arg(path)
        .status()
        .is_ok_and(|s| s.success())
}

fn no_staging_left(dir: &Path) {
    for p in tree(dir) {
        assert!(
            !p.contains(".sidenotch-staging-") && !p.contains(".partial"),
            "left behind: {p}"
        );
    }
}

#[cfg(unix)]
#[test]
fn force_never_replaces_what_is_not_a_regular_file_and_keeps_permissions() {
    use std::os::unix::fs::PermissionsExt;
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let cfg = root().join("configs/sample-1.toml");
    let cfg = cfg.to_str().unwrap();
    // A symbolic link is refused, and its target is not written through it.
    std::fs::write(dir.join("target.csv"), "keep\n").unwrap();
    std::os::unix::fs::symlink(dir.join("target.csv"), dir.join("link.csv")).unwrap();
    let o = sidenotch(
        dir,
        &["synth", "--config", cfg, "--out", "link.csv", "--force"],
    );
    assert_refused(
        &o,
        &["link.csv", "is a symbolic link", "only regular files"],
    );
    assert!(
        std::fs::symlink_metadata(dir.join("link.csv"))
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert_eq!(
        std::fs::read_to_string(dir.join("target.csv")).unwrap(),
        "keep\n"
    );
    // A device stays a device (the fault: `synth --out /dev/null --force` replaced it).
    let o = sidenotch(
        dir,
        &["synth", "--config", cfg, "--out", "/dev/null", "--force"],
    );
    assert_refused(&o, &["/dev/null", "is a character device"]);
    assert!(!std::fs::metadata("/dev/null").unwrap().is_file());
    // A FIFO as output is refused before any work.
    let fifo = dir.join("fifo.csv");
    if mkfifo(&fifo) {
        let o = sidenotch(
            dir,
            &["synth", "--config", cfg, "--out", "fifo.csv", "--force"],
        );
        assert_refused(&o, &["fifo.csv", "is a FIFO"]);
    }
    // A 0600 file replaced with --force stays 0600.
    std::fs::write(dir.join("private.csv"), "old\n").unwrap();
    std::fs::set_permissions(
        dir.join("private.csv"),
        std::fs::Permissions::from_mode(0o600),
    )
    .unwrap();
    let o = sidenotch(
        dir,
        &["synth", "--config", cfg, "--out", "private.csv", "--force"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let meta = std::fs::metadata(dir.join("private.csv")).unwrap();
    assert_eq!(meta.permissions().mode() & 0o777, 0o600);
    assert!(
        std::fs::read_to_string(dir.join("private.csv"))
            .unwrap()
            .starts_with("phase,")
    );
    no_staging_left(dir);
}

#[cfg(unix)]
#[test]
fn inputs_must_be_regular_files() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let fifo = dir.join("fifo");
    let have_fifo = mkfifo(&fifo);
    // Each would grow without end (/dev/zero) or block forever (a FIFO) if read.
    let mut cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec!["info", "--config", "/dev/zero"],
            "is a character device, not a regular file",
        ),
        (
            vec!["info", "--config", "."],
            "is a directory, not a regular file",
        ),
        (
            vec!["compare", "--data", "/dev/zero", "--no-plot"],
            "is a character device, not a regular file",
        ),
        (
            vec![
                "import",
                "--wide",
                "/dev/zero",
                "--columns",
                "force=A,theta=B",
                "--out",
                "x.csv",
            ],
            "is a character device, not a regular file",
        ),
        (
            vec!["export", "--dialect", "/dev/zero", "--out", "cut"],
            "is a character device, not a regular file",
        ),
    ];
    if have_fifo {
        cases.push((
            vec!["info", "--config", "fifo"],
            "is a FIFO, not a regular file",
        ));
        cases.push((
            vec!["compare", "--data", "fifo", "--no-plot"],
            "is a FIFO, not a regular file",
        ));
    }
    for (args, needle) in &cases {
        let o = sidenotch(dir, args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(needle), "{args:?}: {}", stderr(&o));
        assert_eq!(stderr(&o).lines().count(), 1, "{args:?}: {}", stderr(&o));
    }
    // A config that points its curve at a device is refused naming the key.
    std::fs::write(
        dir.join("zero.toml"),
        std::fs::read_to_string(root().join("configs/sample-1.toml"))
            .unwrap()
            .replace("[material]", "[material]\ncurve_csv = \"/dev/zero\"")
            .replace("preset = \"niti-annealed\"\n", ""),
    )
    .unwrap();
    let o = sidenotch(dir, &["info", "--config", "zero.toml"]);
    assert_refused(&o, &["zero.toml", "curve_csv", "is a character device"]);
    // sidenotch-design --like reads the same way.
    let o = sidenotch_design(
        dir,
        &[
            "--target",
            "180deg",
            "--lumen",
            "12mm",
            "--like",
            "/dev/zero",
        ],
    );
    assert_refused_by(
        &o,
        "sidenotch-design",
        &["/dev/zero", "is a character device"],
    );
    assert!(
        tree(dir).iter().all(|p| p == "fifo" || p == "zero.toml"),
        "{:?}",
        tree(dir)
    );
}

#[test]
fn a_failed_run_writes_nothing_and_a_refusal_comes_before_the_work() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    // The figure is refused (it exists) before the table is solved or written.
    let out = dir.join("s");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("shapes.png"), "mine").unwrap();
    let o = sidenotch(dir, &["simulate", "--forces", "0:1:0.5", "--out", "s"]);
    assert_refused(&o, &["shapes.png", "exists; use --force"]);
    assert_eq!(
        tree(&out),
        ["shapes.png"],
        "no table beside the refused figure"
    );
    // An output that cannot be written (its folder is a file) is refused before the
    // comparison runs, and none of the other outputs appears.
    let o = sidenotch(
        dir,
        &[
            "synth", "--forces", "0:1:0.25", "--trials", "2", "--out", "data.csv",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    std::fs::write(dir.join("blocker"), "a file, not a folder").unwrap();
    let o = sidenotch(
        dir,
        &[
            "compare",
            "--data",
            "data.csv",
            "--out",
            "c",
            "--report",
            "blocker/report.html",
        ],
    );
    assert_refused(&o, &["blocker/report.html"]);
    assert!(!dir.join("c").exists(), "{:?}", tree(dir));
    no_staging_left(dir);
}

#[test]
fn a_design_folder_never_mixes_runs() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let args = [
        "--target",
        "120deg",
        "--lumen",
        "12mm",
        "--samples",
        "64",
        "--notches",
        "4..5",
        "--tolerance",
        "0",
        "--no-plot",
        "--reproducible",
        "--out",
        "d",
    ];
    let o = sidenotch_design(dir, &args);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let first = tree(&dir.join("d"));
    assert!(first.contains(&"cut".to_string()), "{first:?}");
    // An earlier run's cut program of another name, and a user's own note.
    std::fs::write(dir.join("d/cut/design-old.nc"), "G00 X0\n").unwrap();
    std::fs::write(dir.join("d/notes.txt"), "mine").unwrap();
    let o = sidenotch_design(dir, &args);
    assert_refused_by(&o, "sidenotch-design", &["design.toml", "exists"]);
    // Forced: the earlier run's files are replaced or removed, the note is kept.
    let mut forced = args.to_vec();
    forced.push("--force");
    let o = sidenotch_design(dir, &forced);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let mut expected = first.clone();
    expected.push("notes.txt".into());
    expected.sort();
    assert_eq!(tree(&dir.join("d")), expected);
    assert_eq!(
        std::fs::read_to_string(dir.join("d/notes.txt")).unwrap(),
        "mine"
    );
    // Only the stale program, without --force: refused before the search, by name.
    std::fs::write(dir.join("d/cut/design-old.nc"), "G00 X0\n").unwrap();
    let fresh = dir.join("e");
    std::fs::create_dir_all(fresh.join("cut")).unwrap();
    std::fs::write(fresh.join("cut/design-old.nc"), "G00 X0\n").unwrap();
    let mut other = args.to_vec();
    *other.last_mut().unwrap() = "e";
    let o = sidenotch_design(dir, &other);
    assert_refused_by(
        &o,
        "sidenotch-design",
        &[
            "holds 1 file(s) of an earlier run",
            "design-old.nc",
            "--force",
        ],
    );
    assert_eq!(tree(&fresh), ["cut", "cut/design-old.nc"]);
    no_staging_left(dir);
}

#[cfg(unix)]
#[test]
fn a_signal_removes_the_staging_folders() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    for signal in ["-INT", "-TERM", "-HUP"] {
        let out = dir.join(format!("s{}", &signal[1..]));
        // 10 001 states: the figure takes long enough to be interrupted while staged.
        let mut child = Command::new(env!("CARGO_BIN_EXE_sidenotch"))
            .args(["simulate", "--forces", "0:3:0.0003", "--out"])
            .arg(&out)
            .current_dir(dir)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        // Wait until the table is staged, then interrupt.
        let staged = || {
            std::fs::read_dir(&out).is_ok_and(|mut d| {
                d.any(|e| {
                    e.is_ok_and(|e| {
                        e.file_name()
                            .to_string_lossy()
                            .starts_with(".sidenotch-staging-")
                    })
                })
            })
        };
        let t0 = std::time::Instant::now();
        while !staged() && t0.elapsed().as_secs() < 60 {
            if child.try_wait().unwrap().is_some() {
                break;
            }
            std::thread::sleep(std::time::Duration::from_millis(2));
        }
        if child.try_wait().unwrap().is_some() {
            eprintln!("{signal}: the run ended before it could be interrupted; not checked");
            continue;
        }
        let pid = child.id().to_string();
        assert!(
            Command::new("kill")
                .args([signal, &pid])
                .status()
                .unwrap()
                .success()
        );
        let status = child.wait().unwrap();
        let mut err = String::new();
        std::io::Read::read_to_string(child.stderr.as_mut().unwrap(), &mut err).unwrap();
        assert_eq!(status.code(), Some(130), "{signal}: {err}");
        assert!(err.contains("interrupted: no output was written"), "{err}");
        assert!(!out.exists(), "{signal}: {:?}", tree(dir));
    }
    no_staging_left(dir);
}

/// The disk-full case on a small tmpfs (needs permission to mount; skipped otherwise).
#[cfg(target_os = "linux")]
#[test]
fn a_full_disk_gives_one_line_and_no_partial_file() {
    let tmp = tempfile::tempdir().unwrap();
    let mnt = tmp.path().join("small");
    std::fs::create_dir(&mnt).unwrap();
    let mounted = Command::new("mount")
        .args(["-t", "tmpfs", "-o", "size=64k", "tmpfs"])
        .arg(&mnt)
        .stderr(std::process::Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    if !mounted {
        eprintln!("skipped: cannot mount a tmpfs here (needs root or CAP_SYS_ADMIN)");
        return;
    }
    let o = sidenotch(
        &mnt,
        &["simulate", "--forces", "0:3:0.01", "--json", "--out", "s"],
    );
    let err = stderr(&o);
    // The run has ended: whatever it left on the tmpfs is there now.
    let left = tree(&mnt);
    let _ = Command::new("umount").arg(&mnt).status();
    assert!(left.is_empty(), "left on the full disk: {left:?}");
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("cannot write") && err.contains("No space left"),
        "{err}"
    );
    assert!(!err.contains("Os {") && !err.contains("panicked"), "{err}");
    assert!(!err.contains(".partial"), "{err}");
}

#[test]
fn budgets_are_checked_before_the_work() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    // A million tensions loaded and unloaded on six notches.
    let o = sidenotch(
        dir,
        &[
            "simulate",
            "--forces",
            "0:1:0.000001",
            "--unload",
            "--no-plot",
            "--out",
            "s",
        ],
    );
    assert_refused(
        &o,
        &["--forces", "notch states, at most 2000000", "larger STEP"],
    );
    // Indented JSON is larger per state: 100 001 tensions (about 700 MB) do not pass.
    let o = sidenotch(
        dir,
        &[
            "simulate",
            "--forces",
            "0:1:0.00001",
            "--json",
            "--pretty",
            "--no-plot",
            "--out",
            "s",
        ],
    );
    assert_refused(&o, &["--forces", "at most 512 MB", "or CSV"]);
    assert!(!dir.join("s").exists());
    // The largest search sizes of sidenotch-design.
    let o = sidenotch_design(
        dir,
        &[
            "--target",
            "180deg",
            "--lumen",
            "12mm",
            "--samples",
            "65536",
            "--notches",
            "1..40",
        ],
    );
    assert_refused_by(
        &o,
        "sidenotch-design",
        &["--samples", "notch evaluations, at most 5e7"],
    );
    let o = sidenotch_design(
        dir,
        &[
            "--target",
            "180deg",
            "--lumen",
            "12mm",
            "--yield-samples",
            "1000000",
        ],
    );
    assert_refused_by(
        &o,
        "sidenotch-design",
        &["--yield-samples", "at most 100000"],
    );
    let o = sidenotch_design(
        dir,
        &[
            "--target",
            "180deg",
            "--lumen",
            "12mm",
            "--finalists",
            "100000",
        ],
    );
    assert_refused_by(&o, "sidenotch-design", &["--finalists", "1..=64"]);
    assert!(tree(dir).is_empty(), "{:?}", tree(dir));
}

#[test]
fn a_newline_in_a_path_does_not_break_the_config_fit_writes() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("a\nb");
    std::fs::create_dir_all(&dir).unwrap();
    let cfg = dir.join("sample.toml");
    std::fs::copy(root().join("configs/sample-2.toml"), &cfg).unwrap();
    let data = dir.join("data.csv");
    let o = sidenotch(
        tmp.path(),
        &[
            "synth",
            "--config",
            cfg.to_str().unwrap(),
            "--forces",
            "0:1.2:0.3",
            "--trials",
            "2",
            "--out",
            data.to_str().unwrap(),
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = dir.join("fitted.toml");
    let o = sidenotch(
        tmp.path(),
        &[
            "fit",
            "--config",
            cfg.to_str().unwrap(),
            "--data",
            data.to_str().unwrap(),
            "--params",
            "friction.mu",
            "--no-predictive",
            "--out",
            out.to_str().unwrap(),
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.lines().next().unwrap().contains("a\\nb"), "{text}");
    let o = sidenotch(tmp.path(), &["info", "--config", out.to_str().unwrap()]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "the written config reads: {}",
        stderr(&o)
    );
}
