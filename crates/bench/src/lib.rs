//! Helpers of the benchmarks: read criterion's estimates and keep `results/bench.md` up to
//! date, one section per benchmark, each rewritten between its markers.

use std::path::{Path, PathBuf};

/// criterion's output folder, found from the running benchmark binary
/// (`target/<profile>/deps/<bench>-…` → `target/criterion`).
pub fn criterion_dir() -> PathBuf {
    std::env::current_exe()
        .ok()
        .and_then(|exe| exe.ancestors().nth(3).map(|t| t.join("criterion")))
        .unwrap_or_else(|| PathBuf::from("target/criterion"))
}

/// The estimate criterion prints for `group/id` \[ns\]: the slope of linear sampling when
/// there is one, else the mean.
pub fn estimate_ns(group: &str, id: &str) -> Option<f64> {
    let p = criterion_dir()
        .join(group.replace('/', "_"))
        .join(id)
        .join("new")
        .join("estimates.json");
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(p).ok()?).ok()?;
    v["slope"]["point_estimate"]
        .as_f64()
        .or_else(|| v["mean"]["point_estimate"].as_f64())
}

/// One line on the machine: CPU, cores, compiler.
pub fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .map(|l| l.split(':').nth(1).unwrap_or("").trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let cores = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    let rustc = std::process::Command::new("rustc")
        .arg("--version")
        .output()
        .ok()
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_default();
    format!("{cpu}, {cores} cores, {rustc}")
}

/// Replace section `name` of `<workspace>/results/bench.md` (between its markers), keeping
/// every other section; `crate_dir` is the benchmark's `CARGO_MANIFEST_DIR`.
pub fn write_section(crate_dir: &str, name: &str, body: &str) {
    let path = Path::new(crate_dir).join("../../results/bench.md");
    let old = std::fs::read_to_string(&path).unwrap_or_else(|_| {
        "# Benchmarks\n\nFigures measured by the commands named in each section; each section is rewritten by its own benchmark.\n".into()
    });
    let (begin, end) = (
        format!("<!-- {name}:begin -->"),
        format!("<!-- {name}:end -->"),
    );
    let section = format!("{begin}\n{body}{end}");
    let new = match (old.find(&begin), old.find(&end)) {
        (Some(a), Some(b)) if b > a => format!("{}{}{}", &old[..a], section, &old[b + end.len()..]),
        _ => format!("{}\n\n{}\n", old.trim_end(), section),
    };
    if let Some(dir) = path.parent() {
        let _ = std::fs::create_dir_all(dir);
    }
    if let Err(e) = std::fs::write(&path, new) {
        eprintln!("cannot write {}: {e}", path.display());
    }
}
