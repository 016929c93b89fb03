//! The curve-shape gate against the regressions a hand designer's CI must catch: for the static
//! 30° and 90° curves of both paper hands, each mutant below fails, with a failed check that
//! names the feature, and the unmutated curve passes.

use handrig::curve::{compare, Curve, CurvePoint, Feature, Tolerances};
use handrig::model::Contacts;
use handrig::statics::{find_grasp, hold_curve, HoldOptions};
use handrig::{Scenario, StaticModel};
use std::path::Path;

fn reference(file: &str, deg: f64) -> Curve {
    let s = Scenario::from_file(Path::new(file)).unwrap();
    let model = StaticModel::new(&s.hand, s.object_radius_m);
    let g = find_grasp(&model).unwrap();
    let opts = HoldOptions {
        sample_step_m: 0.25e-3,
        ..HoldOptions::for_scenario(&s)
    };
    Curve::from(&hold_curve(&model, &g, deg.to_radians(), &opts))
}

fn cases() -> Vec<(String, Curve)> {
    let mut out = Vec::new();
    for file in ["scenarios/two_phalanx.toml", "scenarios/three_phalanx.toml"] {
        for deg in [30.0, 90.0] {
            out.push((format!("{file} at {deg}°"), reference(file, deg)));
        }
    }
    out
}

/// The mutant fails, and among its failed checks is one about `feature`.
fn fails_on(name: &str, reference: &Curve, mutant: &Curve, feature: Feature, word: &str) {
    let c = compare(reference, mutant, &Tolerances::default());
    let failed: Vec<_> = c.checks.iter().filter(|k| !k.pass).collect();
    assert!(!c.pass, "{name}: the mutant passed");
    assert!(
        failed
            .iter()
            .any(|k| k.feature == feature && k.what.contains(word)),
        "{name}: no failed {feature:?} check naming `{word}`: {:?}",
        failed.iter().map(|k| &k.what).collect::<Vec<_>>()
    );
}

/// The indices of the points where the contacts differ from the point before.
fn kink_indices(c: &Curve) -> Vec<usize> {
    (1..c.points.len())
        .filter(|&i| c.points[i].contacts != c.points[i - 1].contacts)
        .collect()
}

fn relabel(c: &Curve, from_u: f64, to_u: f64, label: Contacts) -> Curve {
    let mut m = c.clone();
    for p in m
        .points
        .iter_mut()
        .filter(|p| p.u_m > from_u && p.u_m <= to_u)
    {
        p.contacts = Some(label);
    }
    m
}

#[test]
fn the_unmutated_curve_passes() {
    for (name, c) in cases() {
        let r = compare(&c, &c.clone(), &Tolerances::default());
        assert!(
            r.pass,
            "{name}: {:?}",
            r.checks.iter().filter(|k| !k.pass).collect::<Vec<_>>()
        );
    }
}

#[test]
fn a_curve_truncated_after_the_peak_fails_on_its_end() {
    for (name, c) in cases() {
        let peak = c
            .points
            .iter()
            .max_by(|a, b| a.force_n.total_cmp(&b.force_n))
            .unwrap()
            .u_m;
        let cut = peak + 0.3 * (c.end_u_m() - peak);
        let mut m = c.clone();
        m.points.retain(|p| p.u_m <= cut);
        assert!(c.end_u_m() - cut > 2e-3, "{name}: the cut is near the end");
        fails_on(&name, &c, &m, Feature::End, "end");
    }
}

#[test]
fn a_kink_moved_by_1_mm_fails() {
    for (name, c) in cases() {
        let i = kink_indices(&c)[0];
        let (u, before) = (c.points[i - 1].u_m, c.points[i - 1].contacts.unwrap());
        let m = relabel(&c, u, u + 1e-3, before);
        fails_on(&name, &c, &m, Feature::Kink, "kink");
    }
}

#[test]
fn swapped_contact_labels_fail() {
    // The case: L and R swapped in the whole contacts column of the 30° curve.
    let c = reference("scenarios/two_phalanx.toml", 30.0);
    let mut m = c.clone();
    for p in &mut m.points {
        if let Some(k) = &mut p.contacts {
            k.fingers.swap(0, 1);
        }
    }
    assert_ne!(m, c, "the 30° pull is not symmetric");
    fails_on(
        "two_phalanx at 30°, L and R swapped",
        &c,
        &m,
        Feature::Kink,
        "kink",
    );
    // And two labels swapped with each other: the first kink's before and after.
    for (name, c) in cases() {
        let i = kink_indices(&c)[0];
        let mut m = c.clone();
        let (a, b) = (m.points[i - 1].contacts, m.points[i].contacts);
        m.points[i - 1].contacts = b;
        m.points[i].contacts = a;
        fails_on(&name, &c, &m, Feature::Kink, "kink");
    }
}

#[test]
fn an_extra_zero_crossing_fails() {
    for (name, c) in cases() {
        let mut m = c.clone();
        let at = 0.4 * c.end_u_m();
        for p in m.points.iter_mut().filter(|p| (p.u_m - at).abs() < 0.5e-3) {
            p.force_n = -p.force_n.abs() - 0.05;
        }
        fails_on(&name, &c, &m, Feature::ZeroCrossing, "extra zero crossing");
    }
}

#[test]
fn a_force_1_percent_stronger_fails() {
    for (name, c) in cases() {
        let mut m = c.clone();
        for p in &mut m.points {
            p.force_n *= 1.01;
        }
        fails_on(&name, &c, &m, Feature::PeakForce, "peak force");
    }
}

#[test]
fn an_extra_kink_fails() {
    for (name, c) in cases() {
        // The palm "touches" for 1 mm in the middle of the longest stretch without a kink.
        let mut marks: Vec<f64> = kink_indices(&c).iter().map(|&i| c.points[i].u_m).collect();
        marks.insert(0, 0.0);
        marks.push(c.end_u_m() - 1e-3);
        let (a, b) = marks
            .windows(2)
            .map(|w| (w[0], w[1]))
            .max_by(|x, y| (x.1 - x.0).total_cmp(&(y.1 - y.0)))
            .unwrap();
        let from = 0.5 * (a + b) - 0.5e-3;
        let mut m = c.clone();
        for p in m
            .points
            .iter_mut()
            .filter(|p| p.u_m > from && p.u_m <= from + 1e-3)
        {
            if let Some(k) = &mut p.contacts {
                k.palm = !k.palm;
            }
        }
        fails_on(&name, &c, &m, Feature::Kink, "extra kink");
    }
}

#[test]
fn a_missing_kink_fails() {
    for (name, c) in cases() {
        // The last kink well inside the curve undone: the contacts before it hold to the end.
        let last = *kink_indices(&c)
            .iter()
            .rfind(|&&i| c.points[i].u_m < c.end_u_m() - 1e-3)
            .unwrap();
        let before = c.points[last - 1].contacts.unwrap();
        let m = relabel(&c, c.points[last - 1].u_m, f64::INFINITY, before);
        fails_on(&name, &c, &m, Feature::Kink, "missing kink");
    }
}

#[test]
fn kinks_without_contact_data_are_matched_by_position() {
    for (name, c) in cases() {
        let strip = |c: &Curve| Curve {
            points: c
                .points
                .iter()
                .map(|p| CurvePoint {
                    contacts: None,
                    ..p.clone()
                })
                .collect(),
            ..c.clone()
        };
        let plain = strip(&c);
        assert!(
            compare(&plain, &plain, &Tolerances::default()).pass,
            "{name}"
        );
        let mut shifted = plain.clone();
        for p in &mut shifted.points {
            p.u_m += 3e-3 * (p.u_m / c.end_u_m());
        }
        // A curve stretched by 3 mm over its length moves its end.
        assert!(
            !compare(&plain, &shifted, &Tolerances::default()).pass,
            "{name}"
        );
    }
}

/// A smooth maximum (a stiff cable's peak, no contact change at it): F = 2 − (u − 20 mm)² / (50 mm²)
/// N, contacts unchanged. Its top within the 0.5 % force tolerance is ±√(0.01 · 50) mm ≈ ±0.71 mm
/// wide, so a peak 0.6 mm away is the same peak, and one 1.5 mm away is not. A peak at a kink keeps
/// the 0.5 mm tolerance (`a_kink_moved_by_1_mm_fails` and the shifted-peak mutants above).
#[test]
fn a_smooth_maximum_is_located_within_its_top() {
    let label: Contacts = "L2/R2".parse().unwrap();
    let smooth = |shift_mm: f64| Curve {
        source: format!("parabola shifted {shift_mm} mm"),
        points: (0..=400)
            .map(|i| {
                let u_mm = i as f64 * 0.1;
                let d = u_mm - 20.0 - shift_mm;
                CurvePoint {
                    u_m: u_mm * 1e-3,
                    force_n: 2.0 - d * d / 50.0,
                    contacts: Some(label),
                }
            })
            .collect(),
        end_reason: None,
    };
    let r = smooth(0.0);
    let near = compare(&r, &smooth(0.6), &Tolerances::default());
    let peak = near
        .checks
        .iter()
        .find(|k| k.feature == Feature::PeakPosition)
        .unwrap();
    assert!(
        peak.pass && peak.what.contains("smooth maximum"),
        "{peak:?}"
    );
    assert!((peak.tolerance - 0.7).abs() < 0.05, "{}", peak.tolerance);
    fails_on(
        "1.5 mm",
        &r,
        &smooth(1.5),
        Feature::PeakPosition,
        "smooth maximum",
    );
}
