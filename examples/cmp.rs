use handrig::rig::pull::PullSetup;
use handrig::rig::*;
use handrig::scenario::Scenario;
use handrig::statics::{grasp::find_grasp, StaticModel};
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let s = Scenario::from_file(std::path::Path::new(&a[1])).unwrap();
    let w: f64 = a[2].parse().unwrap();
    let mut spec = RigSpec::default();
    if a[3] == "fl" {
        spec.contact_model = ContactModel::Frictionless;
    }
    if let Some(x) = a.get(4) {
        spec.phalanx_damping_per_s = x.parse().unwrap();
    }
    if let Some(x) = a.get(5) {
        spec.time_step_s = x.parse::<f64>().unwrap() * 1e-3;
    }
    let model = StaticModel::new(&s.hand, s.object_radius_m);
    let g = find_grasp(&model).unwrap();
    let sc = handrig::pulltest::comparison_curve(&model, &g, &s, w.to_radians());
    let setup = PullSetup {
        scenario: &s.name,
        hand: &s.hand,
        radius_m: s.object_radius_m,
        speed_m_per_s: s.pull.speed_m_per_s,
        max_travel_m: s.pull.max_travel_m,
        angle_rad: w.to_radians(),
    };
    let r = run_pull(&setup, &spec, &mut NoSink).unwrap();
    let n = s.hand.phalanges();
    let mut next = 0.0;
    for smp in &r.samples {
        if smp.u_m * 1e3 >= next {
            next += 2.0;
            let u = smp.u_m;
            let sp = sc
                .points
                .iter()
                .min_by(|a, b| (a.u_m - u).abs().total_cmp(&(b.u_m - u).abs()))
                .unwrap();
            let d = |v: &[f64]| {
                v.iter()
                    .map(|x| format!("{:6.2}", x.to_degrees()))
                    .collect::<Vec<_>>()
                    .join(" ")
            };
            println!("u={:6.2} F rig {:7.4} st {:7.4} | v rig {:7.3} st {:7.3} | L rig {} st {} | R rig {} st {} | {} {}", u*1e3, smp.force_u_n, sp.force_n, smp.v_m*1e3, sp.v_m*1e3, d(&smp.angles_rad[0]), d(&sp.state.left.theta[..n]), d(&smp.angles_rad[1]), d(&sp.state.right.theta[..n]), smp.contacts_label(), sp.contacts_label());
        }
    }
}
