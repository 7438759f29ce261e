//! χ² profile of one parameter: `profile CONFIG DATA PARAM LO HI N`.
use sidenotch_measure::{Measurements, ParamRef, fit::Objective, noise::estimate};
use sidenotch_model::Instrument;
use std::path::Path;
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let inst = Instrument::load(Path::new(&a[1])).unwrap();
    let data = Measurements::load(Path::new(&a[2])).unwrap();
    let p = ParamRef::parse(&inst, &a[3]).unwrap();
    let (lo, hi, n): (f64, f64, usize) = (
        a[4].parse().unwrap(),
        a[5].parse().unwrap(),
        a[6].parse().unwrap(),
    );
    let noise = estimate(&data);
    let ps = [p];
    let obj = Objective::new(&inst, &data, &noise, &ps);
    for k in 0..=n {
        let v = lo + (hi - lo) * k as f64 / n as f64;
        println!("{v:.5} {:.1}", obj.chi2(&[v]));
    }
}
