use handrig::rig::*;
use handrig::scenario::Scenario;
use handrig::statics::Vec2;
fn main() {
    let f = std::env::args().nth(1).unwrap();
    let s = Scenario::from_file(std::path::Path::new(&f)).unwrap();
    let mut spec = RigSpec::default();
    if std::env::var("FL").is_ok() {
        spec.contact_model = ContactModel::Frictionless;
    }
    let n = s.hand.phalanges();
    let start = Vec2::new(0.0, s.object_radius_m + s.hand.thickness_m + 6.5e-3);
    let model = handrig::statics::StaticModel::new(&s.hand, s.object_radius_m);
    let st = model
        .solve(start, None, handrig::statics::Policy::MostClosed)
        .unwrap();
    println!(
        "static pose {:?} {}",
        &st.right.theta[..n],
        st.contacts_label()
    );
    let pose = [st.left.theta[..n].to_vec(), st.right.theta[..n].to_vec()];
    let mut rig = RigWorld::new(&s.hand, s.object_radius_m, &spec, start, Some(&pose));
    rig.set_object_damping(20.0);
    rig.set_phalanx_damping(
        std::env::var("PD")
            .map(|v| v.parse().unwrap())
            .unwrap_or(5.0),
    );
    for k in 0..500 {
        rig.apply_cable();
        rig.step();
        if k % 10 == 0 && k < 100 || k % 50 == 0 {
            let (c, _) = rig.contacts();
            let p = rig.object_position();
            println!(
                "t={:.3} obj=({:.3},{:.3}) v={:.2e} angR {:?} F {:?} pen {:.2}",
                k as f64 * spec.time_step_s,
                p.x * 1e3,
                p.y * 1e3,
                rig.object_speed(),
                rig.angles(1)
                    .iter()
                    .map(|a| (a.to_degrees() * 10.0).round() / 10.0)
                    .collect::<Vec<_>>(),
                c[1].iter()
                    .map(|x| (x.force_n * 1000.0).round() / 1000.0)
                    .collect::<Vec<_>>(),
                c.iter()
                    .flatten()
                    .map(|x| x.penetration_m)
                    .fold(0.0, f64::max)
                    * 1e3
            );
        }
    }
}
