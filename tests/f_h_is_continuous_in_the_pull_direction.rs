//! One answer per direction: F_h(W) of the three-phalanx paper hand is continuous near the palm,
//! where several contact events (the palm gained, a proximal stop, a proximal contact lost)
//! coincide, and the weakest direction reported is the least F_h the search computed and no
//! more than any direction of a fine scan. The object sliding along the palm reaches the
//! proximal phalanx lying flat on its 0° stop, the palm's own line: the force that phalanx
//! carries there is the finger's to decide, not the order in which the events are met.

use handrig::statics::analysis::WEAKEST_ANGLE_TOL_RAD;
use handrig::statics::grasp::find_grasp;
use handrig::statics::hold::{hold_curve, HoldOptions};
use handrig::{analyse, Scenario, StaticModel, StaticRequest};

/// F_h of the three-phalanx paper hand at W = 0.01°, 0.02°, ..., 2°.
fn scan() -> (Scenario, Vec<(f64, f64)>) {
    let s = Scenario::from_file(std::path::Path::new("scenarios/three_phalanx.toml")).unwrap();
    let model = StaticModel::new(&s.hand, s.object_radius_m);
    let grasp = find_grasp(&model).unwrap();
    let opts = HoldOptions::for_scenario(&s);
    let scan = (1..=200)
        .map(|k| {
            let w_deg = 0.01 * k as f64;
            let c = hold_curve(&model, &grasp, w_deg.to_radians(), &opts);
            (w_deg, c.f_h_refined_n)
        })
        .collect();
    (s, scan)
}

#[test]
fn f_h_changes_by_less_than_a_thousandth_between_directions_a_hundredth_of_a_degree_apart() {
    let (_, scan) = scan();
    let jumps: Vec<String> = scan
        .windows(2)
        .filter(|p| (p[1].1 - p[0].1).abs() >= 1e-3 * p[0].1)
        .map(|p| format!("{}° {} N -> {}° {} N", p[0].0, p[0].1, p[1].0, p[1].1))
        .collect();
    assert!(jumps.is_empty(), "F_h jumps:\n{}", jumps.join("\n"));
}

#[test]
fn the_weakest_direction_is_the_least_f_h_computed_and_no_scanned_direction_is_weaker() {
    let (s, scan) = scan();
    // The weakest direction reported is the least F_h of the search, and no direction of the
    // scan is weaker (beyond the search's angle tolerance).
    let a = analyse(&s, &StaticRequest::default());
    let w = a.weakest.expect("a weakest direction");
    let least_of_search = w
        .grid
        .iter()
        .filter_map(|(_, f)| *f)
        .fold(f64::INFINITY, f64::min);
    assert!(
        w.f_h_refined_n <= least_of_search,
        "{} > {least_of_search}",
        w.f_h_refined_n
    );
    if let Some(b) = &w.boundary {
        for (_, f) in &b.approach {
            assert!(
                w.f_h_refined_n <= *f + 1e-12,
                "{} > approach {f}",
                w.f_h_refined_n
            );
        }
    }
    let least_of_scan = scan.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
    let slack = 1e-6 * least_of_scan + WEAKEST_ANGLE_TOL_RAD;
    assert!(
        w.f_h_refined_n <= least_of_scan + slack,
        "weakest {} N at {}°, the scan's least {least_of_scan} N",
        w.f_h_refined_n,
        w.angle_rad.to_degrees()
    );
}
