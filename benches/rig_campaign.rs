//! The rig on random hands: pulls hands of the seeded generator (`HANDRIG_CAMPAIGN_SEED`,
//! default 42; `HANDRIG_CAMPAIGN_HANDS`, default 100) at 30°, 60° and 90° with the default
//! settings and prints the campaign's figures: completed pulls, agreements with the static
//! model, failures by kind and the worst cases, each with its hand's name
//! (`handrig::campaign::random_hand(seed, index).scenario_toml(false)` is its scenario; with
//! `HANDRIG_CAMPAIGN_SCENARIOS=<dir>` each pulled hand's scenario file is written there).
//! `HANDRIG_CAMPAIGN_CSV=<file>` writes every pull as a row of a CSV file.
//! The rig is compared with the static model of its own finger (square tip corner, finite
//! phalanges); `HANDRIG_CAMPAIGN_FINGER=paper` compares it with the paper's finger.

use handrig::campaign::{run_rig_campaign, StaticFinger};
use std::time::Instant;

fn env_u64(key: &str, default: u64) -> u64 {
    std::env::var(key)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

fn main() {
    let seed = env_u64("HANDRIG_CAMPAIGN_SEED", 42);
    let count = env_u64("HANDRIG_CAMPAIGN_HANDS", 100);
    let wall = Instant::now();
    let finger = match std::env::var("HANDRIG_CAMPAIGN_FINGER").as_deref() {
        Ok("paper") => StaticFinger::Paper,
        _ => StaticFinger::Rig,
    };
    let report = run_rig_campaign(seed, count, finger);
    print!("{}", report.summary());
    if let Ok(file) = std::env::var("HANDRIG_CAMPAIGN_CSV") {
        std::fs::write(&file, report.csv()).expect("the CSV file");
    }
    if let Ok(dir) = std::env::var("HANDRIG_CAMPAIGN_SCENARIOS") {
        std::fs::create_dir_all(&dir).expect("the scenario folder");
        for h in report.hands.iter().filter(|h| h.skipped.is_none()) {
            let toml = handrig::campaign::random_hand(seed, h.index).scenario_toml(false);
            std::fs::write(format!("{dir}/{}.toml", h.name), toml).expect("a scenario file");
        }
    }
    let mut walls: Vec<f64> = report.pulls().map(|(_, d)| d.wall_s).collect();
    walls.sort_by(f64::total_cmp);
    let median = walls.get(walls.len() / 2).copied().unwrap_or(0.0);
    println!(
        "seed {seed}, {count} hands: {:.0} s wall on {} threads; median pull {median:.2} s",
        wall.elapsed().as_secs_f64(),
        rayon::current_num_threads()
    );
}
