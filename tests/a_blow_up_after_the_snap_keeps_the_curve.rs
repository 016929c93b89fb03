//! A pull whose object has snapped out of its quasi-static equilibrium ends where the
//! simulation then blows up, as `RigEnd::BlowUpAfterSnap`, with its curve and F_h (taken before
//! the snap) kept: the measurement was over. Random hand 68 of the campaign seeded 42 at 30°
//! snaps at about 8.5 mm, and its freed object then sinks more than 2 mm into a phalanx.

use handrig::rig::{run_pull, NoSink, PullSetup, RigEnd};
use handrig::Scenario;

const HAND: &str = "name = \"random-42-68\"\n[hand]\nhalf_palm_width_mm = 25.4\n\
    thickness_mm = 8.9\ncable_tension_n = 49.6\nphalanx_lengths_mm = [67.4, 53.8]\n\
    pulley_radii_mm = [10.0, 5.4]\n[object]\nradius_mm = 47.0\n[pull]\n\
    directions_deg = [30.0]\nspeed_mm_per_s = 1.76\n";

#[test]
fn the_curve_up_to_a_blow_up_after_the_snap_is_kept() {
    let s = Scenario::from_str_named(HAND, "random-42-68.toml").unwrap();
    let setup = PullSetup::new(
        &s.name,
        &s.hand,
        s.object_radius_m,
        &s.pull,
        30f64.to_radians(),
    );
    let run = run_pull(&setup, &s.rig, &mut NoSink).expect("the pull ends, not an error");
    assert_eq!(run.end, RigEnd::BlowUpAfterSnap);
    let snap = run.snap.expect("the object snapped").u_m;
    assert!(run.u_peak_m <= snap, "{} > {}", run.u_peak_m, snap);
    let last = run.samples.last().unwrap().u_m;
    assert!(last > snap && last < s.pull.max_travel_m, "{last}");
    assert!(run.f_h_n > 0.0 && run.f_h_n.is_finite());
}
