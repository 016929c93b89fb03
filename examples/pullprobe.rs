use handrig::rig::*;
use handrig::scenario::Scenario;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let f = args
        .get(1)
        .cloned()
        .unwrap_or("scenarios/two_phalanx.toml".into());
    let w: f64 = args.get(2).map(|s| s.parse().unwrap()).unwrap_or(90.0);
    let model = args.get(3).cloned().unwrap_or("frictionless".into());
    let s = Scenario::from_file(std::path::Path::new(&f)).unwrap();
    let mut spec = RigSpec::default();
    if model == "frictionless" {
        spec.contact_model = ContactModel::Frictionless;
    }
    if let Some(dt) = args.get(4) {
        spec.time_step_s = dt.parse::<f64>().unwrap() * 1e-3;
    }
    if let Some(ss) = args.get(5) {
        spec.substeps = ss.parse().unwrap();
    }
    if let Some(ss) = args.get(6) {
        spec.pgs_iterations = Some(ss.parse().unwrap());
    }
    let setup = PullSetup {
        scenario: &s.name,
        hand: &s.hand,
        radius_m: s.object_radius_m,
        speed_m_per_s: s.pull.speed_m_per_s,
        max_travel_m: s.pull.max_travel_m,
        angle_rad: w.to_radians(),
    };
    let r = run_pull(&setup, &spec, &mut NoSink).unwrap();
    println!("eq ({:.4},{:.4}) {} grasp {:.2}s; F_h {:.4} at {:.3} mm; end {:?} u_rel {:?}; steps {} sim {:.1} wall {:.3}", r.equilibrium.x*1e3, r.equilibrium.y*1e3, r.grasp_contacts, r.grasp_time_s, r.f_h_n, r.u_peak_m*1e3, r.end, r.u_release_m.map(|u|u*1e3), r.steps, r.sim_s, r.wall_s);
    for e in &r.events {
        println!(
            "  ev u={:.3} F={:.4} {} -> {} {:?}",
            e.u_m * 1e3,
            e.force_n,
            e.before,
            e.after,
            e.changes
        );
    }
    for smp in r.samples.iter().step_by(570) {
        println!(
            "  u={:.2} F={:.4} Fv={:.4} v={:.3} {}",
            smp.u_m * 1e3,
            smp.force_u_n,
            smp.force_v_n,
            smp.v_m * 1e3,
            smp.contacts_label()
        );
    }
}
