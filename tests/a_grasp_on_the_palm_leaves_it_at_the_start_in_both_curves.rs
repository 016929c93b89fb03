//! A grasp that rests on the palm, pulled away from it, leaves the palm at once. The static
//! curve starts with that change at u = 0 (`palm lost`); the rig's curve starts, as the static
//! one does, with the settled grasp at u = 0, so the same change is there and the kinks match.
//! Random hand 9 of the campaign seeded 42 (three phalanges, the rig's own finger) at 90°:
//! before, the rig's curve began with its first sample, already off the palm, and the gate
//! failed on a missing kink alone (F_h 0.10 %, RMS 0.25 %).

use handrig::campaign::{random_hand, StaticFinger};
use handrig::curve::Feature;
use handrig::pulltest::{PullRequest, PullTest};

#[test]
fn the_palm_lost_at_the_start_is_a_kink_of_both_curves() {
    let s = StaticFinger::Rig.scenario_of(&random_hand(42, 9)).unwrap();
    let request = PullRequest::unrecorded();
    let test = PullTest::new(&s, &request).unwrap();
    let r = test.direction(90.0).unwrap();
    assert!(r.rig.grasp_contacts.palm, "the grasp rests on the palm");
    let c = &r.comparison;
    let first = |k: &[handrig::model::ContactEvent]| {
        k.first().map(|e| (e.u_m, e.before.palm, e.after.palm))
    };
    assert_eq!(first(&c.reference.kinks), Some((0.0, true, false)));
    assert_eq!(first(&c.test.kinks), Some((0.0, true, false)));
    let kinks: Vec<_> = c
        .checks
        .iter()
        .filter(|k| k.feature == Feature::Kink && !k.pass)
        .map(|k| k.what.clone())
        .collect();
    assert!(kinks.is_empty(), "{kinks:?}");
}
