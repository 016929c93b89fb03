//! The paper's one-finger set-up (section 5.2): the rig of one finger, the object on the
//! carriage and the load cell's spring, reads the finger's share of the grasp, half the static
//! hold force at 90°, under the curve gate; its load cell reads k · deflection (checked against a
//! known force, without the static model); a one-finger scenario off 90° or with a non-positive
//! load-cell stiffness is a located error; repeats are deterministic for a seed and differ
//! across seeds; the two-finger path is the other tests' (unchanged golden numbers).

mod common;

use handrig::model::{ContactModel, RigSetup, Side};
use handrig::pulltest::{PullRequest, PullResult, PullTest};
use handrig::rig::RigWorld;
use handrig::statics::{find_grasp, hold_curve, HoldOptions};
use handrig::{PullError, RigSpec, Scenario, StaticModel, Vec2};
use std::path::Path;

const SCENARIO: &str = "scenarios/two_phalanx_one_finger.toml";

fn scenario() -> Scenario {
    Scenario::from_file(Path::new(SCENARIO)).unwrap()
}

fn no_recordings() -> PullRequest {
    PullRequest {
        out_dir: None,
        ..PullRequest::default()
    }
}

/// The one-finger pull at 90°, its static reference checked to be half the two-finger static
/// curve's F_h.
fn pull_at_90_against_half_the_static_curve(s: &Scenario, req: &PullRequest) -> PullResult {
    let test = PullTest::new(s, req).unwrap();
    let r = test.direction(90.0).unwrap();
    let model = StaticModel::new(&s.hand, s.object_radius_m);
    let grasp = find_grasp(&model).unwrap();
    let opts = HoldOptions {
        sample_step_m: 2.5e-4,
        max_travel_m: s.pull.max_travel_m,
        ..HoldOptions::default()
    };
    let full = hold_curve(&model, &grasp, std::f64::consts::FRAC_PI_2, &opts);
    assert!((r.static_curve.f_h_refined_n - 0.5 * full.f_h_refined_n).abs() < 1e-12);
    r
}

/// The rig passes the whole gate against the static share with the default tolerances, F_h
/// within 0.5 %, held on the symmetry line: no sideways motion at all, and no left finger.
fn assert_passes_on_the_symmetry_line(r: &PullResult) {
    assert!(r.comparison.pass, "{}", r.comparison.to_table());
    let dev = r.rig.f_h_n / r.static_curve.f_h_refined_n - 1.0;
    assert!(
        dev.abs() < 0.005,
        "F_h {} vs {}",
        r.rig.f_h_n,
        r.static_curve.f_h_refined_n
    );
    assert!(r.rig.samples.iter().all(|q| q.v_m.abs() < 1e-6));
    assert!(r.rig.samples.iter().all(|q| q.angles_rad[0].is_empty()));
    assert!(r.equilibrium_deviation_m < 0.1e-3);
}

#[test]
fn the_one_finger_curve_passes_the_gate_against_half_the_static_force() {
    let s = scenario();
    assert_eq!(s.rig.setup, RigSetup::OneFinger);
    let req = no_recordings();
    let r = pull_at_90_against_half_the_static_curve(&s, &req);
    // The reference, half the two-finger static curve, is the right finger's own resultant along
    // the pull, point by point.
    for p in &r.static_curve.points {
        let own = p.state.right.force_on_object().y;
        assert!(
            (p.force_n + own).abs() < 1e-9 && p.palm_reaction_n == 0.0,
            "u = {} mm: half F {} vs the right finger's own {}",
            p.u_m * 1e3,
            p.force_n,
            -own
        );
        assert_eq!(p.contacts().finger(Side::Left).count(), 0);
    }
    assert_passes_on_the_symmetry_line(&r);
}

#[test]
fn the_frictionless_disc_settles_on_the_carriage_and_reads_half_the_static_force() {
    // Held by the carriage's joint, the frictionless disc stands still in the grasp while
    // rapier reports a residual velocity above the settle bound; the settle criterion measures
    // its motion from its position, so the grasp settles and the pull reads the finger's share.
    let s = scenario();
    let req = PullRequest {
        contact_model: Some(ContactModel::Frictionless),
        ..no_recordings()
    };
    let r = pull_at_90_against_half_the_static_curve(&s, &req);
    // The same gate and F_h bound as the rolling discs'.
    assert_passes_on_the_symmetry_line(&r);
    // Settled no later than the rolling discs' (the grasp stage's minimum time plus the hold),
    // not at the grasp stage's time limit.
    assert!(
        r.rig.grasp_time_s < s.rig.grasp_min_time_s + s.rig.carriage_hold_s + 0.05,
        "grasp time {} s",
        r.rig.grasp_time_s
    );
}

#[test]
fn the_load_cell_reads_k_times_its_deflection() {
    let s = scenario();
    for k_n_per_mm in [5.0, 20.0, 80.0] {
        let spec = RigSpec {
            load_cell_stiffness_n_per_m: k_n_per_mm * 1e3,
            ..s.rig.clone()
        };
        // The object far above the straight fingers, touching nothing.
        let mut rig = RigWorld::new(&s.hand, s.object_radius_m, &spec, Vec2::new(0.0, 0.3), None);
        rig.attach_load_cell(
            std::f64::consts::FRAC_PI_2,
            spec.load_cell_stiffness_n_per_m,
        );
        rig.set_object_damping(20.0);
        // 1.5 N pushing the object back along −e_u, 0.5 N sideways.
        rig.set_object_force(Vec2::new(0.5, -1.5));
        for _ in 0..2000 {
            rig.step();
        }
        let d = rig.load_cell_deflection_m().unwrap();
        let f = rig.load_cell();
        // Closed form: the spring holds 1.5 N, so it is deflected by 1.5 N / k.
        assert!(
            (d - 1.5 / (k_n_per_mm * 1e3)).abs() < 1e-3 * d,
            "k = {k_n_per_mm} N/mm: deflection {d} m"
        );
        assert!((f.y - 1.5).abs() < 2e-3, "k = {k_n_per_mm}: reads {f:?}");
        assert!((f.x + 0.5).abs() < 2e-3, "k = {k_n_per_mm}: sideways {f:?}");
        assert!((f.y - k_n_per_mm * 1e3 * d).abs() < 1e-9);
        let obj = rig.object_position();
        assert!(obj.x.abs() < 1e-6, "held rigidly across W: x = {}", obj.x);
    }
}

fn problems(text: &str) -> Vec<handrig::model::Problem> {
    match Scenario::from_str_named(text, "bad.toml") {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.problems().to_vec(),
    }
}

#[test]
fn a_one_finger_direction_off_90_degrees_or_a_bad_stiffness_is_a_located_error() {
    let good = std::fs::read_to_string(SCENARIO).unwrap();
    let off = good.replace("directions_deg = [90.0]", "directions_deg = [90.0, 60.0]");
    let p = problems(&off);
    assert_eq!(p.len(), 1, "{p:?}");
    assert_eq!(p[0].key, "pull.directions_deg[1]");
    assert_eq!(p[0].value, "60.0");
    assert!(p[0].rule.contains("90"), "{}", p[0].rule);
    let line = good
        .lines()
        .position(|l| l.starts_with("directions_deg"))
        .unwrap()
        + 1;
    assert_eq!(p[0].line, line);
    for bad in ["0.0", "-3.0"] {
        let t = good.replace(
            "load_cell_stiffness_n_per_mm = 20.0",
            &format!("load_cell_stiffness_n_per_mm = {bad}"),
        );
        let p = problems(&t);
        assert_eq!(p.len(), 1, "{p:?}");
        assert_eq!(p[0].key, "rig.load_cell_stiffness_n_per_mm");
        assert_eq!(p[0].value, bad);
        assert!(p[0].rule.contains("greater than zero"));
    }
    let two = good.replace("setup = \"one_finger\"", "setup = \"two_fingers\"");
    let p = problems(&two);
    assert_eq!(p[0].key, "rig.load_cell_stiffness_n_per_mm");
    assert!(p[0].rule.contains("only with"));
    let p = problems(&good.replace("\"one_finger\"", "\"three_fingers\""));
    assert_eq!(p[0].key, "rig.setup");
    // A direction from the command line is checked too, and repeats need the one finger.
    let s = scenario();
    let req = no_recordings();
    let test = PullTest::new(&s, &req).unwrap();
    assert!(matches!(
        test.direction(60.0),
        Err(PullError::OneFingerDirection { angle_deg, .. }) if angle_deg == 60.0
    ));
    let two_fingers = Scenario::builtin_default();
    let test = PullTest::new(&two_fingers, &req).unwrap();
    assert!(matches!(
        test.repeats(90.0, 1, 1),
        Err(PullError::RepeatsNeedOneFinger { .. })
    ));
}

#[test]
fn repeats_are_the_same_for_a_seed_and_differ_across_seeds() {
    let s = scenario();
    let req = no_recordings();
    let test = PullTest::new(&s, &req).unwrap();
    let a = test.repeats(90.0, 2, 7).unwrap();
    let b = test.repeats(90.0, 2, 7).unwrap();
    let c = test.repeats(90.0, 2, 8).unwrap();
    let forces = |r: &handrig::pulltest::Repeats| -> Vec<Vec<f64>> {
        r.runs
            .iter()
            .map(|x| x.result.rig.samples.iter().map(|q| q.force_u_n).collect())
            .collect()
    };
    assert_eq!(forces(&a), forces(&b), "same seed, same samples");
    assert_eq!(a.f_h, b.f_h);
    assert_ne!(forces(&a), forces(&c), "another seed, other samples");
    assert_ne!(a.runs[0].perturbation, c.runs[0].perturbation);
    let nominal = test.direction(90.0).unwrap();
    let f_static = nominal.static_curve.f_h_refined_n;
    for r in a.runs.iter().chain(&c.runs) {
        let p = &r.perturbation;
        assert!(p.start_offset_m.abs() <= 0.6e-3 && (p.tension_factor - 1.0).abs() <= 0.03);
        // Noisy, but read over 1 mm the peak is the finger's share within tension and noise.
        assert!(
            (r.f_h_n / f_static - 1.0).abs() < 0.08,
            "{} vs {f_static}",
            r.f_h_n
        );
        // The raw peak is biased up by the noise's extremes.
        assert!(r.f_h_raw_n > r.f_h_n);
        // The noise is there, of the stated size: sample-to-sample differences of σ √2 (away
        // from the grasp and the release, where the force itself changes fast).
        let f: Vec<f64> = r
            .result
            .rig
            .samples
            .iter()
            .filter(|q| q.u_m > 5e-3 && q.u_m < 90e-3)
            .map(|q| q.force_u_n)
            .collect();
        let d: Vec<f64> = f.windows(2).map(|w| w[1] - w[0]).collect();
        let sd = (d.iter().map(|x| x * x).sum::<f64>() / d.len() as f64).sqrt() / 2f64.sqrt();
        assert!((sd - 0.1).abs() < 0.01, "noise sd {sd}");
    }
}

#[test]
fn pull_prints_the_repeats_and_records_each_one() {
    let dir = common::fresh_dir("onefinger");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_handrig"))
        .args([
            "pull",
            SCENARIO,
            "--repeats",
            "2",
            "--seed",
            "3",
            "--json",
            "--no-rerun",
        ])
        .arg("--out")
        .arg(&dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let reps = &v["repeats"];
    assert_eq!(reps["runs"].as_array().unwrap().len(), 2);
    for k in ["mean", "std", "min", "max"] {
        assert!(reps["f_h_n"][k].as_f64().unwrap().is_finite(), "{k}");
    }
    for k in 1..=2 {
        let rec = dir.join(format!("two_phalanx_one_finger-w90-rep{k}.mcap"));
        assert!(rec.is_file(), "{}", rec.display());
    }
    assert!(dir.join("two_phalanx_one_finger-w90.mcap").is_file());
    let _ = std::fs::remove_dir_all(&dir);
}
