//! Records the exact rapier2d and Rerun SDK versions from Cargo.lock, for the recordings'
//! metadata and the viewer install hint: Cargo.toml's pins are the one place they are written.
fn locked_version(lock: &str, crate_name: &str) -> String {
    let mut lines = lock.lines();
    while let Some(l) = lines.next() {
        if l.trim() == format!("name = \"{crate_name}\"") {
            if let Some(v) = lines.next() {
                return v
                    .trim()
                    .trim_start_matches("version = ")
                    .trim_matches('"')
                    .to_string();
            }
        }
    }
    "unknown".to_string()
}

fn main() {
    println!("cargo:rerun-if-changed=Cargo.lock");
    let lock = std::fs::read_to_string("Cargo.lock").unwrap_or_default();
    println!(
        "cargo:rustc-env=HANDRIG_RAPIER_VERSION={}",
        locked_version(&lock, "rapier2d")
    );
    println!(
        "cargo:rustc-env=HANDRIG_RERUN_VERSION={}",
        locked_version(&lock, "re_sdk")
    );
}
