//! Checks of docs/model.md §10 B1 and B6 on the fiber law.

use approx::assert_relative_eq;

use super::geometry::FiberSection;
use super::stress::{Laws, Reversal};
use super::{FiberLaw, FiberTable};
use crate::material::Material;
use crate::section::Section;

use super::geometry::tests::sections;

fn niti() -> Material {
    Material::niti_annealed(1.0)
}

/// Closure curvature of a section, 1/l_c \[1/mm\].
fn kappa_close(s: &Section) -> f64 {
    1.0 / s.l_c_mm
}

/// Linear material, r_c = 1: M = E I_CA κ to 1e-9 and u_n = C_A, both signs of κ.
#[test]
fn linear_symmetric_law_is_euler_bernoulli() {
    let e = 41_000.0;
    let m = Material::linear(e);
    for s in sections() {
        let law = FiberLaw::new(&s, &m, None);
        for &f in &[-0.8, -0.1, 1e-6, 0.05, 0.4, 1.0, 1.3] {
            let k = f * kappa_close(&s);
            let p = law.at(k, None).unwrap();
            assert_relative_eq!(p.moment_nmm, e * s.inertia_mm4 * k, max_relative = 1e-9);
            assert_relative_eq!(p.neutral_axis_mm, s.centroid_mm, max_relative = 1e-9);
            assert_relative_eq!(p.stiffness_nmm2, e * s.inertia_mm4, max_relative = 1e-9);
        }
        // The same with a superelastic law below its first knot (the elastic range).
        let law = FiberLaw::new(&s, &niti(), None);
        let k = 0.002 / (s.y_max_mm.max(s.centroid_mm - s.u_min_mm()));
        let p = law.at(k, None).unwrap();
        assert_relative_eq!(
            p.moment_nmm,
            niti().initial_modulus_mpa() * s.inertia_mm4 * k,
            max_relative = 1e-9
        );
    }
}

/// Brute force: a midpoint sum over 10⁵ strips of the chord width, with every fibre's
/// stress from the laws, at the law's neutral axis: N ≈ 0 and the same M to 1e-6.
#[test]
fn fiber_integration_matches_a_strip_sum() {
    let t = niti();
    let c = t.compression_scaled(1.4);
    for s in sections() {
        let law = FiberLaw::new(&s, &t, Some(&c));
        let shape = FiberSection::of(&s);
        let laws = Laws {
            tension: &t,
            compression: &c,
        };
        let kc = kappa_close(&s);
        let cases: Vec<(f64, Option<Reversal>)> = {
            let bu = 0.9 * kc;
            let rev = Reversal {
                kappa_per_mm: bu,
                neutral_axis_mm: law.at(bu, None).unwrap().neutral_axis_mm,
            };
            vec![
                (0.3 * kc, None),
                (0.9 * kc, None),
                (-0.6 * kc, None),
                (0.5 * kc, Some(rev)),
                (0.85 * kc, Some(rev)),
            ]
        };
        for (k, rev) in cases {
            let p = law.at(k, rev).unwrap();
            let (lo, hi) = shape.range();
            let n = 100_000;
            let du = (hi - lo) / n as f64;
            let (mut force, mut moment, mut area) = (0.0, 0.0, 0.0);
            for i in 0..n {
                let u = lo + (i as f64 + 0.5) * du;
                let b = super::geometry::tests::width(&s, u) * du;
                let e = k * (u - p.neutral_axis_mm);
                let er = rev.map(|r| r.kappa_per_mm * (u - r.neutral_axis_mm));
                let sigma = laws.fibre(e, er).stress;
                force += sigma * b;
                moment += sigma * (u - p.neutral_axis_mm) * b;
                area += b;
            }
            let scale = 500.0 * area;
            assert!(
                force.abs() <= 1e-6 * scale,
                "{:?} κ={k}: N = {force}",
                s.cut
            );
            assert_relative_eq!(moment, p.moment_nmm, max_relative = 1e-6);
        }
    }
}

/// Loading M(κ) is continuous and increasing, and its derivatives are those of the
/// values (finite differences).
#[test]
fn loading_law_is_continuous_increasing_and_differentiable() {
    let t = niti();
    let c = t.compression_scaled(1.4);
    for s in sections() {
        let law = FiberLaw::new(&s, &t, Some(&c));
        let kc = kappa_close(&s);
        let mut prev = law.at(-1.2 * kc, None).unwrap();
        let steps = 600;
        for i in 1..=steps {
            let k = kc * (-1.2 + 2.4 * i as f64 / steps as f64);
            let p = law.at(k, None).unwrap();
            assert!(p.moment_nmm > prev.moment_nmm, "{:?} κ={k}", s.cut);
            // Continuity: the jump is within the tangent's reach over the step.
            let dk = k - prev.kappa_per_mm;
            let reach = dk * p.stiffness_nmm2.max(prev.stiffness_nmm2) * 1.0001;
            assert!(p.moment_nmm - prev.moment_nmm <= reach, "{:?} κ={k}", s.cut);
            prev = p;
        }
        for &f in &[0.2, 0.55, 0.93, -0.4] {
            let k = f * kc;
            let h = 1e-6 * kc;
            let (a, b) = (law.at(k - h, None).unwrap(), law.at(k + h, None).unwrap());
            let p = law.at(k, None).unwrap();
            let fd = (b.moment_nmm - a.moment_nmm) / (2.0 * h);
            assert!(
                (p.stiffness_nmm2 - fd).abs() <= 1e-4 * p.stiffness_nmm2.abs(),
                "{:?} {:?} κ/κ_c = {f}: dM/dκ = {} vs {fd}",
                s.cut,
                s.offset_mm,
                p.stiffness_nmm2
            );
            assert!(
                (p.dneutral_mm2 - (b.neutral_axis_mm - a.neutral_axis_mm) / (2.0 * h)).abs()
                    <= 1e-4 * s.outer_radius_mm / kc,
                "{:?} κ={k}",
                s.cut
            );
        }
    }
}

/// r_c > 1: on the plateau the neutral axis moves towards the compression side (the cut
/// face) and the moment exceeds that of r_c = 1, the more so the larger r_c; for solid
/// segments the axis lies below the centroid (u_n < C_A). An annular beam (cut short of
/// the inner wall) has its r_c = 1 plateau axis above C_A, towards its narrow beam side,
/// so there u_n < C_A needs r_c large enough. (Far on the martensite tail the stretched
/// compression law lies below the tension law, so all of this is on the plateau: here the
/// beam-side fibre strains 4.5 %.)
#[test]
fn a_stronger_compression_side_moves_the_axis_and_raises_the_moment() {
    let t = niti();
    for s in sections() {
        let k = 0.045 / s.y_max_mm;
        let sym = FiberLaw::new(&s, &t, None).at(k, None).unwrap();
        let mut last = sym;
        for r_c in [1.2, 1.4, 1.6] {
            let c = t.compression_scaled(r_c);
            let p = FiberLaw::new(&s, &t, Some(&c)).at(k, None).unwrap();
            let what = format!("{:?} d = {} r_c = {r_c}", s.cut, s.offset_mm);
            assert!(p.neutral_axis_mm < last.neutral_axis_mm, "{what}");
            assert!(p.moment_nmm > last.moment_nmm, "{what}");
            if s.offset_mm >= s.inner_radius_mm {
                assert!(p.neutral_axis_mm < s.centroid_mm, "{what}");
            }
            last = p;
        }
    }
}

/// On the plateau, the real section carries more moment than Eq. 24's rectangle law.
#[test]
fn the_real_section_carries_more_than_the_paper_law_on_the_plateau() {
    let t = niti();
    for s in sections()
        .into_iter()
        .filter(|s| s.inner.area_mm2 == 0.0 && s.cut == crate::section::Cut::Planar)
    {
        let law = FiberLaw::new(&s, &t, None);
        let k = kappa_close(&s);
        let fiber = law.at(k, None).unwrap().moment_nmm;
        let eps = k * s.y_max_mm;
        let paper = t.moment_function(eps).0 * s.inertia_mm4 / s.y_max_mm;
        assert!(fiber > paper, "{fiber} vs {paper}");
    }
}

/// Unloading: equals the loading law at κ_bu and at 0, lies below it in between
/// (hysteresis), and is the loading law itself for a material without hysteresis.
#[test]
fn unloading_law_joins_loading_at_both_ends_and_lies_below() {
    let t = niti();
    let c = t.compression_scaled(1.3);
    for s in sections() {
        let law = FiberLaw::new(&s, &t, Some(&c));
        let kc = kappa_close(&s);
        let bu = law.at(kc, None).unwrap();
        let rev = Reversal {
            kappa_per_mm: kc,
            neutral_axis_mm: bu.neutral_axis_mm,
        };
        let at_bu = law.at(kc, Some(rev)).unwrap();
        assert_relative_eq!(at_bu.moment_nmm, bu.moment_nmm, max_relative = 1e-9);
        assert_relative_eq!(
            at_bu.neutral_axis_mm,
            bu.neutral_axis_mm,
            max_relative = 1e-9
        );
        for &f in &[0.2, 0.5, 0.8, 0.97] {
            let k = f * kc;
            let up = law.at(k, None).unwrap();
            let down = law.at(k, Some(rev)).unwrap();
            assert!(down.moment_nmm < up.moment_nmm, "{:?} {f}", s.cut);
            assert!(down.moment_nmm > 0.0);
        }
        let lin = Material::linear(30_000.0);
        let ll = FiberLaw::new(&s, &lin, None);
        let rev = Reversal {
            kappa_per_mm: kc,
            neutral_axis_mm: s.centroid_mm,
        };
        assert_relative_eq!(
            ll.at(0.4 * kc, Some(rev)).unwrap().moment_nmm,
            ll.at(0.4 * kc, None).unwrap().moment_nmm,
            max_relative = 1e-12
        );
    }
}

/// The table reproduces the law to its tolerance at points between its nodes, loading
/// (both signs) and unloading.
#[test]
fn tables_match_direct_integration() {
    let t = niti();
    let c = t.compression_scaled(1.4);
    for s in sections() {
        let law = FiberLaw::new(&s, &t, Some(&c));
        let kc = kappa_close(&s);
        let table = FiberTable::loading(law.clone(), 1.2 * kc, 1.2 * kc).unwrap();
        let bu = 0.9 * kc;
        let rev = Reversal {
            kappa_per_mm: bu,
            neutral_axis_mm: law.at(bu, None).unwrap().neutral_axis_mm,
        };
        let unl = FiberTable::unloading(law.clone(), rev, table.moment(bu).0).unwrap();
        let scale = table.direct(1.2 * kc).unwrap().moment_nmm;
        for i in 0..997 {
            let x = (i as f64 + 0.5) / 997.0;
            for (tab, k) in [(&table, kc * (2.4 * x - 1.2)), (&unl, bu * x)] {
                let exact = tab.direct(k).unwrap();
                let (m, _) = tab.moment(k);
                assert!(
                    (m - exact.moment_nmm).abs() <= 1e-7 * scale,
                    "{:?} κ={k}: {m} vs {}",
                    s.cut,
                    exact.moment_nmm
                );
                assert!(
                    (tab.neutral_axis_mm(k) - exact.neutral_axis_mm).abs()
                        <= 1e-6 * s.outer_radius_mm
                );
            }
        }
        assert!(table.nodes() < 2000, "{} nodes", table.nodes());
    }
}
