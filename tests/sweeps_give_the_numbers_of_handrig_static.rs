//! A sweep's row of a design has exactly the numbers `handrig static --json` prints for that
//! design's scenario; a failing design is a row with its reason; a fixed total keeps its sum.

mod common;

use common::{crate_file, fresh_dir, handrig, handrig_ok, read_parquet, Cell};
use std::path::Path;

/// The JSON number after the `nth` occurrence of `"key":` in `json`, parsed exactly from its text.
fn json_number(json: &str, key: &str, nth: usize) -> Option<f64> {
    let pat = format!("\"{key}\":");
    let at = json.match_indices(&pat).nth(nth)?.0 + pat.len();
    let tok: String = json[at..]
        .chars()
        .take_while(|c| !matches!(c, ',' | '}' | ']'))
        .collect();
    tok.trim().parse().ok()
}

fn write_sweep(dir: &Path, body: &str) -> String {
    let text = format!(
        "base = {:?}\n{body}",
        crate_file("scenarios/two_phalanx.toml")
    );
    let p = dir.join("sweep.toml");
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

#[test]
fn each_row_equals_handrig_static_of_its_design_bit_for_bit() {
    let dir = fresh_dir("sweep-static");
    let sweep = write_sweep(
        &dir,
        "directions_deg = [60.0, 90.0]\n\
         [[vary]]\nkey = \"hand.pulley_radii_mm[1]\"\nvalues = [4.0, 5.0]\n\
         [[vary]]\nkey = \"hand.joint_stiffness_nmm_per_rad[0]\"\nvalues = [0.0, 40.0]\n",
    );
    let out = dir.join("out");
    let (ok, _, err) = handrig_ok(&["sweep", &sweep, "--out", out.to_str().unwrap()]);
    assert!(ok, "{err}");
    let (cols, rows, meta) = read_parquet(&out.join("part-1-of-1.parquet"));
    assert_eq!(
        cols,
        [
            "design_id",
            "hand.pulley_radii_mm[1]",
            "hand.joint_stiffness_nmm_per_rad[0]",
            "r_min_mm",
            "r_max_mm",
            "q_grasp",
            "f_h_refined_n_w60",
            "f_h_refined_n_w90",
            "q_hold",
            "status",
            "error"
        ]
    );
    assert_eq!(rows.len(), 4);
    assert_eq!(
        meta["handrig.sweep_toml"],
        std::fs::read_to_string(&sweep).unwrap()
    );
    assert_eq!(meta["handrig.version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(meta["handrig.sweep_sha256"].len(), 64);
    for (id, row) in rows.iter().enumerate() {
        assert_eq!(row[0], Cell::Id(id as u64));
        assert_eq!(
            row[9],
            Cell::Text(Some("ok".into())),
            "design {id}: {row:?}"
        );
        let (ok, scenario, err) = handrig_ok(&["sweep", &sweep, "--show-design", &id.to_string()]);
        assert!(ok, "{err}");
        let file = dir.join(format!("design-{id}.toml"));
        std::fs::write(&file, scenario).unwrap();
        assert_row_is_static(&file, "60,90", &row[3..9], id);
    }
    // The springs change F_h: the designs differ.
    assert_ne!(rows[0][7], rows[1][7]);
}

#[test]
fn a_failing_design_is_a_row_with_its_reason() {
    let dir = fresh_dir("sweep-failing");
    let sweep = write_sweep(
        &dir,
        "directions_deg = [90.0]\n\
         [[vary]]\nkey = \"object.radius_mm\"\nvalues = [65.0, 110.0]\n\
         [[vary]]\nkey = \"hand.thickness_mm\"\nvalues = [8.5, -1.0]\n",
    );
    let out = dir.join("out");
    let (code, json, err) = handrig(&["sweep", &sweep, "--out", out.to_str().unwrap(), "--json"]);
    assert_eq!(code, 0, "{err}");
    assert!(json.contains("\"invalid_design\":2"), "{json}");
    let (_, rows, _) = read_parquet(&out.join("part-1-of-1.parquet"));
    let text = |c: &Cell| match c {
        Cell::Text(t) => t.clone().unwrap_or_default(),
        _ => panic!("a string cell"),
    };
    let status: Vec<String> = rows.iter().map(|r| text(&r[8])).collect();
    assert_eq!(
        status,
        [
            "ok",
            "invalid_design",
            "reference_not_grasped",
            "invalid_design"
        ]
    );
    let error = text(&rows[1][9]);
    assert!(
        error.contains("two_phalanx.toml (design 1 of")
            && error.contains(":7:16: `hand.thickness_mm` = -1.0: must be greater than zero"),
        "{error}"
    );
    assert_eq!(
        text(&rows[2][9]),
        "the reference object: no grasp equilibrium"
    );
    // The paper's hand grasps 12-85 mm but not the 110 mm object: its ability to grasp is the
    // hand's (design 0's, the same hand, bit for bit), and the hold columns are empty.
    assert_eq!(rows[2][3..6], rows[0][3..6]);
    assert!((rows[2][5].f64().unwrap() - 0.6035).abs() < 1e-3);
    assert_eq!(rows[2][6], Cell::Bits(None));
    assert!(rows[1][3..8].iter().all(|c| *c == Cell::Bits(None)));
}

#[test]
fn a_fixed_total_keeps_its_sum_while_the_split_varies() {
    let dir = fresh_dir("sweep-total");
    let sweep = write_sweep(
        &dir,
        "directions_deg = [90.0]\n\
         [[fixed_total]]\nkeys = [\"hand.phalanx_lengths_mm[0]\", \"hand.phalanx_lengths_mm[1]\"]\n\
         total = 160.0\nfraction = \"l1_over_L\"\n\
         [[vary]]\nkey = \"l1_over_L\"\nvalues = [0.3, 0.45, 0.6]\n",
    );
    let out = dir.join("out");
    let (ok, _, err) = handrig_ok(&["sweep", &sweep, "--out", out.to_str().unwrap(), "--csv"]);
    assert!(ok, "{err}");
    let (cols, rows, _) = read_parquet(&out.join("part-1-of-1.parquet"));
    assert_eq!(
        cols[1..4],
        [
            "l1_over_L",
            "hand.phalanx_lengths_mm[0]",
            "hand.phalanx_lengths_mm[1]"
        ]
    );
    for (id, row) in rows.iter().enumerate() {
        let (f, l1, l2) = (
            row[1].f64().unwrap(),
            row[2].f64().unwrap(),
            row[3].f64().unwrap(),
        );
        assert_eq!(l1, f * 160.0);
        assert!((l1 + l2 - 160.0).abs() <= 1e-12 * 160.0, "{l1} + {l2}");
        let (_, scenario, _) = handrig(&["sweep", &sweep, "--show-design", &id.to_string()]);
        assert!(
            scenario.contains(&format!("phalanx_lengths_mm = [{l1:?}, {l2:?}]")),
            "{scenario}"
        );
    }
    let csv = std::fs::read_to_string(out.join("part-1-of-1.csv")).unwrap();
    assert_eq!(csv.lines().count(), 4, "{csv}");
    assert!(
        csv.starts_with("design_id,l1_over_L,hand.phalanx_lengths_mm[0]"),
        "{csv}"
    );
}

#[test]
fn the_shipped_ratio_split_sweep_holds_the_paper_hand_as_design_39() {
    use handrig::statics::{analyse, StaticRequest};
    use handrig::sweep::{Input, Status, Sweep, DESIGN_LIMIT};
    let file = crate_file("sweeps/two_phalanx_ratio_split.toml");
    let sweep = Sweep::from_file(Path::new(&file), DESIGN_LIMIT).expect("a valid sweep");
    assert_eq!(sweep.design_count(), 81);
    assert_eq!(sweep.inputs(39), [0.5, 5.0, 80.0, 80.0].map(Input::Number));
    let row = sweep.evaluate(39);
    assert_eq!(row.status, Status::Ok);
    let m = row.metrics.expect("numbers");
    let paper = analyse(
        &handrig::Scenario::builtin_default(),
        &StaticRequest {
            weakest: false,
            ..Default::default()
        },
    );
    assert_eq!(m.q_grasp.to_bits(), paper.radii.q_grasp.to_bits());
    let hold = paper.hold.expect("the paper hand holds");
    assert_eq!(
        m.q_hold.map(f64::to_bits),
        Some(hold.q_hold_refined.to_bits())
    );
    let f_h: Vec<f64> = hold.curves.iter().map(|c| c.f_h_refined_n).collect();
    assert_eq!(m.f_h_refined_n, f_h);
}

#[test]
fn the_shipped_three_phalanx_sweep_holds_the_eq20_ratios_as_design_53() {
    use handrig::sweep::{Input, Sweep, DESIGN_LIMIT};
    let file = crate_file("sweeps/three_phalanx_ratios.toml");
    let sweep = Sweep::from_file(Path::new(&file), DESIGN_LIMIT).expect("a valid sweep");
    assert_eq!(sweep.design_count(), 100);
    // Eq. 20 with three equal phalanges: R_2 = 2/3, R_3 = 1/3 of r_1 = 10 mm, as the base has them.
    let base = sweep.base_inputs();
    assert_eq!(
        base,
        [Some(20.0 / 3.0), Some(10.0 / 3.0)].map(|x| x.map(Input::Number))
    );
    let design = sweep.inputs(53);
    for (d, b) in design.iter().zip(&base) {
        let (d, b) = (
            d.as_f64().unwrap(),
            b.as_ref().and_then(Input::as_f64).unwrap(),
        );
        assert!((d - b).abs() < 1e-12, "{design:?} against {base:?}");
    }
}

#[test]
fn with_weakest_each_row_has_the_weakest_direction_of_handrig_static() {
    let dir = fresh_dir("sweep-weakest");
    let sweep = write_sweep(
        &dir,
        "weakest = true\n[[vary]]\nkey = \"hand.pulley_radii_mm[1]\"\nvalues = [4.0, 5.0]\n",
    );
    let out = dir.join("out");
    let (ok, _, err) = handrig_ok(&["sweep", &sweep, "--out", out.to_str().unwrap()]);
    assert!(ok, "{err}");
    let (cols, rows, _) = read_parquet(&out.join("part-1-of-1.parquet"));
    let at = |name: &str| cols.iter().position(|c| c == name).unwrap();
    let (w, f, q) = (
        at("w_weakest_deg"),
        at("f_h_weakest_n"),
        at("q_hold_weakest"),
    );
    assert_eq!(at("q_hold") + 1, w);
    for (id, row) in rows.iter().enumerate() {
        let (ok, scenario, err) = handrig_ok(&["sweep", &sweep, "--show-design", &id.to_string()]);
        assert!(ok, "{err}");
        let file = dir.join(format!("design-{id}.toml"));
        std::fs::write(&file, scenario).unwrap();
        let (ok, json, err) = handrig_ok(&["static", file.to_str().unwrap(), "--json"]);
        assert!(ok, "{err}");
        let v: serde_json::Value = serde_json::from_str(&json).unwrap();
        let weakest = &v["hold"]["weakest"];
        for (col, key) in [(w, "angle_deg"), (f, "f_h_refined_n"), (q, "q_hold")] {
            assert_eq!(
                row[col].f64().map(f64::to_bits),
                weakest[key].as_f64().map(f64::to_bits),
                "design {id}, {key}: {row:?} vs {weakest}"
            );
        }
        // The weakest direction is no stronger than any of the sweep's three.
        let q_hold = row[at("q_hold")].f64().unwrap();
        assert!(row[q].f64().unwrap() <= q_hold + 1e-12);
    }
}

#[test]
fn varying_the_actuation_and_the_corner_gives_the_numbers_of_handrig_static() {
    let dir = fresh_dir("sweep-actuation");
    let base = crate_file("scenarios/two_phalanx_elastic_cable.toml");
    let sweep = dir.join("sweep.toml");
    std::fs::write(
        &sweep,
        format!(
            "base = {base:?}\ndirections_deg = [30.0, 90.0]\n\
             [[vary]]\nkey = \"hand.actuation\"\nvalues = [\"constant_tension\", \"elastic_cable\", \"locked\"]\n\
             [[vary]]\nkey = \"hand.fingertip_corner\"\nvalues = [false, true]\n\
             [[vary]]\nkey = \"object.radius_mm\"\nvalues = [40.0]\n"
        ),
    )
    .unwrap();
    let out = dir.join("out");
    let (ok, _, err) = handrig_ok(&[
        "sweep",
        sweep.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--csv",
    ]);
    assert!(ok, "{err}");
    let (cols, rows, _) = read_parquet(&out.join("part-1-of-1.parquet"));
    assert_eq!(
        cols[1..4],
        [
            "hand.actuation",
            "hand.fingertip_corner",
            "object.radius_mm"
        ]
    );
    assert_eq!(rows.len(), 6);
    // Each design's scenario written by hand from the base file: the keys set by text, the
    // stiffness removed where the cable is not elastic.
    let text = std::fs::read_to_string(&base).unwrap();
    let mut q_hold = Vec::new();
    for (id, row) in rows.iter().enumerate() {
        let (actuation, corner) = (
            ["constant_tension", "elastic_cable", "locked"][id / 2],
            id % 2 == 1,
        );
        assert_eq!(row[1], Cell::Text(Some(actuation.into())), "design {id}");
        assert_eq!(row[2], Cell::Bool(Some(corner)), "design {id}");
        assert_eq!(
            row[10],
            Cell::Text(Some("ok".into())),
            "design {id}: {row:?}"
        );
        let mut scenario = text
            .replace(
                "actuation = \"elastic_cable\"",
                &format!("actuation = {actuation:?}\nfingertip_corner = {corner}"),
            )
            .replace("radius_mm = 65.0", "radius_mm = 40.0");
        if actuation != "elastic_cable" {
            let line = scenario
                .lines()
                .find(|l| l.starts_with("cable_stiffness_n_per_mm"))
                .unwrap()
                .to_string();
            scenario = scenario.replace(&format!("{line}\n"), "");
        }
        let file = dir.join(format!("by-hand-{id}.toml"));
        std::fs::write(&file, scenario).unwrap();
        assert_row_is_static(&file, "30,90", &row[4..10], id);
        q_hold.push(row[9].f64().unwrap());
    }
    // The corner changes Q_grasp (it lowers r_min for the 40 mm object); the actuation changes
    // Q_hold: the held cable holds harder than the constant tension.
    assert_ne!(rows[0][6], rows[1][6]);
    assert!(q_hold[2] > q_hold[0] && q_hold[4] > q_hold[0], "{q_hold:?}");
    let csv = std::fs::read_to_string(out.join("part-1-of-1.csv")).unwrap();
    assert!(
        csv.lines()
            .nth(4)
            .unwrap()
            .starts_with("3,elastic_cable,true,40.0,"),
        "{csv}"
    );
}

/// The row's r_min, r_max, Q_grasp, F_h at the two `directions` and Q_hold are `handrig static
/// --json`'s for the scenario `file`, bit for bit.
fn assert_row_is_static(file: &std::path::Path, directions: &str, row: &[Cell], id: usize) {
    let (ok, json, err) = handrig_ok(&[
        "static",
        file.to_str().unwrap(),
        "--json",
        "--directions",
        directions,
        "--no-weakest",
    ]);
    assert!(ok, "design {id}: {err}");
    let expect = [
        json_number(&json, "r_min_mm", 0),
        json_number(&json, "r_max_mm", 0),
        json_number(&json, "q_grasp", 0),
        json_number(&json, "f_h_refined_n", 0),
        json_number(&json, "f_h_refined_n", 1),
        json_number(&json, "q_hold_refined", 0),
    ];
    let got: Vec<Option<f64>> = row.iter().map(Cell::f64).collect();
    for (g, e) in got.iter().zip(expect) {
        assert_eq!(
            g.map(f64::to_bits),
            e.map(f64::to_bits),
            "design {id}: {got:?} vs {json}"
        );
    }
}
