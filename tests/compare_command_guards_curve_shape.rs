//! `handrig compare A B` compares two force-displacement curves shape by shape and exits
//! non-zero when they differ beyond the tolerances: what a hand designer puts in their own CI.

mod common;

use common::handrig;
use std::path::PathBuf;

fn dir() -> PathBuf {
    common::own_dir("compare")
}

#[test]
fn a_recording_agrees_with_its_static_curve_and_a_changed_curve_fails() {
    let d = dir();
    let d_s = d.to_str().unwrap();
    let (code, out, err) = handrig(&[
        "pull",
        "--direction",
        "60",
        "--contact-model",
        "frictionless",
        "--out",
        d_s,
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let rec = v["runs"][0]["recording"].as_str().unwrap().to_string();
    let (code, out, _) = handrig(&["compare", &format!("{rec}#static"), &rec]);
    assert_eq!(code, 0, "{out}");
    assert!(out.contains("curves agree"), "{out}");
    assert!(out.contains("kink 1 L12/R12->L2/R12"), "{out}");

    // The static curve as CSV, and the same curve 2 % stronger: the peak check fails.
    let (code, _, err) = handrig(&["static", "--no-weakest", "--directions", "60", "--csv", d_s]);
    assert_eq!(code, 0, "{err}");
    let csv = d.join("two_phalanx-w60.csv");
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    let mut stronger = String::from(header);
    stronger.push('\n');
    for l in lines {
        let mut f: Vec<String> = l.split(',').map(String::from).collect();
        f[2] = format!("{}", f[2].parse::<f64>().unwrap() * 1.02);
        stronger.push_str(&f.join(","));
        stronger.push('\n');
    }
    let csv2 = d.join("stronger.csv");
    std::fs::write(&csv2, stronger).unwrap();
    let (code, out, _) = handrig(&["compare", csv.to_str().unwrap(), csv2.to_str().unwrap()]);
    assert_eq!(code, 1, "{out}");
    assert!(
        out.contains("FAIL") && out.contains("curves differ"),
        "{out}"
    );
    // ... unless the tolerance allows it.
    let (code, out, _) = handrig(&[
        "compare",
        csv.to_str().unwrap(),
        csv2.to_str().unwrap(),
        "--peak-rel",
        "0.03",
        "--rms-rel",
        "0.03",
    ]);
    assert_eq!(code, 0, "{out}");

    // A measured curve with only u and F: kinks come from slope jumps and are paired with the
    // reference's by position. The same curve stretched by 5 % along u (its end moves by 2.6 mm,
    // its kinks by up to 2 mm) must fail, on its kinks and its end.
    let plain = |stretch: f64| -> String {
        std::iter::once("u_mm,force_n".to_string())
            .chain(text.lines().skip(1).map(|l| {
                let f: Vec<&str> = l.split(',').collect();
                format!("{},{}", f[0].parse::<f64>().unwrap() * stretch, f[2])
            }))
            .collect::<Vec<_>>()
            .join("\n")
    };
    let csv3 = d.join("plain.csv");
    std::fs::write(&csv3, plain(1.0)).unwrap();
    let (code, out, _) = handrig(&["compare", csv.to_str().unwrap(), csv3.to_str().unwrap()]);
    assert_eq!(code, 0, "{out}");
    let csv4 = d.join("stretched.csv");
    std::fs::write(&csv4, plain(1.05)).unwrap();
    let (code, out, _) = handrig(&[
        "compare",
        csv3.to_str().unwrap(),
        csv4.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(code, 1, "{out}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let failed = common::failed_features(&v["checks"]);
    assert!(
        failed.iter().any(|f| f == "end") && failed.iter().any(|f| f == "kink"),
        "{failed:?}"
    );
}

#[test]
fn a_broken_curve_file_is_an_error_not_a_difference() {
    let d = dir();
    let bad = d.join("bad.csv");
    std::fs::write(&bad, "u_mm,force_n\n0,1\n1,abc\n").unwrap();
    let (code, _, err) = handrig(&["compare", bad.to_str().unwrap(), bad.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(
        err.contains("bad.csv") && err.contains("line 3") && err.contains("force_n"),
        "{err}"
    );
}
