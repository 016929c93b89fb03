//! The radius search reaches the graspable radii of a hand that cannot grasp its reference
//! object from above, along a chain of radii without a grasp, so the first graspable radius it
//! meets has no seed. Found cold or not, the ends of the range must be where the independent
//! reference puts them: a radius next to a graspable one is searched again from that grasp.
//! The hand is random hand 14 of the campaign seeded 20261223 (five phalanges, no stops):
//! its reference object (51 mm) is not graspable, and the cold finger search misses its 39 mm
//! grasp on the palm, which its 38 mm grasp leads straight to.

use handrig::campaign::random_hand;
use handrig::campaign::reference::graspable_radii;
use handrig::statics::grasp::radius_search;

#[test]
fn the_largest_graspable_radius_is_the_references_when_searched_from_above() {
    let h = random_hand(20261223, 14);
    let hand = h.hand_without_stops();
    let search = radius_search(&hand, 51e-3, 1e-3);
    let r_max = search.r_max_m.expect("a graspable radius");
    // The reference at r_max and the next radius: graspable, then not.
    let reference = graspable_radii(&hand, &[r_max, r_max + 1e-3]).unwrap();
    assert_eq!(
        reference,
        vec![true, false],
        "r_max {:.0} mm: the reference's grasps at r_max and r_max + 1 mm",
        r_max * 1e3
    );
    // The reference radius itself has no grasp: the range was reached from above.
    assert!(search.outcomes[search.radii_m.iter().position(|&r| r == 51e-3).unwrap()].is_err());
}
