//! The cross-wrist study of docs/model.md: calibrate the stock on each wrist with the
//! paper's law and with the fiber law, and predict the others.
//!
//! `cargo run --release -p sidenotch-measure --example cross_wrist`

#[path = "../tests/support/cross_wrist.rs"]
mod study;

fn main() {
    let data = study::all_data();
    println!(
        "| law | calibrated on | fitted stock parameters | angle RMSE % on wrist A / B / C (calibration wrist in bold) |"
    );
    println!("|---|---|---|---|");
    for law in ["paper", "fiber"] {
        for on in 0..3 {
            let c = study::calibrate(law, on, &data);
            let shared: Vec<String> = c
                .shared
                .iter()
                .map(|(n, v, se)| match se {
                    Some(s) => format!("{} = {v:.3} ± {s:.3}", n.trim_start_matches("material.")),
                    None => format!("{} = {v:.3}", n.trim_start_matches("material.")),
                })
                .collect();
            let errors: Vec<String> = c
                .errors
                .iter()
                .enumerate()
                .map(|(k, e)| {
                    if k == on {
                        format!("**{:.2}**", e.1)
                    } else {
                        format!("{:.2}", e.1)
                    }
                })
                .collect();
            println!(
                "| {} | {} | {} | {} |",
                c.law,
                study::WRISTS[on].0,
                shared.join(", "),
                errors.join(" / ")
            );
        }
    }
}
