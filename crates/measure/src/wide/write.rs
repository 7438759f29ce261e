//! A measurement set as a wide table (one row per trial and tension), the way benches
//! write them: what `synth --layout wide` writes and `import` reads back.

use crate::data::{Measurements, Quantity, num};

use super::NotchOrder;

/// Letter of the k-th notch column (A, B, …, Z, AA, …).
fn letter(k: usize) -> String {
    let mut k = k + 1;
    let mut s = Vec::new();
    while k > 0 {
        let r = (k - 1) % 26;
        s.push(b'A' + r as u8);
        k = (k - 1) / 26;
    }
    s.reverse();
    String::from_utf8(s).unwrap_or_default()
}

/// The wide table of `data` with the notch columns in `order`, and the `--columns`
/// mapping that reads it back. Columns: `Trial`, `Phase` (only with unloading rows),
/// `Force (N)`, `Notch A (deg)`, … (`A` the first in `order`), `Total (deg)`, then the
/// corners `O2 x A (mm)`, … of the quantities present.
pub fn to_wide(data: &Measurements, order: NotchOrder) -> (String, String) {
    let n = data.max_notch();
    let present = |f: &dyn Fn(usize) -> Quantity| {
        (1..=n).any(|j| data.groups.iter().any(|g| g.values.contains_key(&f(j))))
    };
    let theta = data
        .groups
        .iter()
        .any(|g| g.values.contains_key(&Quantity::Theta));
    let unload = data.has_unloading();
    type Make = fn(usize) -> Quantity;
    let lists: [(&str, &str, Make); 5] = [
        ("notch", "Notch {} (deg)", Quantity::ThetaJ),
        ("x_O2", "O2 x {} (mm)", Quantity::XO2),
        ("y_O2", "O2 y {} (mm)", Quantity::YO2),
        ("x_O3", "O3 x {} (mm)", Quantity::XO3),
        ("y_O3", "O3 y {} (mm)", Quantity::YO3),
    ];
    let mut header = vec!["Trial".to_string()];
    let mut mapping = vec!["trial=Trial".to_string()];
    if unload {
        header.push("Phase".into());
        mapping.push("phase=Phase".into());
    }
    header.push("Force (N)".into());
    mapping.push("force=Force (N)".into());
    // Column k (0-based, in `order`) holds notch order.notch(k, n).
    let mut columns: Vec<Quantity> = Vec::new();
    for (key, pattern, make) in lists.iter() {
        if !present(make) {
            continue;
        }
        let names: Vec<String> = (0..n).map(|k| pattern.replace("{}", &letter(k))).collect();
        mapping.push(format!("{key}={}..{}", names[0], names[n - 1]));
        header.extend(names);
        columns.extend((0..n).map(|k| make(order.notch(k, n))));
        if *key == "notch" && theta {
            header.push("Total (deg)".into());
            mapping.push("theta=Total (deg)".into());
            columns.push(Quantity::Theta);
        }
    }
    if theta && !columns.contains(&Quantity::Theta) {
        header.push("Total (deg)".into());
        mapping.push("theta=Total (deg)".into());
        columns.push(Quantity::Theta);
    }
    // Every cell once: (trial, group) → the row's cells, in trial then group order.
    let slot: std::collections::HashMap<Quantity, usize> =
        columns.iter().enumerate().map(|(k, q)| (*q, k)).collect();
    let mut rows: std::collections::BTreeMap<(u32, usize), Vec<Option<String>>> =
        std::collections::BTreeMap::new();
    for (gi, g) in data.groups.iter().enumerate() {
        for (q, v) in &g.values {
            let Some(&k) = slot.get(q) else { continue };
            for &(t, x) in v {
                let cells = rows
                    .entry((t, gi))
                    .or_insert_with(|| vec![None; columns.len()]);
                // The first reading of a trial, as before (a trial has one per group).
                cells[k].get_or_insert_with(|| num(x));
            }
        }
    }
    let mut w = csv::Writer::from_writer(Vec::new());
    let _ = w.write_record(&header);
    for ((t, gi), cells) in rows {
        let g = &data.groups[gi];
        let mut row = vec![t.to_string()];
        if unload {
            row.push(g.phase.as_str().to_string());
        }
        row.push(num(g.force_n));
        row.extend(cells.into_iter().map(Option::unwrap_or_default));
        let _ = w.write_record(&row);
    }
    let text = w
        .into_inner()
        .map(|b| String::from_utf8_lossy(&b).into_owned())
        .unwrap_or_default();
    (text, mapping.join(","))
}

#[cfg(test)]
mod tests {
    use super::letter;

    #[test]
    fn letters_run_like_spreadsheet_columns() {
        assert_eq!(letter(0), "A");
        assert_eq!(letter(25), "Z");
        assert_eq!(letter(26), "AA");
        assert_eq!(letter(27), "AB");
    }
}
