use super::*;

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn nothing_reaches_the_target_before_commit_and_everything_after() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out").join("run");
    let mut tx = Outputs::new(false);
    tx.plan(&out.join("a.csv")).unwrap();
    tx.write(&out.join("a.csv"), b"one").unwrap();
    tx.write(&out.join("sub").join("b.csv"), b"two").unwrap();
    assert!(!out.join("a.csv").exists());
    assert!(!out.join("sub").join("b.csv").exists());
    let done = tx.commit().unwrap();
    assert_eq!(done.len(), 2);
    assert_eq!(std::fs::read(out.join("a.csv")).unwrap(), b"one");
    assert_eq!(std::fs::read(out.join("sub/b.csv")).unwrap(), b"two");
    assert_eq!(names(&out), ["a.csv", "sub"], "no staging folder is left");
}

#[test]
fn a_dropped_transaction_leaves_nothing_not_even_its_folders() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("new").join("deeper");
    {
        let mut tx = Outputs::new(false);
        tx.write(&out.join("a.csv"), b"x").unwrap();
        assert!(out.exists());
    }
    assert!(names(tmp.path()).is_empty(), "{:?}", names(tmp.path()));
}

#[test]
fn existing_files_need_force_and_keep_their_permissions() {
    let tmp = tempfile::tempdir().unwrap();
    let p = tmp.path().join("a.csv");
    std::fs::write(&p, "old").unwrap();
    let e = Outputs::new(false).plan(&p).unwrap_err().to_string();
    assert!(e.ends_with("exists; use --force to overwrite it (or --out another folder)"));
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&p, std::fs::Permissions::from_mode(0o600)).unwrap();
        let mut tx = Outputs::new(true);
        tx.write(&p, b"new").unwrap();
        tx.commit().unwrap();
        let mode = std::fs::metadata(&p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, 0o600);
        assert_eq!(std::fs::read(&p).unwrap(), b"new");
    }
}

#[cfg(unix)]
#[test]
fn links_devices_and_folders_are_never_replaced_even_with_force() {
    let tmp = tempfile::tempdir().unwrap();
    let target = tmp.path().join("target.csv");
    std::fs::write(&target, "keep").unwrap();
    let link = tmp.path().join("link.csv");
    std::os::unix::fs::symlink(&target, &link).unwrap();
    let mut tx = Outputs::new(true);
    let e = tx.plan(&link).unwrap_err().to_string();
    assert!(
        e.contains("is a symbolic link; sidenotch replaces only regular files"),
        "{e}"
    );
    let e = tx.plan(Path::new("/dev/null")).unwrap_err().to_string();
    assert!(e.contains("is a character device"), "{e}");
    let e = tx.plan(tmp.path()).unwrap_err().to_string();
    assert!(e.contains("is a directory"), "{e}");
    assert_eq!(std::fs::read_to_string(&target).unwrap(), "keep");
}

#[test]
fn a_target_that_appears_during_the_run_is_refused_at_commit() {
    let tmp = tempfile::tempdir().unwrap();
    let p = tmp.path().join("a.csv");
    let mut tx = Outputs::new(false);
    tx.write(&p, b"mine").unwrap();
    std::fs::write(&p, "theirs").unwrap();
    assert!(matches!(tx.commit(), Err(FileError::Exists { .. })));
    assert_eq!(std::fs::read_to_string(&p).unwrap(), "theirs");
    assert_eq!(names(tmp.path()), ["a.csv"]);
}

fn design_family(rel: &Path) -> bool {
    rel.extension().is_some_and(|e| e == "nc" || e == "toml")
}

#[test]
fn an_owned_folder_never_mixes_runs() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("design");
    std::fs::create_dir_all(dir.join("cut")).unwrap();
    std::fs::write(dir.join("design.toml"), "old").unwrap();
    std::fs::write(dir.join("cut/old-name.nc"), "old").unwrap();
    std::fs::write(dir.join("notes.txt"), "the user's").unwrap();
    // Without --force: the stale program is named before any work.
    let mut tx = Outputs::new(false);
    tx.own_folder(&dir, design_family);
    let e = tx.plan(&dir.join("design.toml")).unwrap_err().to_string();
    assert!(e.contains("exists"), "{e}");
    let mut tx = Outputs::new(false);
    tx.own_folder(&dir, design_family);
    tx.plan(&dir.join("cut/new-name.nc")).unwrap();
    let e = tx.check_stale().unwrap_err().to_string();
    assert!(e.contains("holds 2 file(s) of an earlier run"), "{e}");
    // With --force: replaced and removed as one step; other files are left alone.
    let mut tx = Outputs::new(true);
    tx.own_folder(&dir, design_family);
    tx.write(&dir.join("design.toml"), b"new").unwrap();
    tx.write(&dir.join("cut/new-name.nc"), b"new").unwrap();
    tx.check_stale().unwrap();
    tx.commit().unwrap();
    assert_eq!(names(&dir), ["cut", "design.toml", "notes.txt"]);
    assert_eq!(names(&dir.join("cut")), ["new-name.nc"]);
    assert_eq!(
        std::fs::read_to_string(dir.join("notes.txt")).unwrap(),
        "the user's"
    );
}

#[cfg(unix)]
#[test]
fn a_failed_commit_undoes_every_move() {
    let tmp = tempfile::tempdir().unwrap();
    let a = tmp.path().join("a.csv");
    let locked = tmp.path().join("locked");
    std::fs::create_dir(&locked).unwrap();
    std::fs::write(&a, "old a").unwrap();
    let b = locked.join("b.csv");
    let mut tx = Outputs::new(true);
    tx.write(&a, b"new a").unwrap();
    tx.write(&b, b"new b").unwrap();
    // The staged b disappears: the second move fails after the first succeeded.
    let staged_b = tx.stage(&b).unwrap();
    std::fs::remove_file(&staged_b).unwrap();
    assert!(tx.commit().is_err());
    assert_eq!(std::fs::read_to_string(&a).unwrap(), "old a");
    assert!(!b.exists());
    assert_eq!(names(tmp.path()), ["a.csv", "locked"]);
    assert!(names(&locked).is_empty());
}

#[test]
fn an_abort_removes_a_staging_folder_that_is_being_written_into() {
    // A figure drawn outside the lock keeps adding files while an interrupt aborts.
    for round in 0..20 {
        let tmp = tempfile::tempdir().unwrap();
        let out = tmp.path().join("run");
        let mut tx = Outputs::new(false);
        tx.create_folder(&out).unwrap();
        let staged = tx.stage(&out.join("table.csv")).unwrap();
        std::fs::write(&staged, b"rows").unwrap();
        let folder = staged.parent().unwrap().to_path_buf();
        let writer = {
            let folder = folder.clone();
            std::thread::spawn(move || {
                // Until the folder is gone (creating a file in it then fails), at most
                // a million files.
                let mut k = 0;
                while k < 1_000_000
                    && std::fs::write(folder.join(format!(".shapes.{k}.partial.svg")), b"<svg/>")
                        .is_ok()
                {
                    k += 1;
                }
                k
            })
        };
        while std::fs::read_dir(&folder).map_or(0, |d| d.count()) < 50 {
            std::thread::yield_now();
        }
        tx.abort();
        let written = writer.join().unwrap();
        assert!(
            (49..1_000_000).contains(&written),
            "round {round}: {written}"
        );
        assert!(!folder.exists(), "round {round}: {:?}", names(&folder));
        assert!(
            !out.exists(),
            "round {round}: the run's folder is removed too"
        );
    }
}
