//! The EURON holding test (the paper's section 3 reads Q_hold through d'Alembert): the hand
//! holds the object and is accelerated away from it, along −W, with an acceleration that ramps
//! up from zero at a set jerk until the object is lost. The stages: **grasp** (the pull's own
//! `Run::start` and `Run::grasp` of [`super::pull`], with a kinematic palm that does not move
//! yet), **hold** (the object free, undamped but for the rolling discs' spin, for
//! [`RigSpec::carriage_hold_s`], as before a pull), **ramp** (the palm follows x(t) = J t³ / 6 along −e_u, so a(t) = J t, until the loss).
//!
//! The palm is a position-based kinematic body driven to the integrated ramp every step; the
//! fingers are jointed to it and driven by their cables as in the pull ([`super::Drive`]), so
//! their own inertia loads their joints as the palm accelerates. There is no carriage: the
//! object is held by the fingers (and the palm) only.
//!
//! The object is **lost** when it has moved more than the loss distance from where it was held,
//! relative to the palm, or when no phalanx and not the palm touches it (with the pull's contact
//! hysteresis); the acceleration then is a_loss. Each sample's `u_m` and `v_m` are the object's
//! displacement relative to the palm along e_u and e_v, and `force_u_n` the fingers' pull-back
//! force on it along −e_u, −m (Δv · e_u) / Δt over the sample (quasi-statically m a).
//!
//! The palm travels far (J t³ / 6: hundreds of metres at a slow ramp), beyond what f32
//! coordinates resolve well; every body is shifted back near the origin now and then (a Galilean
//! shift, [`RigWorld::shift_all`]), and the samples carry the true positions in f64.

use super::build::RigWorld;
use super::daq::{Daq, DaqMean};
use super::pull::{max_penetration, Attached, PullLog, PullSetup, Run, Start};
use super::{RigError, RigSample, SampleSink};
use crate::math::Vec2;
use crate::model::{ContactEvent, Contacts, RigSpec};
use std::time::Instant;

/// The shift of the floating origin happens when the palm is this far from it (m): f32 keeps
/// 0.06 µm there.
const RECENTRE_M: f64 = 0.5;

/// The rolling discs' spin damping in the hold and the ramp (1/s). Undamped, the discs' spin
/// is a degree of freedom that their friction couples to the fingers: the held object rattles
/// (its pull-back force swings by more than m a) and is shaken over the hold curve's peak early,
/// the more the slower the ramp (m a_loss / F_h 0.96 at 60° and J = 0.03 m/s³). The palm does
/// not turn, so this damps the discs' spin relative to the hand, which is zero when held: the
/// static hold is unchanged, and at 10 1/s the slow-ramp loss is d'Alembert's within 1 % (the guide,
/// "The EURON holding test"). The pull leaves the discs undamped.
pub const DISC_SPIN_DAMPING_PER_S: f64 = 10.0;

/// What the acceleration test needs besides the grasp's setup.
#[derive(Clone)]
pub struct AccelerateSetup<'a> {
    /// The grasp's setup (scenario name, hand, radius, W, stop flag, progress); its speed and
    /// travel are not used.
    pub grasp: PullSetup<'a>,
    /// J, the rate at which the palm's acceleration grows (m/s³).
    pub jerk_m_per_s3: f64,
    /// The object is lost when it is this far from where it was held, relative to the palm (m).
    pub loss_distance_m: f64,
    /// The ramp ends here without a loss (m/s²); `None`: F_a / m, the cable's tension over the
    /// object's mass.
    pub max_acceleration_m_per_s2: Option<f64>,
    /// The object's mass (kg); `None` keeps what the rig builds from its density and depth.
    pub object_mass_kg: Option<f64>,
    /// The phalanges' material density (kg/m³); `None` keeps the rig's.
    pub phalanx_density_kg_per_m3: Option<f64>,
}

/// Why the ramp ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum AccelerateEnd {
    /// The object moved more than the loss distance relative to the palm.
    LossDistance,
    /// No contact was left.
    ContactsLost,
    /// The largest acceleration was reached with the object still held.
    MaxAcceleration,
}

impl std::fmt::Display for AccelerateEnd {
    /// The serde name: `loss_distance`, `contacts_lost`, `max_acceleration`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        crate::model::write_serde_name(self, f)
    }
}

/// The palm at one sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PalmState {
    /// Time since the ramp started (s).
    pub t_s: f64,
    /// The palm's origin (m, world).
    pub position: Vec2,
    /// Its speed along −e_u (m/s).
    pub speed_m_per_s: f64,
    /// Its acceleration along −e_u, J t (m/s²).
    pub acceleration_m_per_s2: f64,
}

/// A finished acceleration test in one direction.
#[derive(Clone, Debug)]
pub struct AccelerateRun {
    /// W (rad).
    pub angle_rad: f64,
    /// Where the object settled in the grasp, in the hand's frame (m).
    pub equilibrium: Vec2,
    /// The touching phalanges there.
    pub grasp_contacts: Contacts,
    /// Simulated time of the grasp and hold stages (s).
    pub grasp_time_s: f64,
    /// The object's mass as simulated (kg).
    pub object_mass_kg: f64,
    /// One finger's phalanges' mass as simulated (kg).
    pub finger_mass_kg: f64,
    /// J (m/s³).
    pub jerk_m_per_s3: f64,
    /// The acceleration at which the ramp would have stopped without a loss (m/s²).
    pub max_acceleration_m_per_s2: f64,
    /// Why the ramp ended.
    pub end: AccelerateEnd,
    /// The palm's acceleration when the object was lost (m/s²); `None` when it was not.
    pub a_loss_m_per_s2: Option<f64>,
    /// Time from the ramp's start to the loss (s).
    pub t_loss_s: Option<f64>,
    /// The samples, as in a pull (see the module's documentation for u, v and the force).
    pub samples: Vec<RigSample>,
    /// The palm at each sample.
    pub palm: Vec<PalmState>,
    /// The contact changes.
    pub events: Vec<ContactEvent>,
    /// Steps of the whole run.
    pub steps: u64,
    /// Simulated seconds of the whole run.
    pub sim_s: f64,
    /// Wall-clock seconds of the whole run.
    pub wall_s: f64,
}

/// Run the acceleration test: grasp → hold → ramp. Samples go to `sink` as they are taken.
pub fn run_accelerate(
    setup: &AccelerateSetup,
    spec: &RigSpec,
    sink: &mut dyn SampleSink,
) -> Result<AccelerateRun, RigError> {
    let wall = Instant::now();
    let mut run = Run::start(&setup.grasp, spec, Start::AboveThePalm { closed: true })?;
    run.rig.make_palm_kinematic();
    if let Some(m) = setup.object_mass_kg {
        run.rig.set_object_mass_kg(m);
    }
    run.grasp()?;
    // After the grasp: the grasp stage's settling is tuned to the rig's own phalanges (very
    // light ones chatter on the object and never settle).
    if let Some(rho) = setup.phalanx_density_kg_per_m3 {
        run.rig.set_phalanx_areal_density(rho * spec.depth_m);
    }
    let attached = hold(&mut run);
    let mut ramp = Ramp::new(setup, &run, attached);
    let end = ramp.run(&mut run, sink)?;
    Ok(ramp.finish(&run, end, wall.elapsed().as_secs_f64()))
}

/// The hold stage: the grasp's damping off, the rolling discs' spin damped
/// ([`DISC_SPIN_DAMPING_PER_S`]), the actuators held, steady for `carriage_hold_s`.
fn hold(run: &mut Run) -> Attached {
    let spec = run.spec;
    run.rig.hold_actuators();
    run.rig.set_object_damping(0.0);
    run.rig.set_phalanx_damping(spec.phalanx_damping_per_s);
    run.rig.set_disc_damping(DISC_SPIN_DAMPING_PER_S);
    let hold_steps = (spec.carriage_hold_s / run.dt).ceil() as u64;
    for _ in 0..hold_steps {
        run.step();
    }
    let (touch, grasp_contacts) = run.touch_now();
    let p0 = run.rig.object_position();
    Attached {
        p0,
        c0: p0,
        grasp_contacts,
        touch,
        grasp_time_s: run.t,
    }
}

/// The ramp stage's state.
struct Ramp<'a> {
    setup: &'a AccelerateSetup<'a>,
    log: PullLog,
    eu: Vec2,
    ev: Vec2,
    /// The object relative to the palm when the ramp starts (m).
    rel0: Vec2,
    /// The palm's origin when the ramp starts (m, world).
    palm0: Vec2,
    /// Where the rig's coordinates' origin is in the world (m).
    offset: Vec2,
    mass_kg: f64,
    finger_mass_kg: f64,
    /// The ramp stops here (m/s²).
    max_a: f64,
    palm: Vec<PalmState>,
    ramp_steps: u64,
    t_loss_s: Option<f64>,
    task: std::sync::Arc<dyn crate::progress::Task>,
    /// Progress shown, in cm/s².
    shown: u64,
}

impl<'a> Ramp<'a> {
    fn new(setup: &'a AccelerateSetup<'a>, run: &Run, a: Attached) -> Ramp<'a> {
        let w = setup.grasp.angle_rad;
        let palm0 = run.rig.palm_position();
        let rel0 = a.p0 - palm0;
        let mass_kg = run.rig.object_mass_kg();
        let max_a = setup
            .max_acceleration_m_per_s2
            .unwrap_or(setup.grasp.hand.cable_tension_n / mass_kg);
        let task = setup.grasp.progress.start(
            &format!("accelerate {:.0}°", w.to_degrees()),
            (max_a * 100.0).ceil() as u64,
        );
        Ramp {
            setup,
            log: PullLog::with_task(a, &setup.grasp, task.clone()),
            eu: Vec2::new(w.cos(), w.sin()),
            ev: Vec2::new(-w.sin(), w.cos()),
            rel0,
            palm0,
            offset: Vec2::zeros(),
            mass_kg,
            max_a,
            finger_mass_kg: run.rig.finger_mass_kg(1),
            palm: Vec::new(),
            ramp_steps: 0,
            t_loss_s: None,
            task,
            shown: 0,
        }
    }

    /// The palm's displacement along −e_u at ramp time `t` (m): J t³ / 6.
    fn travel(&self, t: f64) -> f64 {
        self.setup.jerk_m_per_s3 * t.powi(3) / 6.0
    }

    /// The object relative to the palm, from where it was held (m).
    fn displacement(&self, rig: &RigWorld) -> Vec2 {
        rig.object_position() - rig.palm_position() - self.rel0
    }

    /// Every step the palm moves to its ramp position and the fingers' force on the object is
    /// read into the DAQ; every DAQ period a sample is taken and the loss checked.
    fn run(&mut self, run: &mut Run, sink: &mut dyn SampleSink) -> Result<AccelerateEnd, RigError> {
        let dt = run.dt;
        let period = 1.0 / run.spec.sample_rate_hz;
        let mut next_sample = period;
        let mut daq = Daq::default();
        loop {
            self.ramp_steps += 1;
            let tp = self.ramp_steps as f64 * dt;
            let target = self.palm0 - self.eu * self.travel(tp) - self.offset;
            run.rig.move_palm(target);
            let v_before = run.rig.object_velocity();
            run.step();
            let d = self.displacement(&run.rig);
            let dv = run.rig.object_velocity() - v_before;
            daq.add(DaqMean {
                t_s: tp,
                u_m: d.dot(&self.eu),
                v_m: d.dot(&self.ev),
                force_u_n: -self.mass_kg * dv.dot(&self.eu) / dt,
                force_v_n: -self.mass_kg * dv.dot(&self.ev) / dt,
            });
            let lost = d.norm() > self.setup.loss_distance_m;
            if lost && self.t_loss_s.is_none() {
                self.t_loss_s = Some(tp);
            }
            if tp + 1e-12 < next_sample && !lost {
                continue;
            }
            next_sample += period;
            let Some(mean) = daq.take() else { continue };
            if let Some(end) = self.sample(run, mean, tp, sink)? {
                self.task.finish();
                return Ok(end);
            }
            self.recentre(&mut run.rig);
        }
    }

    /// One DAQ sample: checks, the sample to `sink`, the end if this is it.
    fn sample(
        &mut self,
        run: &mut Run,
        mean: DaqMean,
        tp: f64,
        sink: &mut dyn SampleSink,
    ) -> Result<Option<AccelerateEnd>, RigError> {
        let t_run = self.log.a.grasp_time_s + mean.t_s;
        let u = mean.u_m;
        run.interrupted(t_run, u)?;
        let (contacts, palm_force) = run.rig.contacts();
        let j = self.setup.jerk_m_per_s3;
        let a = j * tp;
        let palm_v = -self.eu * (j * tp.powi(2) / 2.0);
        let speed = run.rig.max_speed_relative(palm_v);
        run.watch
            .check_speed(&run.rig, t_run, u, max_penetration(&contacts), speed)?;
        let mut s = self.log.sample(&run.rig, mean, contacts, palm_force.norm());
        shift_sample(&mut s, self.offset);
        self.palm.push(PalmState {
            t_s: tp,
            position: s.palm,
            speed_m_per_s: j * tp.powi(2) / 2.0,
            acceleration_m_per_s2: a,
        });
        sink.sample(&s)?;
        let touching = self.log.a.touch.any() || s.palm_force_n > 0.0;
        self.log.samples.push(s);
        let shown = (a * 100.0) as u64;
        if shown > self.shown {
            self.task.inc(shown - self.shown);
            self.shown = shown;
        }
        if self.t_loss_s.is_some() {
            return Ok(Some(AccelerateEnd::LossDistance));
        }
        if !touching {
            self.t_loss_s = Some(tp);
            return Ok(Some(AccelerateEnd::ContactsLost));
        }
        Ok((a >= self.max_a).then_some(AccelerateEnd::MaxAcceleration))
    }

    /// Shift the rig back to the origin when the palm has gone far from it.
    fn recentre(&mut self, rig: &mut RigWorld) {
        let p = rig.palm_position();
        if p.norm() > RECENTRE_M {
            rig.shift_all(-p);
            self.offset += p;
        }
    }

    fn finish(&mut self, run: &Run, end: AccelerateEnd, wall_s: f64) -> AccelerateRun {
        let j = self.setup.jerk_m_per_s3;
        let t_loss_s = self
            .t_loss_s
            .filter(|_| end != AccelerateEnd::MaxAcceleration);
        AccelerateRun {
            angle_rad: self.setup.grasp.angle_rad,
            equilibrium: self.log.a.p0 - self.palm0,
            grasp_contacts: self.log.a.grasp_contacts,
            grasp_time_s: self.log.a.grasp_time_s,
            object_mass_kg: self.mass_kg,
            finger_mass_kg: self.finger_mass_kg,
            jerk_m_per_s3: j,
            max_acceleration_m_per_s2: self.max_a,
            end,
            a_loss_m_per_s2: t_loss_s.map(|t| j * t),
            t_loss_s,
            samples: std::mem::take(&mut self.log.samples),
            palm: std::mem::take(&mut self.palm),
            events: std::mem::take(&mut self.log.events),
            steps: run.steps,
            sim_s: run.t,
            wall_s,
        }
    }
}

/// A sample's positions moved by `offset` (m): from the rig's shifted coordinates to the world.
fn shift_sample(s: &mut RigSample, offset: Vec2) {
    s.object += offset;
    s.carriage += offset;
    s.palm += offset;
    for p in s.phalanx_poses.iter_mut().flatten() {
        p.position += offset;
    }
    for c in s.contacts.iter_mut().flatten().filter(|c| c.force_n > 0.0) {
        c.point += offset;
    }
}
