//! Export one of the paper's samples to a folder: `cargo run -p sidenotch-export --example cut -- sample-1 /tmp/cut`.
fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let name = args.next().unwrap_or_else(|| "sample-1".into());
    let dir = std::path::PathBuf::from(args.next().unwrap_or_else(|| "/tmp/cut".into()));
    let comp = args.next().unwrap_or_else(|| "path".into());
    let corner: Option<f64> = args.next().and_then(|s| s.parse().ok());
    let inst = sidenotch_model::samples::instrument(&name).ok_or("unknown sample")?;
    let settings = sidenotch_export::CutSettings {
        compensation: sidenotch_export::Compensation::parse(&comp)?,
        corner_radius_mm: corner,
        ..Default::default()
    };
    let p = sidenotch_export::Profile::new(&inst, &settings)?;
    let e = sidenotch_export::export(
        &p,
        &sidenotch_export::Dialect::default(),
        &sidenotch_export::Format::ALL,
        &name,
    )?;
    std::fs::create_dir_all(&dir)?;
    for f in &e.files {
        std::fs::write(dir.join(&f.name), &f.bytes)?;
    }
    println!("{:#?}\n{:#?}", e.deviation, e.inspection.worst_intrusion);
    Ok(())
}
