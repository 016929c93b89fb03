use handrig::rig::*;
use handrig::scenario::Scenario;
use handrig::statics::Vec2;
fn main() {
    let s = Scenario::from_file(std::path::Path::new("scenarios/two_phalanx.toml")).unwrap();
    let mut spec = RigSpec::default();
    if let Ok(v) = std::env::var("MU") {
        spec.disc_friction = v.parse().unwrap();
    }
    if let Ok(v) = std::env::var("SUB") {
        spec.substeps = v.parse().unwrap();
    }
    if let Ok(v) = std::env::var("DT") {
        spec.time_step_s = v.parse::<f64>().unwrap() * 1e-3;
    }
    if let Ok(v) = std::env::var("HZ") {
        spec.contact_frequency_hz = v.parse().unwrap();
    }
    let mut rig = RigWorld::new(&s.hand, s.object_radius_m, &spec, Vec2::new(0.0, 0.080));
    if let Ok(v) = std::env::var("WS") {
        rig.world.integration_parameters.warmstart_coefficient = v.parse().unwrap();
    }
    if let Ok(v) = std::env::var("FBP") {
        rig.world.integration_parameters.friction_in_bias_pass = v == "1";
    }
    if let Ok(v) = std::env::var("PGS") {
        rig.world.integration_parameters.num_internal_pgs_iterations = v.parse().unwrap();
    }
    rig.set_object_damping(20.0);
    rig.set_phalanx_damping(5.0);
    if let Ok(v) = std::env::var("DD") {
        rig.set_disc_damping(v.parse().unwrap());
    }
    for k in 0..1000 {
        rig.apply_cable();
        rig.step();
        if k % 50 == 0 {
            let (c, _) = rig.contacts();
            let p = rig.object_position();
            println!(
                "t={:.2} obj=({:.4},{:.4}) v={:.2e} angR {:?} F {:?}",
                k as f64 * spec.time_step_s,
                p.x * 1e3,
                p.y * 1e3,
                rig.object_speed(),
                rig.angles(1)
                    .iter()
                    .map(|a| (a.to_degrees() * 100.0).round() / 100.0)
                    .collect::<Vec<_>>(),
                c[1].iter()
                    .map(|x| (x.force_n * 1000.0).round() / 1000.0)
                    .collect::<Vec<_>>()
            );
        }
    }
}
