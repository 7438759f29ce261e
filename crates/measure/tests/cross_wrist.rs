//! Calibrate once, predict the next wrist (issue 10): on three synthetic wrists of one
//! stock made with the fiber law (r_c = 1.4) and rest angles of their own, the fiber law
//! calibrated on one wrist predicts the other two to the noise, the paper's law does not.

#[path = "support/cross_wrist.rs"]
mod study;

#[test]
fn the_fiber_law_carries_from_wrist_to_wrist_and_the_paper_law_does_not() {
    let data = study::all_data();
    let paper = study::calibrate("paper", 0, &data);
    let fiber = study::calibrate("fiber", 0, &data);
    // The fiber law recovers the stock (μ = 0.2, plateau scale 1.1, r_c = 1.4).
    let get = |c: &study::Calibration, n: &str| c.shared.iter().find(|s| s.0 == n).unwrap().1;
    assert!((get(&fiber, "friction.mu") - 0.2).abs() < 0.02);
    assert!((get(&fiber, "material.plateau_scale") - 1.1).abs() < 0.03);
    assert!((get(&fiber, "material.compression_ratio") - 1.4).abs() < 0.05);
    for k in 1..3 {
        let (p, f) = (paper.errors[k].1, fiber.errors[k].1);
        assert!(
            f < 0.5 * p,
            "{}: predicted angle RMSE fiber {f:.2} % vs paper {p:.2} %",
            paper.errors[k].0
        );
        assert!(
            f < 1.0,
            "{}: fiber law predicts within {f:.2} %",
            fiber.errors[k].0
        );
    }
}
