//! Closed-form checks of the rig's Coulomb friction, independent of the static model: one
//! phalanx held on its joint stop, the object pressed onto it with a known normal force N.
//!
//! - **Drag**: the carriage drags the object along the phalanx at a constant speed; while it
//!   slides, the load cell reads the kinetic friction μN.
//! - **Stick**: a tangential force below μN pushes the object along the phalanx; it must not
//!   move. Regularised friction creeps at such a load (other engines: 50-2300 µm/s), so the drift
//!   is measured over a long hold.
//! - **Slip**: a tangential force above μN moves it.
//!
//! The finger is the right one of a hand of one phalanx along the palm line (θ = 0), alone in the
//! world (the rig's one-finger set-up, without its carriage until a drag attaches one), held by a
//! [`Fixture`]: clamped, or resting on its joint's lower stop, against which the normal force and
//! the friction both turn it (the cable's small tension cannot lift it).

use super::build::RigWorld;
use super::RigError;
use crate::math::Vec2;
use crate::model::{ContactModel, Hand, RigSetup, RigSpec};

/// How the phalanx is held still.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fixture {
    /// The phalanx is a fixed body, as in a vice.
    Clamp,
    /// The phalanx rests on its joint's lower stop (rapier's joint limit), loaded onto it.
    Stop,
}

/// The set-up of a friction check (SI units).
#[derive(Clone, Debug, PartialEq)]
pub struct FrictionSetup {
    /// μ of the phalanx on the object.
    pub friction_coefficient: f64,
    /// The normal force pressing the object onto the phalanx (N).
    pub normal_force_n: f64,
    /// The object's radius (m).
    pub radius_m: f64,
    /// The phalanx's length (m).
    pub phalanx_length_m: f64,
    /// Time the pressed object settles before anything is measured (s).
    pub settle_s: f64,
    /// How the phalanx is held.
    pub fixture: Fixture,
    /// The rig's settings (the contact model is set to Coulomb with μ).
    pub rig: RigSpec,
}

impl Default for FrictionSetup {
    /// μ = 0.3, N = 10 N, a 20 mm object on a clamped 80 mm phalanx of the paper's thickness,
    /// 0.5 s of settling, the rig's default settings.
    fn default() -> Self {
        FrictionSetup {
            friction_coefficient: 0.3,
            normal_force_n: 10.0,
            radius_m: 20e-3,
            phalanx_length_m: 80e-3,
            settle_s: 0.5,
            fixture: Fixture::Clamp,
            rig: RigSpec::default(),
        }
    }
}

/// A drag along the phalanx at constant speed.
#[derive(Clone, Debug, PartialEq)]
pub struct DragRun {
    /// The load cell along the drag, averaged over the sliding part (N).
    pub load_cell_mean_n: f64,
    /// Its smallest and largest step reading over that part (N).
    pub load_cell_range_n: [f64; 2],
    /// The phalanx's normal force on the object, averaged over that part (N).
    pub contact_normal_mean_n: f64,
    /// How far the object slid along the phalanx over that part (m).
    pub slid_m: f64,
}

/// A hold under a constant tangential force.
#[derive(Clone, Debug, PartialEq)]
pub struct HoldRun {
    /// The tangential force along the phalanx (N).
    pub tangential_force_n: f64,
    /// How long it was measured (s).
    pub duration_s: f64,
    /// The object's displacement along the phalanx, in the phalanx's frame, over it (m).
    pub displacement_m: f64,
}

impl HoldRun {
    /// The mean drift speed along the phalanx (m/s).
    pub fn drift_m_per_s(&self) -> f64 {
        self.displacement_m / self.duration_s
    }
}

/// The pressed object on its phalanx, settled.
struct Bench {
    rig: RigWorld,
    dt: f64,
    t: f64,
    normal_force_n: f64,
}

impl Bench {
    fn new(setup: &FrictionSetup) -> Result<Bench, RigError> {
        let mut spec = setup.rig.clone();
        spec.contact_model = ContactModel::Coulomb;
        spec.friction_coefficient = setup.friction_coefficient;
        // One finger only: a left finger beside it would flex under its own cable, fold over
        // the palm and, at ~7 s, land on this phalanx and kick the object.
        spec.setup = RigSetup::OneFinger;
        let (b, t, l) = (30e-3, 8.5e-3, setup.phalanx_length_m);
        // 0.1 N of cable: 1 mN·m of closing torque, far below what holds the joint on its stop.
        let hand = Hand::new(b, t, 0.1, vec![l], vec![10e-3]);
        let start = Vec2::new(b + l / 2.0, t + setup.radius_m);
        let mut rig = RigWorld::new(&hand, setup.radius_m, &spec, start, None);
        rig.set_phalanx_damping(spec.phalanx_damping_per_s);
        if setup.fixture == Fixture::Clamp {
            rig.clamp_finger(1);
        }
        let mut bench = Bench {
            rig,
            dt: spec.time_step(),
            t: 0.0,
            normal_force_n: setup.normal_force_n,
        };
        bench.push(0.0);
        bench.run_for(setup.settle_s)?;
        Ok(bench)
    }

    /// Press with N and push along +x with `tangential_n` from now on.
    fn push(&mut self, tangential_n: f64) {
        self.rig
            .set_object_force(Vec2::new(tangential_n, -self.normal_force_n));
    }

    fn step(&mut self) -> Result<(), RigError> {
        self.rig.apply_joint_torques();
        self.rig.step();
        self.t += self.dt;
        match self.rig.non_finite() {
            None => Ok(()),
            Some(what) => Err(RigError::non_finite("friction check", self.t, 0.0, &what)),
        }
    }

    fn run_for(&mut self, duration_s: f64) -> Result<(), RigError> {
        for _ in 0..(duration_s / self.dt).round() as u64 {
            self.step()?;
        }
        Ok(())
    }

    /// The object centre along the phalanx, in the phalanx's frame (m).
    fn along_phalanx_m(&self) -> f64 {
        let p = self.rig.phalanx_poses(1)[0];
        let (s, c) = p.angle_rad.sin_cos();
        (self.rig.object_position() - p.position).dot(&Vec2::new(c, s))
    }

    /// The phalanx's force on the object along its normal (N).
    fn contact_normal_n(&self) -> f64 {
        let p = self.rig.phalanx_poses(1)[0];
        let (s, c) = p.angle_rad.sin_cos();
        self.rig.contacts().0[1][0].force.dot(&Vec2::new(-s, c))
    }
}

/// Drag the pressed object along the phalanx (+x, away from the palm) at `speed_m_per_s` for
/// `travel_m`; the load cell is averaged over the part after `skip_m` (the start-up).
pub fn drag(
    setup: &FrictionSetup,
    speed_m_per_s: f64,
    travel_m: f64,
    skip_m: f64,
) -> Result<DragRun, RigError> {
    let mut bench = Bench::new(setup)?;
    bench.rig.attach_carriage(0.0);
    let p0 = bench.rig.object_position();
    let steps = (travel_m / speed_m_per_s / bench.dt).ceil() as u64;
    let (mut sum_f, mut sum_n, mut count) = (0.0, 0.0, 0u64);
    let mut range = [f64::INFINITY, f64::NEG_INFINITY];
    let mut x0 = None;
    for k in 1..=steps {
        let u = speed_m_per_s * k as f64 * bench.dt;
        bench.rig.move_carriage(p0 + Vec2::new(u, 0.0));
        bench.step()?;
        if u < skip_m {
            continue;
        }
        x0.get_or_insert(bench.along_phalanx_m());
        let f = bench.rig.load_cell().x;
        sum_f += f;
        sum_n += bench.contact_normal_n();
        range = [range[0].min(f), range[1].max(f)];
        count += 1;
    }
    let n = count.max(1) as f64;
    Ok(DragRun {
        load_cell_mean_n: sum_f / n,
        load_cell_range_n: range,
        contact_normal_mean_n: sum_n / n,
        slid_m: bench.along_phalanx_m() - x0.unwrap_or(0.0),
    })
}

/// Hold the pressed object under a tangential force `tangential_n` along the phalanx: after
/// `transient_s`, the displacement over `duration_s` is measured.
pub fn hold(
    setup: &FrictionSetup,
    tangential_n: f64,
    transient_s: f64,
    duration_s: f64,
) -> Result<HoldRun, RigError> {
    let mut bench = Bench::new(setup)?;
    bench.push(tangential_n);
    bench.run_for(transient_s)?;
    let x0 = bench.along_phalanx_m();
    bench.run_for(duration_s)?;
    Ok(HoldRun {
        tangential_force_n: tangential_n,
        duration_s,
        displacement_m: bench.along_phalanx_m() - x0,
    })
}
