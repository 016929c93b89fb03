//! Where the static curve ends because a finger has no equilibrium left, the rig's phalanx
//! swings onto its stop within a sample or two, and its contacts carry an impulse of several
//! times the quasi-static force. That impulse is not F_h: the swinging phalanx is a snap, and the
//! rig's curve ends there. Random hand 27 of the campaign seeded 42 (two phalanges, the rig's own
//! finger) at 30°: R1 is lost at 7.90 mm, R2 swings from 132° onto its 170° stop, and the load
//! cell reads a contact impulse at the swing (11.5 N at 32 solver iterations) against the
//! quasi-static peak of 2.73 N.

use handrig::campaign::{random_hand, StaticFinger};
use handrig::pulltest::{PullRequest, PullTest};
use handrig::rig::Snapped;

#[test]
fn a_phalanx_swinging_onto_its_stop_ends_the_curve_before_its_impulse() {
    let s = StaticFinger::Rig.scenario_of(&random_hand(42, 27)).unwrap();
    let request = PullRequest::unrecorded();
    let test = PullTest::new(&s, &request).unwrap();
    let r = test.direction(30.0).unwrap();
    let static_end_m = r.static_curve.u_end_m;
    let static_f_h = r.static_curve.f_h_refined_n;
    let snap = r.rig.snap.expect("the rig snaps");
    let snap_m = snap.u_m;
    assert_eq!(
        snap.what,
        Snapped::Phalanx {
            finger: 1,
            phalanx: 1
        },
        "what snapped first"
    );
    assert!(
        (snap_m - static_end_m).abs() < 0.5e-3,
        "the rig snaps at {:.3} mm, the static curve ends at {:.3} mm",
        snap_m * 1e3,
        static_end_m * 1e3
    );
    // F_h is the curve's smooth maximum, not a value at its end: before the phalanx's swing
    // counted as a snap, the largest force lay at the end (7.85 mm, 3.22 N), where the swing
    // began.
    let u_static_peak_m = r.static_curve.u_peak_refined_m;
    assert!(
        (r.rig.u_peak_m - u_static_peak_m).abs() < 0.5e-3,
        "the rig's peak at {:.3} mm, the static one at {:.3} mm",
        r.rig.u_peak_m * 1e3,
        u_static_peak_m * 1e3
    );
    // The rig's load cell here is still a few per cent off the static curve (the solver's
    // iterations); the snap's impulse would be four times the static F_h.
    assert!(
        r.rig.f_h_n < 1.25 * static_f_h,
        "rig F_h {:.3} N against the static {:.3} N",
        r.rig.f_h_n,
        static_f_h
    );
}
