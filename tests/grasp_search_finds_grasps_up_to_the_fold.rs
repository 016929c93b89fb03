//! Near the largest graspable radius the stable grasp (all phalanges) and the unstable pinch
//! (distal phalanges) approach each other on the symmetry axis and merge at a fold. The grasp
//! search must find the stable grasp right up to the fold, even when both equilibria lie within
//! one of its scan steps. The fold radius comes from an independent brute-force oracle: a scan
//! of the axis 100 times finer than the search's, continued from the palm, bisected in r.

use handrig::statics::{find_grasp, Policy};
use handrig::{Hand, Scenario, StaticModel, Vec2};
use std::path::Path;

/// Whether the axis has a free equilibrium where F_c,y turns from pushing the object out to
/// pulling it in, on a scan 100 times finer than the search's (L/8000).
fn fine_scan_has_grasp(hand: &Hand, r: f64) -> bool {
    let model = StaticModel::new(hand, r);
    let (palm, top) = (model.palm_height_m(), model.reach_height_m());
    let step = hand.finger_length_m() / 8000.0;
    let mut prev: Option<handrig::statics::HandState> = None;
    let mut y = palm;
    while y <= top {
        let cur = model
            .solve(Vec2::new(0.0, y), prev.as_ref(), Policy::MostClosed)
            .ok();
        if let (Some(p), Some(c)) = (prev, cur) {
            if p.force.y > 0.0 && c.force.y <= 0.0 && p.same_contacts(&c) {
                return true;
            }
        }
        prev = cur;
        y += step;
    }
    false
}

/// The fold radius between `lo` (a grasp) and `hi` (none) by bisection to 1 µm.
fn fold_radius(hand: &Hand, mut lo: f64, mut hi: f64) -> f64 {
    assert!(fine_scan_has_grasp(hand, lo) && !fine_scan_has_grasp(hand, hi));
    while hi - lo > 1e-6 {
        let mid = 0.5 * (lo + hi);
        if fine_scan_has_grasp(hand, mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

fn check_up_to_the_fold(name: &str, hand: &Hand, lo: f64, hi: f64) {
    let fold = fold_radius(hand, lo, hi);
    for below_mm in [1.0, 0.5, 0.2, 0.1, 0.05] {
        let r = fold - below_mm * 1e-3;
        let g = find_grasp(&StaticModel::new(hand, r));
        assert!(
            g.is_ok(),
            "{name}: no stable grasp {below_mm} mm below the fold at r = {:.4} mm: {:?}",
            fold * 1e3,
            g.err()
        );
    }
}

#[test]
fn the_paper_hands_grasp_up_to_their_fold() {
    for (file, lo_mm, hi_mm) in [
        ("scenarios/two_phalanx.toml", 85.0, 86.0),
        ("scenarios/three_phalanx.toml", 93.0, 94.0),
    ] {
        let s = Scenario::from_file(Path::new(file)).unwrap();
        check_up_to_the_fold(file, &s.hand, lo_mm * 1e-3, hi_mm * 1e-3);
    }
}

#[test]
fn other_hands_grasp_up_to_their_fold() {
    let hands = [
        (
            "short palm, long distal",
            0.02,
            vec![0.07, 0.09],
            vec![0.01, 0.006],
        ),
        (
            "wide palm, Eq. 20 ratios",
            0.04,
            vec![0.08, 0.08],
            vec![0.01, 0.005],
        ),
        (
            "three phalanges, equal ratios",
            0.03,
            vec![0.06, 0.05, 0.05],
            vec![0.01, 0.008, 0.006],
        ),
    ];
    for (name, b, lengths, radii) in hands {
        let hand = Hand::new(b, 0.0085, 22.0, lengths, radii);
        // Bracket the fold on a 1 mm grid from a radius the fine scan grasps.
        let mut lo = 0.03;
        if !fine_scan_has_grasp(&hand, lo) {
            continue;
        }
        while fine_scan_has_grasp(&hand, lo + 1e-3) && lo < 0.2 {
            lo += 1e-3;
        }
        check_up_to_the_fold(name, &hand, lo, lo + 1e-3);
    }
}
