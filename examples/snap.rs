use handrig::rig::pull::PullSetup;
use handrig::rig::*;
use handrig::scenario::Scenario;
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let s = Scenario::from_file(std::path::Path::new(&a[1])).unwrap();
    let w: f64 = a[2].parse().unwrap();
    let mut spec = RigSpec::default();
    if a[3] == "fl" {
        spec.contact_model = ContactModel::Frictionless;
    }
    let lo: f64 = a[4].parse().unwrap();
    let hi: f64 = a[5].parse().unwrap();
    let setup = PullSetup {
        scenario: &s.name,
        hand: &s.hand,
        radius_m: s.object_radius_m,
        speed_m_per_s: s.pull.speed_m_per_s,
        max_travel_m: s.pull.max_travel_m,
        angle_rad: w.to_radians(),
    };
    let r = run_pull(&setup, &spec, &mut NoSink).unwrap();
    let mut prev: Option<&RigSample> = None;
    let mut k = 0;
    let mut maxr: f64 = 0.0;
    let mut maxu = 0.0;
    for smp in &r.samples {
        if let Some(p) = prev {
            let rate = (smp.v_m - p.v_m) / (smp.u_m - p.u_m);
            if smp.u_m * 1e3 < lo && rate.abs() > maxr {
                maxr = rate.abs();
                maxu = smp.u_m * 1e3;
            }
            if smp.u_m * 1e3 > lo && smp.u_m * 1e3 < hi && k % 5 == 0 {
                println!(
                    "u={:.3} F={:.4} v={:.3} dv/du={:.2} {}",
                    smp.u_m * 1e3,
                    smp.force_u_n,
                    smp.v_m * 1e3,
                    rate,
                    smp.contacts_label()
                );
            }
            k += 1;
        }
        prev = Some(smp);
    }
    println!("max |dv/du| before {lo}: {maxr:.2} at {maxu:.2}");
}
