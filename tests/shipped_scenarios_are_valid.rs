//! Every scenario shipped in `scenarios/` is valid, says what it is in a comment at the top, and
//! has a stable grasp of its object; the built-in default is the two-phalanx file.

use handrig::model::{Scenario, DEFAULT_SCENARIO};
use handrig::statics::grasp::find_grasp;
use handrig::statics::StaticModel;

#[test]
fn every_shipped_scenario_is_valid_and_graspable() {
    let mut n = 0;
    for entry in std::fs::read_dir("scenarios").unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("toml") {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(
            text.starts_with('#'),
            "{}: no comment at the top",
            path.display()
        );
        let s = Scenario::from_file(&path).unwrap_or_else(|e| panic!("{e}"));
        let model = StaticModel::new(&s.hand, s.object_radius_m);
        assert!(
            find_grasp(&model).is_ok(),
            "{}: no stable grasp",
            path.display()
        );
        n += 1;
    }
    assert!(n >= 2);
}

#[test]
fn the_built_in_default_is_the_two_phalanx_hand() {
    let s = Scenario::builtin_default();
    assert_eq!(s.name, "two_phalanx");
    assert_eq!(
        DEFAULT_SCENARIO,
        std::fs::read_to_string("scenarios/two_phalanx.toml").unwrap()
    );
    assert_eq!(s.hand.phalanges(), 2);
    assert!((s.hand.actuation_torque_nm() - 0.22).abs() < 1e-12);
}
