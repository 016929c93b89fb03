//! The static model on hands nobody has seen: random hands of two to five phalanges
//! (`handrig::campaign`), each checked against the independent brute-force reference without
//! stops. `HANDRIG_CAMPAIGN_HANDS` (default 24) and `HANDRIG_CAMPAIGN_SEED` choose the hands; the
//! figures and the worst cases are printed (`cargo test --release --test
//! random_hands_agree_with_the_reference -- --nocapture`).

use handrig::campaign::run_campaign;

fn env_u64(key: &str, default: u64) -> u64 {
    std::env::var(key)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

#[test]
fn random_hands_agree_with_the_reference() {
    let seed = env_u64("HANDRIG_CAMPAIGN_SEED", 20261222);
    let count = env_u64("HANDRIG_CAMPAIGN_HANDS", 24);
    let report = run_campaign(seed, count);
    let summary = report.summary();
    println!("{summary}");
    let (probes, bad) = report.existence();
    assert!(probes > 0 && bad == 0, "grasp existence:\n{summary}");
    let (edges, not_exact) = report.edges();
    assert!(edges > 0 && not_exact == 0, "r_min, r_max:\n{summary}");
    let (stops, kept) = report.default_stops();
    assert_eq!(kept, stops, "default stops:\n{summary}");
    let (curves, good) = report.f_h();
    assert!(
        curves > 0 && good as f64 >= 0.97 * curves as f64,
        "F_h within 0.5 %:\n{summary}"
    );
}
