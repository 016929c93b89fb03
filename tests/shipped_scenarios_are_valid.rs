//! Every scenario shipped in `scenarios/` is valid, says what it is in a comment at the top, and
//! has a stable grasp of its object; the built-in default is the two-phalanx file. Every sweep
//! shipped in `sweeps/` is valid, says what it is, and each of its designs is a valid scenario.

use handrig::model::{Scenario, DEFAULT_SCENARIO};
use handrig::statics::grasp::find_grasp;
use handrig::statics::StaticModel;

#[test]
fn every_shipped_scenario_is_valid_and_graspable() {
    let mut n = 0;
    for path in commented_toml_files("scenarios") {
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

#[test]
fn every_shipped_sweep_is_valid_and_each_design_is_a_valid_scenario() {
    use handrig::sweep::{Sweep, DESIGN_LIMIT};
    let mut names = Vec::new();
    for path in commented_toml_files("sweeps") {
        let sweep = Sweep::from_file(&path, DESIGN_LIMIT).unwrap_or_else(|e| panic!("{e}"));
        let count = u64::try_from(sweep.design_count()).unwrap();
        assert!(count > 1, "{}: one design", path.display());
        for id in 0..count {
            sweep
                .scenario(id)
                .unwrap_or_else(|e| panic!("{}: design {id}: {e}", path.display()));
        }
        names.push(path.file_name().unwrap().to_string_lossy().into_owned());
    }
    names.sort();
    assert_eq!(
        names,
        [
            "three_phalanx_ratios.toml",
            "two_phalanx_actuation.toml",
            "two_phalanx_ratio_split.toml"
        ]
    );
}

#[test]
fn the_shipped_actuation_sweep_holds_the_paper_hand_and_its_base() {
    use handrig::sweep::{evaluate_scenario, Input, Sweep, DESIGN_LIMIT};
    let sweep = Sweep::from_file(
        std::path::Path::new("sweeps/two_phalanx_actuation.toml"),
        DESIGN_LIMIT,
    )
    .unwrap();
    assert_eq!(sweep.design_count(), 60);
    let text = |t: &str| Input::Text(t.into());
    // Design 7: the paper's hand, as the built-in default scenario.
    assert_eq!(
        sweep.inputs(7),
        [
            text("constant_tension"),
            Input::Bool(false),
            Input::Number(65.0),
            Input::Number(5.0)
        ]
    );
    let paper = Scenario::builtin_default();
    let dirs = &sweep.directions_deg;
    let row = sweep.evaluate(7).metrics.unwrap();
    assert_eq!(row, evaluate_scenario(&paper, dirs, false));
    // Design 27: the base scenario itself.
    assert_eq!(sweep.inputs(27)[0], text("elastic_cable"));
    assert_eq!(
        sweep.base_inputs(),
        sweep.inputs(27).into_iter().map(Some).collect::<Vec<_>>()
    );
    let row = sweep.evaluate(27).metrics.unwrap();
    assert_eq!(row, evaluate_scenario(&sweep.base, dirs, false));
}

/// The TOML files in `dir`, each checked to say what it is in a comment at the top.
fn commented_toml_files(dir: &str) -> Vec<std::path::PathBuf> {
    let mut files = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap() {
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
        files.push(path);
    }
    files
}
