//! The pull-test sequence (section 5.2), as named stages: **grasp** (the fingers close on the
//! free object until it settles), **attach** (the carriage takes the object), **pull** (the
//! carriage moves along W at constant speed until every contact is lost, or the maximum travel,
//! while the load cell is sampled like the rig's 100 Hz DAQ), then **snap and peak** (where the
//! quasi-static part ends and the largest force before it).

use super::build::{BodyPose, PhalanxContact, RigWorld, MAX_RIG_PHALANGES};
use super::daq::{touching_contacts, Daq, DaqMean, Touch};
use super::repeat::{Draws, LoadCellNoise};
use super::RigError;
use crate::math::{peak, Vec2};
use crate::model::{ContactEvent, Contacts, Hand, PullSpec, RigSpec, Stops};
use crate::progress::{Progress, Silent, Task};
use crate::statics::{find_grasp, Policy, StaticModel};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;

/// One load-cell sample: the average over the simulation steps since the previous sample.
#[derive(Clone, Debug)]
pub struct RigSample {
    /// Simulation time since the pull started (s).
    pub t_s: f64,
    /// Carriage travel along e_u (m).
    pub u_m: f64,
    /// The object's free displacement along e_v (m).
    pub v_m: f64,
    /// Load cell: force the carriage applies to the object along e_u (the disturbing force F,
    /// positive when the fingers pull the object back) (N).
    pub force_u_n: f64,
    /// Load cell along e_v (N).
    pub force_v_n: f64,
    /// Object centre (m).
    pub object: Vec2,
    /// Carriage position (m).
    pub carriage: Vec2,
    /// θ_j of [left, right] finger, flexion positive (rad).
    pub angles_rad: [Vec<f64>; 2],
    /// Where the phalanx bodies of [left, right] finger are at the end of the sample, proximal
    /// first.
    pub phalanx_poses: [Vec<BodyPose>; 2],
    /// The cable tension of [left, right] finger in the sample's last step (N).
    pub cable_tension_n: [f64; 2],
    /// The return springs' torques of [left, right] finger in the sample's last step, per joint,
    /// flexion positive (N·m): −k_j (θ_j − θ_0,j) at the angles the step started from.
    pub spring_torques_nm: [Vec<f64>; 2],
    /// Contacts of [left, right] finger's phalanges at the end of the sample.
    pub contacts: [Vec<PhalanxContact>; 2],
    /// Which phalanges touch (with hysteresis).
    pub touching: [Vec<bool>; 2],
    /// Which joints rest on their stops (with hysteresis).
    pub stops: [Stops; 2],
    /// Which cables are slack.
    pub slack: [bool; 2],
    /// Palm force on the object (N).
    pub palm_force_n: f64,
    /// Where the palm's origin is (m): the world origin in a pull, moving in the acceleration
    /// test.
    pub palm: Vec2,
}

impl RigSample {
    /// The touching phalanges as the static model labels them, with the palm when it pushes on
    /// the object: e.g. "L12/R12".
    pub fn contacts(&self) -> Contacts {
        touching_contacts(&self.touching, self.palm_force_n > 0.0)
            .with_joints(self.stops, self.slack)
    }
}

impl RigRun {
    /// Where the quasi-static part of the pull ends: the snap, or the release, or the last
    /// sample (m).
    pub fn quasi_static_end_m(&self) -> f64 {
        self.snap
            .map(|s| s.u_m)
            .or(self.u_release_m)
            .unwrap_or_else(|| self.samples.last().map_or(0.0, |s| s.u_m))
    }

    /// Why the quasi-static part ended: "snap", or the pull's end ("released", "max_travel").
    pub fn end_reason(&self) -> String {
        if self.snap.is_some() {
            SNAP_REASON.to_string()
        } else {
            self.end.to_string()
        }
    }
}

/// The end reason of a rig curve cut at its snap.
pub const SNAP_REASON: &str = "snap";

/// Why the pull stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RigEnd {
    /// Every contact was lost: the object left the hand.
    Released,
    /// The maximum travel was reached with contact remaining.
    MaxTravel,
    /// The simulation blew up after the object had snapped out of its quasi-static equilibrium
    /// ([`RigRun::snap`]): the curve up to the blow-up is kept, F_h is taken before the snap.
    BlowUpAfterSnap,
}

impl std::fmt::Display for RigEnd {
    /// The serde name: `released`, `max_travel`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        crate::model::write_serde_name(self, f)
    }
}

/// A finished pull.
#[derive(Clone, Debug)]
pub struct RigRun {
    /// W (rad).
    pub angle_rad: f64,
    /// Where the object settled in the grasp (m).
    pub equilibrium: Vec2,
    /// The touching phalanges there.
    pub grasp_contacts: Contacts,
    /// Simulated time of the grasp phase (s).
    pub grasp_time_s: f64,
    /// s_0 = Σ r_j θ_j of [left, right] finger when an elastic or locked actuator was held, at
    /// the start of the attach stage (m); `None` for the constant tension.
    pub cable_held_m: Option<[f64; 2]>,
    /// The load cell's samples, in order.
    pub samples: Vec<RigSample>,
    /// The contact changes, in order (with their time).
    pub events: Vec<ContactEvent>,
    /// Why the pull stopped.
    pub end: RigEnd,
    /// Travel at which every contact was lost (m).
    pub u_release_m: Option<f64>,
    /// Where and what snapped out of its quasi-static path first (moved more than
    /// [`RigSpec::snap_dv_du`] times as fast as the carriage), if anything did before the
    /// release.
    pub snap: Option<Snap>,
    /// Largest load-cell force over the quasi-static part of the pull (up to the snap or the
    /// release) and where (N, m).
    pub f_h_n: f64,
    /// Where the rig's F_h is (m).
    pub u_peak_m: f64,
    /// Steps of the whole run (grasp and pull).
    pub steps: u64,
    /// Simulated seconds of the whole run.
    pub sim_s: f64,
    /// Wall-clock seconds of the whole run.
    pub wall_s: f64,
    /// The time step the run used (s).
    pub time_step_s: f64,
    /// The inner PGS iterations per substep the run used.
    pub pgs_iterations: usize,
    /// How many times the step was halved before the grasp settled ([`MAX_STEP_HALVINGS`]).
    pub step_halvings: usize,
}

/// Where samples go while the rig runs (a recording); an error stops the run.
pub trait SampleSink {
    /// Take one sample.
    fn sample(&mut self, s: &RigSample) -> std::io::Result<()>;
}

/// A sink that keeps nothing.
pub struct NoSink;

impl SampleSink for NoSink {
    fn sample(&mut self, _s: &RigSample) -> std::io::Result<()> {
        Ok(())
    }
}

/// What the pull needs to know of the scenario.
#[derive(Clone)]
pub struct PullSetup<'a> {
    /// The scenario's name, for errors.
    pub scenario: &'a str,
    /// The hand.
    pub hand: &'a Hand,
    /// r_obj (m).
    pub radius_m: f64,
    /// Carriage speed (m/s).
    pub speed_m_per_s: f64,
    /// Longest travel (m).
    pub max_travel_m: f64,
    /// W (rad).
    pub angle_rad: f64,
    /// Set from outside (a signal handler) to stop the run early.
    pub stop: Option<&'a AtomicBool>,
    /// Where the pull reports its travel.
    pub progress: &'a dyn Progress,
    /// One-finger set-up: where the carriage puts the object at the start, along e_u from the
    /// static model's grasp equilibrium (m); 0 by default (a repeat's start offset).
    pub start_offset_m: f64,
    /// Noise added to every load-cell sample along W (a repeat's sensor noise); none by default.
    pub load_cell_noise: Option<LoadCellNoise>,
}

impl<'a> PullSetup<'a> {
    /// The pull of `hand` holding an object of `radius_m` along W = `angle_rad`, with the
    /// scenario `name`'s `[pull]` settings; no stop flag and no progress display.
    pub fn new(
        name: &'a str,
        hand: &'a Hand,
        radius_m: f64,
        pull: &PullSpec,
        angle_rad: f64,
    ) -> PullSetup<'a> {
        PullSetup {
            scenario: name,
            hand,
            radius_m,
            speed_m_per_s: pull.speed_m_per_s,
            max_travel_m: pull.max_travel_m,
            angle_rad,
            stop: None,
            progress: &Silent,
            start_offset_m: 0.0,
            load_cell_noise: None,
        }
    }
}

/// Where a run starts the object and the fingers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Start {
    /// At the static model's grasp equilibrium, the fingers in its pose: a pull's retry at a
    /// halved step ([`MAX_STEP_HALVINGS`]). The grasp stage then only settles the rig's own
    /// equilibrium next to it instead of throwing the object into the grasp (a long finger closed
    /// on an object held above the palm wraps over it and strikes it down at metres per second).
    StaticGrasp,
    /// Held `start_gap_m` above the palm, the fingers closed on it in their static contact
    /// configuration there (`closed`) or straight and open: a pull's first try, the acceleration
    /// test, and the rig's own grasp of an object, which the static model need not have (the
    /// grasp range).
    AboveThePalm {
        /// The fingers closed on the object, not straight.
        closed: bool,
    },
}

/// The relative joint angles of [left, right] finger (rad).
type FingerPose = [Vec<f64>; 2];

/// Where the object starts (see [`Start`]); in the one-finger set-up always at the static grasp
/// equilibrium plus `start_offset_m` along e_u (the carriage puts it there).
/// With the static grasp's finger angles ([left, right]) when the object starts there.
fn start_position(
    setup: &PullSetup,
    spec: &RigSpec,
    start: Start,
) -> Result<(Vec2, Option<FingerPose>), RigError> {
    let hand = setup.hand;
    if !spec.one_finger() && start != Start::StaticGrasp {
        let above = setup.radius_m + hand.thickness_m + spec.start_gap_m;
        return Ok((Vec2::new(0.0, above), None));
    }
    let grasp = find_grasp(&StaticModel::new(hand, setup.radius_m)).map_err(|reason| {
        RigError::NoStartPosition {
            scenario: setup.scenario.to_string(),
            reason: reason.to_string(),
        }
    })?;
    let n = hand.phalanges();
    let (left, right) = (&grasp.state.left.theta, &grasp.state.right.theta);
    if !spec.one_finger() {
        let pose = [left[..n].to_vec(), right[..n].to_vec()];
        return Ok((grasp.state.position, Some(pose)));
    }
    let eu = Vec2::new(setup.angle_rad.cos(), setup.angle_rad.sin());
    Ok((grasp.state.position + eu * setup.start_offset_m, None))
}

/// Checks every step for a blow-up.
pub(super) struct Watch<'a> {
    scenario: &'a str,
    spec: &'a RigSpec,
}

impl Watch<'_> {
    fn check(&self, rig: &RigWorld, t: f64, u: f64, penetration: f64) -> Result<(), RigError> {
        self.check_speed(rig, t, u, penetration, rig.max_speed())
    }

    /// [`Watch::check`] with the runaway speed `v` (m/s) measured by the caller.
    pub(super) fn check_speed(
        &self,
        rig: &RigWorld,
        t: f64,
        u: f64,
        penetration: f64,
        v: f64,
    ) -> Result<(), RigError> {
        let blow = |quantity: &str, value: f64, limit: f64| RigError::BlowUp {
            scenario: self.scenario.to_string(),
            time_s: t,
            u_mm: u * 1e3,
            quantity: quantity.to_string(),
            value,
            limit,
        };
        if let Some(what) = rig.non_finite() {
            return Err(RigError::non_finite(self.scenario, t, u, &what));
        }
        if v > self.spec.max_speed_m_per_s {
            return Err(blow("speed (m/s)", v, self.spec.max_speed_m_per_s));
        }
        if penetration > self.spec.max_penetration_m {
            return Err(blow(
                "penetration of the object into a phalanx (m)",
                penetration,
                self.spec.max_penetration_m,
            ));
        }
        Ok(())
    }
}

pub(super) fn max_penetration(c: &[Vec<PhalanxContact>]) -> f64 {
    c.iter()
        .flatten()
        .fold(0.0f64, |m, p| m.max(p.penetration_m))
}

/// Run one pull test: grasp → attach → pull, then snap and peak. Samples go to `sink` as they
/// are taken, so a failure (a blow-up) leaves everything up to it in the sink.
pub fn run_pull(
    setup: &PullSetup,
    spec: &RigSpec,
    sink: &mut dyn SampleSink,
) -> Result<RigRun, RigError> {
    let wall = Instant::now();
    let ladder = step_ladder(spec);
    let (mut run, halvings) = settled_run(setup, &ladder)?;
    let attached = run.attach();
    let (end, mut log) = run.pull(attached, sink)?;
    Ok(RigRun {
        wall_s: wall.elapsed().as_secs_f64(),
        step_halvings: halvings,
        ..log.finish(&run, end)
    })
}

/// How many times a pull halves its time step when its grasp stage blows up or does not
/// settle, before it reports the failure.
pub const MAX_STEP_HALVINGS: usize = 3;

/// The settings a pull tries in turn: `spec` (from above the palm), then (from the static grasp,
/// [`Start::StaticGrasp`]) the time step halved up to
/// [`MAX_STEP_HALVINGS`] times, each with the substeps of `spec` and twice the inner solver
/// iterations of the one before (a smaller step alone leaves the closed chain of fingers, object
/// and palm unconverged: its contact forces flicker and the grasp jitters).
fn step_ladder(spec: &RigSpec) -> Vec<RigSpec> {
    (0..=MAX_STEP_HALVINGS)
        .map(|k| match k {
            0 => spec.clone(),
            k => RigSpec {
                time_step_s: Some(spec.time_step() / (1 << k) as f64),
                substeps: Some(spec.substeps()),
                pgs_iterations: Some((spec.pgs() << k).min(64)),
                ..spec.clone()
            },
        })
        .collect()
}

/// The first settings of `ladder` whose grasp stage settles, with the run and how many times the
/// step was halved; when none does, the failure at the scenario's own settings. Only a blow-up or an unsettled grasp is
/// tried again: nothing has been recorded yet (samples start with the pull stage).
fn settled_run<'a>(
    setup: &'a PullSetup<'a>,
    ladder: &'a [RigSpec],
) -> Result<(Run<'a>, usize), RigError> {
    let mut failure = None;
    for (k, spec) in ladder.iter().enumerate() {
        // The first try as the rig closes on a placed object; the next ones from the static
        // grasp, which the grasp stage then only settles.
        let start = match k {
            0 => Start::AboveThePalm { closed: true },
            _ => Start::StaticGrasp,
        };
        let mut run = Run::start(setup, spec, start)?;
        match run.grasp() {
            Ok(()) => return Ok((run, k)),
            Err(e @ (RigError::BlowUp { .. } | RigError::NotSettled { .. })) => {
                failure = failure.or(Some(e));
            }
            Err(e) => return Err(e),
        }
    }
    Err(failure.expect("the ladder has at least one rung"))
}

/// The grasp stage alone: the rig built as for a pull and closed on the free object until it
/// settled ([`RigError::NotSettled`] if it did not), the fingers starting from the static
/// model's pose around the object (`closed_start`, as the pull does) or straight and open.
/// Returns the world, for more tests on the grasp, and the simulated time (s).
pub fn settle_grasp(
    setup: &PullSetup,
    spec: &RigSpec,
    closed_start: bool,
) -> Result<(RigWorld, f64), RigError> {
    let mut run = Run::start(
        setup,
        spec,
        Start::AboveThePalm {
            closed: closed_start,
        },
    )?;
    run.grasp()?;
    Ok((run.rig, run.t))
}

/// The mutable state of one run: the world and the clock. Its grasp stage is shared with the
/// acceleration test ([`super::accelerate`]).
pub(super) struct Run<'a> {
    pub(super) setup: &'a PullSetup<'a>,
    pub(super) spec: &'a RigSpec,
    pub(super) watch: Watch<'a>,
    pub(super) rig: RigWorld,
    pub(super) dt: f64,
    /// Simulated time since the run started (s).
    pub(super) t: f64,
    pub(super) steps: u64,
    /// The load cell's sensor noise, when asked for.
    noise: Option<(f64, Draws)>,
}

/// What the pull stage starts from.
pub(super) struct Attached {
    /// The settled object centre (m).
    pub(super) p0: Vec2,
    /// Where the carriage's travel is counted from (m): p0 for two fingers, the carriage's
    /// position in the one-finger set-up (ahead of the object by the load cell's deflection).
    pub(super) c0: Vec2,
    /// The touching phalanges there.
    pub(super) touch: Touch,
    pub(super) grasp_contacts: Contacts,
    pub(super) grasp_time_s: f64,
}

impl<'a> Run<'a> {
    /// Build the rig with the object held just above the palm and the fingers closed on it
    /// (their static contact configuration there, `closed`), as when the cable is tensioned
    /// around a placed object; or straight and open. In the one-finger set-up the object is on
    /// the carriage from the start, at the static grasp equilibrium (plus the start offset),
    /// hanging on the load cell's spring.
    pub(super) fn start(
        setup: &'a PullSetup<'a>,
        spec: &'a RigSpec,
        start_at: Start,
    ) -> Result<Run<'a>, RigError> {
        let closed = start_at != Start::AboveThePalm { closed: false };
        let hand = setup.hand;
        let n = hand.phalanges();
        if n > MAX_RIG_PHALANGES {
            return Err(RigError::TooManyPhalanges {
                scenario: setup.scenario.to_string(),
                n,
                max: MAX_RIG_PHALANGES,
            });
        }
        let (start, grasp_pose) = start_position(setup, spec, start_at)?;
        let pose = grasp_pose.or_else(|| {
            closed
                .then(|| {
                    StaticModel::new(hand, setup.radius_m).solve(start, None, Policy::MostClosed)
                })
                .and_then(Result::ok)
                .map(|st| [st.left.theta[..n].to_vec(), st.right.theta[..n].to_vec()])
        });
        let mut rig = RigWorld::new(hand, setup.radius_m, spec, start, pose.as_ref());
        if spec.one_finger() {
            rig.attach_load_cell(setup.angle_rad, spec.load_cell_stiffness_n_per_m);
        }
        Ok(Run {
            setup,
            spec,
            watch: Watch {
                scenario: setup.scenario,
                spec,
            },
            rig,
            dt: spec.time_step(),
            t: 0.0,
            steps: 0,
            noise: setup
                .load_cell_noise
                .map(|n| (n.sd_n, Draws::new(n.seed, n.stream))),
        })
    }

    pub(super) fn step(&mut self) {
        self.rig.apply_joint_torques();
        self.rig.step();
        self.steps += 1;
        self.t += self.dt;
    }

    /// An error when the caller's stop flag is raised.
    pub(super) fn interrupted(&self, t: f64, u_m: f64) -> Result<(), RigError> {
        if self.setup.stop.is_some_and(|s| s.load(Ordering::Relaxed)) {
            return Err(RigError::Interrupted {
                scenario: self.setup.scenario.to_string(),
                time_s: t,
                u_mm: u_m * 1e3,
            });
        }
        Ok(())
    }

    /// The grasp stage: the object, free in the plane and damped, is released; the fingers close
    /// until it has been calm for `settle_calm_s`, no sooner than `grasp_min_time_s`.
    pub(super) fn grasp(&mut self) -> Result<(), RigError> {
        let spec = self.spec;
        self.rig.set_object_damping(spec.grasp_object_damping_per_s);
        self.rig.set_phalanx_damping(
            spec.phalanx_damping_per_s
                .max(spec.grasp_min_phalanx_damping_per_s),
        );
        let mut calm = 0.0;
        // Where the object was (the last step, or the window's start) and its speed since.
        let mut before = (self.rig.object_position(), f64::INFINITY);
        loop {
            self.step();
            let (contacts, _) = self.rig.contacts();
            self.watch
                .check(&self.rig, self.t, 0.0, max_penetration(&contacts))?;
            self.interrupted(self.t, 0.0)?;
            let speed = self.settle_speed(&mut before);
            calm = if speed < spec.settle_speed_m_per_s {
                calm + self.dt
            } else {
                0.0
            };
            let touching = contacts
                .iter()
                .flatten()
                .filter(|c| c.force_n > 0.0)
                .count();
            if self.t >= spec.grasp_min_time_s && calm >= spec.settle_calm_s && touching > 0 {
                return Ok(());
            }
            if self.t >= spec.grasp_max_time_s {
                return Err(RigError::NotSettled {
                    scenario: self.setup.scenario.to_string(),
                    time_s: self.t,
                    speed_m_per_s: speed,
                    contacts: touching,
                });
            }
        }
    }

    /// How fast the object moves now (m/s), for the settle criterion. Free in the two-finger
    /// grasp, its velocity. On the one-finger carriage, its displacement over the last step
    /// (`before` is where it was, and becomes where it is): there rapier's velocity is not the
    /// object's motion. The object closes the chain finger – object – carriage joint, and the
    /// velocity rapier reports is that of its last, bias-free solver pass, which the chain leaves
    /// unconverged: with the frictionless disc a steady 1.1e-5 m/s while the object stands still
    /// to 1e-9 m for seconds (the residual halves with 8 PGS iterations, is not gone with 16,
    /// and scales with the load cell's stiffness: the spring's motor constraint).
    /// The f32 position resolves 7.5e-9 m at the grasp (74 mm), 2.1e-6 m/s over a 3.5 ms step,
    /// five times below the default bound; an oscillating or creeping object still moves more.
    ///
    /// With [`RigSpec::settle_window_s`] the speed is the net displacement over that window
    /// instead, read at the window's ends and held in between (`before` is where the window
    /// started).
    fn settle_speed(&self, before: &mut (Vec2, f64)) -> f64 {
        if let Some(window) = self.spec.settle_window_s {
            let steps = ((window / self.dt).round() as u64).max(1);
            if self.steps.is_multiple_of(steps) {
                let now = self.rig.object_position();
                before.1 = (now - before.0).norm() / (steps as f64 * self.dt);
                before.0 = now;
            }
            return before.1;
        }
        if !self.spec.one_finger() {
            return self.rig.object_speed();
        }
        let now = self.rig.object_position();
        let speed = (now - before.0).norm() / self.dt;
        before.0 = now;
        speed
    }

    /// The attach stage: an elastic or locked actuator holds where the settled grasp put it; no
    /// damping on the object, the carriage holds it along W and leaves it free across W, steady
    /// for `carriage_hold_s`; the touching phalanges are read.
    fn attach(&mut self) -> Attached {
        let spec = self.spec;
        self.rig.hold_actuators();
        self.rig.set_object_damping(0.0);
        self.rig.set_phalanx_damping(spec.phalanx_damping_per_s);
        if !spec.one_finger() {
            self.rig.attach_carriage(self.setup.angle_rad);
        }
        let hold_steps = (spec.carriage_hold_s / self.dt).ceil() as u64;
        for _ in 0..hold_steps {
            self.step();
        }
        let (touch, grasp_contacts) = self.touch_now();
        let p0 = self.rig.object_position();
        Attached {
            p0,
            c0: match spec.one_finger() {
                true => self.rig.carriage_position().unwrap_or(p0),
                false => p0,
            },
            grasp_contacts,
            touch,
            grasp_time_s: self.t,
        }
    }

    /// The touching phalanges, stops and slack cables read fresh from the rig now, with the
    /// hysteresis thresholds of the settings, and the contacts they make.
    pub(super) fn touch_now(&self) -> (Touch, Contacts) {
        let spec = self.spec;
        let scale = self.setup.hand.force_scale_n();
        let (c0, palm0) = self.rig.contacts();
        let fa = self.setup.hand.cable_tension_n;
        let mut touch = Touch::new(spec.touch_on_rel * scale, spec.touch_off_rel * scale, &c0)
            .with_joint_thresholds(spec.stop_on_rad, spec.stop_off_rad, spec.touch_off_rel * fa);
        let a0 = [self.rig.angles(0), self.rig.angles(1)];
        let t0 = [self.rig.drive().tension_n(0), self.rig.drive().tension_n(1)];
        touch.update_joints([&a0[0], &a0[1]], &joint_limits(self.setup.hand), t0);
        // The grasp's palm as its label has it (any push); from then on with the hysteresis.
        touch.palm = palm0.norm() > 0.0;
        let contacts = touch.contacts(touch.palm);
        (touch, contacts)
    }

    /// The pull stage: every step the carriage moves to its commanded travel and the load cell is
    /// read into the DAQ; every DAQ period a sample is taken, its contact changes found and sent
    /// to `sink`. Ends `release_travel_m` after the last contact is lost, or at the travel limit.
    fn pull(
        &mut self,
        a: Attached,
        sink: &mut dyn SampleSink,
    ) -> Result<(RigEnd, PullLog), RigError> {
        let setup = self.setup;
        let mut log = PullLog::new(a, setup);
        let sample_period = 1.0 / self.spec.sample_rate_hz;
        let mut next_sample = sample_period;
        let mut daq = Daq::default();
        loop {
            log.pull_steps += 1;
            let tp = log.pull_steps as f64 * self.dt;
            let u_cmd = match self.spec.one_finger() {
                true => ramped_travel_m(setup.speed_m_per_s, tp),
                false => setup.speed_m_per_s * tp,
            };
            self.rig.move_carriage(log.a.c0 + log.eu * u_cmd);
            self.step();
            daq.add(log.reading(&self.rig, tp, u_cmd));
            let t_run = log.a.grasp_time_s + tp;
            if tp + 1e-12 < next_sample {
                if self.rig.max_speed() > self.spec.max_speed_m_per_s
                    || self.rig.non_finite().is_some()
                {
                    if let Err(e) = self.watch.check(&self.rig, t_run, u_cmd, 0.0) {
                        return log.blown_up(e, self.spec).map(|end| (end, log));
                    }
                }
                continue;
            }
            next_sample += sample_period;
            self.interrupted(t_run, u_cmd)?;
            let (contacts, palm) = self.rig.contacts();
            let penetration = max_penetration(&contacts);
            if let Err(e) = self.watch.check(&self.rig, t_run, u_cmd, penetration) {
                return log.blown_up(e, self.spec).map(|end| (end, log));
            }
            let Some(mut mean) = daq.take() else { continue };
            if let Some((sd_n, draws)) = &mut self.noise {
                mean.force_u_n += *sd_n * draws.normal();
            }
            let s = log.sample(&self.rig, mean, contacts, palm.norm());
            sink.sample(&s)?;
            log.progress(u_cmd);
            if let Some(end) = log.push(s, u_cmd, self.spec, setup.max_travel_m) {
                log.task.finish();
                return Ok((end, log));
            }
        }
    }
}

/// A snap: the travel of the first sample pair where a body left its quasi-static path, and
/// which body: the object, across the pull, or a phalanx ([`SNAP_TURN_RAD`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Snap {
    /// The pair's first travel (m).
    pub u_m: f64,
    /// What moved.
    pub what: Snapped,
}

/// What left the quasi-static path first at a snap.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Snapped {
    /// The object, sideways across the pull.
    Object,
    /// A phalanx (0-based) of the left (0) or right (1) finger, turning about its joint.
    Phalanx {
        /// 0 for the left finger, 1 for the right.
        finger: usize,
        /// The phalanx, proximal 0.
        phalanx: usize,
    },
}

impl std::fmt::Display for Snapped {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Snapped::Object => write!(f, "the object (sideways)"),
            Snapped::Phalanx { finger, phalanx } => {
                write!(f, "phalanx {}{}", ["L", "R"][*finger], phalanx + 1)
            }
        }
    }
}

/// How far a phalanx must turn between two samples to count as snapping (rad): 5°, more than
/// the ringing of a soft finger mode (a free phalanx between two touching ones rings by up to
/// ±2° at ~10 Hz about its static pose), less than the first sample of a snap onto a stop.
pub const SNAP_TURN_RAD: f64 = 5.0 * std::f64::consts::PI / 180.0;

/// The first sample pair where a body leaves the quasi-static path: the object moves across the
/// pull more than `snap_dv_du` times as far as the carriage, or a phalanx turns by more than
/// [`SNAP_TURN_RAD`] with its far end moving more than `snap_dv_du` times as far as the carriage
/// (|Δφ_j| l_j, φ_j its absolute angle). A finger that snaps onto a stop or into a configuration the static model does not
/// have (the object on a phalanx's back or end) moves this fast while the object has not yet
/// moved; its contact impulses are not the quasi-static force.
fn snap_at(samples: &[RigSample], snap_dv_du: f64, lengths_m: &[f64]) -> Option<Snap> {
    samples.windows(2).find_map(|w| {
        let du = w[1].u_m - w[0].u_m;
        if du <= 0.0 {
            return None;
        }
        let at = |what| {
            Some(Snap {
                u_m: w[0].u_m,
                what,
            })
        };
        if ((w[1].v_m - w[0].v_m) / du).abs() > snap_dv_du {
            return at(Snapped::Object);
        }
        for finger in 0..2 {
            let (a, b) = (&w[0].angles_rad[finger], &w[1].angles_rad[finger]);
            let mut d_phi = 0.0;
            for (phalanx, ((x, y), l)) in a.iter().zip(b).zip(lengths_m).enumerate() {
                d_phi += y - x;
                if d_phi.abs() > SNAP_TURN_RAD && (d_phi * l / du).abs() > snap_dv_du {
                    return at(Snapped::Phalanx { finger, phalanx });
                }
            }
        }
        None
    })
}

/// How long the one-finger rig's linear motor takes to reach its speed (s), at constant
/// acceleration: a step in the carriage's speed would ring the object on the load cell's spring
/// with an amplitude of k v / ω (0.2 N at 20 N/mm); over 0.25 s, about seven periods of that
/// spring, the ringing left is under 0.01 N.
pub const CARRIAGE_RAMP_S: f64 = 0.25;

/// The one-finger rig's commanded travel `t_s` after the pull starts (m): constant acceleration
/// to `speed` over [`CARRIAGE_RAMP_S`], then constant speed.
pub fn ramped_travel_m(speed_m_per_s: f64, t_s: f64) -> f64 {
    let ramp = CARRIAGE_RAMP_S;
    if t_s < ramp {
        speed_m_per_s * t_s * t_s / (2.0 * ramp)
    } else {
        speed_m_per_s * (t_s - ramp / 2.0)
    }
}

/// What the pull stage collects (and the acceleration test's stage).
pub(super) struct PullLog {
    eu: Vec2,
    ev: Vec2,
    pub(super) a: Attached,
    pub(super) samples: Vec<RigSample>,
    pub(super) events: Vec<ContactEvent>,
    /// Travel at which the last contact was lost (m), reset when one is gained again.
    released_at: Option<f64>,
    pull_steps: u64,
    task: Arc<dyn Task>,
    /// Progress shown, in tenths of a millimetre.
    shown: u64,
    /// `[min, max]` of each joint (rad).
    limits: Vec<[f64; 2]>,
    /// The phalanges' lengths (m), for [`snap_at`].
    lengths_m: Vec<f64>,
}

/// `[min, max]` of each of the hand's joints (rad).
pub(super) fn joint_limits(hand: &Hand) -> Vec<[f64; 2]> {
    hand.joints.iter().map(|j| [j.min_rad, j.max_rad]).collect()
}

impl PullLog {
    fn new(a: Attached, setup: &PullSetup) -> PullLog {
        let angle = setup.angle_rad;
        let task = setup.progress.start(
            &format!("pull {:.0}°", angle.to_degrees()),
            (setup.max_travel_m * 1e4).ceil() as u64,
        );
        PullLog::with_task(a, setup, task)
    }

    /// The log of a stage that reports its progress to `task`.
    pub(super) fn with_task(a: Attached, setup: &PullSetup, task: Arc<dyn Task>) -> PullLog {
        let angle = setup.angle_rad;
        PullLog {
            eu: Vec2::new(angle.cos(), angle.sin()),
            ev: Vec2::new(-angle.sin(), angle.cos()),
            a,
            samples: Vec::new(),
            events: Vec::new(),
            released_at: None,
            pull_steps: 0,
            limits: joint_limits(setup.hand),
            lengths_m: setup.hand.phalanx_lengths_m.clone(),
            task,
            shown: 0,
        }
    }

    /// One step's readings: time, commanded travel, the object's free displacement and the load
    /// cell along and across W.
    fn reading(&self, rig: &RigWorld, tp: f64, u_cmd: f64) -> DaqMean {
        let f = rig.load_cell();
        DaqMean {
            t_s: tp,
            u_m: u_cmd,
            v_m: (rig.object_position() - self.a.p0).dot(&self.ev),
            force_u_n: f.dot(&self.eu),
            force_v_n: f.dot(&self.ev),
        }
    }

    /// A DAQ sample, and the contact change it shows as an event.
    pub(super) fn sample(
        &mut self,
        rig: &RigWorld,
        mean: DaqMean,
        contacts: Vec<Vec<PhalanxContact>>,
        palm_force_n: f64,
    ) -> RigSample {
        let obj = rig.object_position();
        let before = self.a.touch.contacts(self.a.touch.palm);
        let tensions = [rig.drive().tension_n(0), rig.drive().tension_n(1)];
        let angles = [rig.angles(0), rig.angles(1)];
        self.a.touch.update(&contacts);
        self.a.touch.update_palm(palm_force_n);
        self.a
            .touch
            .update_joints([&angles[0], &angles[1]], &self.limits, tensions);
        let after = self.a.touch.contacts(self.a.touch.palm);
        if before != after {
            self.events.push(ContactEvent {
                u_m: mean.u_m,
                force_n: mean.force_u_n,
                before,
                after,
                object_m: Some(obj),
                t_s: Some(mean.t_s),
            });
        }
        RigSample {
            t_s: mean.t_s,
            u_m: mean.u_m,
            v_m: mean.v_m,
            force_u_n: mean.force_u_n,
            force_v_n: mean.force_v_n,
            object: obj,
            carriage: rig.carriage_position().unwrap_or(obj),
            angles_rad: angles,
            phalanx_poses: [rig.phalanx_poses(0), rig.phalanx_poses(1)],
            cable_tension_n: [rig.drive().tension_n(0), rig.drive().tension_n(1)],
            spring_torques_nm: [0, 1].map(|f| rig.drive().spring_torques_nm(f).to_vec()),
            contacts: [contacts[0].clone(), contacts[1].clone()],
            touching: self.a.touch.touching.clone(),
            stops: self.a.touch.stops,
            slack: self.a.touch.slack,
            palm_force_n,
            palm: rig.palm_position(),
        }
    }

    fn progress(&mut self, u_cmd: f64) {
        let tenths_mm = (u_cmd * 1e4) as u64;
        if tenths_mm > self.shown {
            self.task.inc(tenths_mm - self.shown);
            self.shown = tenths_mm;
        }
    }

    /// Keep a sample; `Some` when the pull ends with it.
    fn push(
        &mut self,
        s: RigSample,
        u_cmd: f64,
        spec: &RigSpec,
        max_travel_m: f64,
    ) -> Option<RigEnd> {
        self.samples.push(s);
        if self.a.touch.any() {
            self.released_at = None;
        } else if self.released_at.is_none() {
            self.released_at = Some(u_cmd);
        }
        if self
            .released_at
            .is_some_and(|ur| u_cmd - ur >= spec.release_travel_m)
        {
            return Some(RigEnd::Released);
        }
        (u_cmd >= max_travel_m).then_some(RigEnd::MaxTravel)
    }

    /// A blow-up while pulled: the pull ends at the release when every contact was already
    /// lost (the freed fingers misbehave, the measurement is over), or as
    /// [`RigEnd::BlowUpAfterSnap`] when the object has already snapped; otherwise the error.
    fn blown_up(&mut self, e: RigError, spec: &RigSpec) -> Result<RigEnd, RigError> {
        let end = if self.released_at.is_some() {
            RigEnd::Released
        } else if snap_at(&self.samples, spec.snap_dv_du, &self.lengths_m).is_some() {
            RigEnd::BlowUpAfterSnap
        } else {
            return Err(e);
        };
        self.task.finish();
        Ok(end)
    }

    /// Snap and peak: where the quasi-static part of the pull ends (the first sample pair whose
    /// |dv/du| exceeds `snap_dv_du`, before the release) and the largest force before it.
    fn finish(&mut self, run: &Run, end: RigEnd) -> RigRun {
        let released_at = self.released_at;
        let snap_dv_du = run.spec.snap_dv_du;
        let snap = snap_at(&self.samples, snap_dv_du, &self.lengths_m)
            .filter(|s| released_at.is_none_or(|r| s.u_m < r));
        let quasi_static_end = snap.map(|s| s.u_m).or(released_at).unwrap_or(f64::INFINITY);
        let (u_peak, f_h) = peak(
            self.samples
                .iter()
                .take_while(|s| s.u_m <= quasi_static_end)
                .map(|s| (s.u_m, s.force_u_n)),
        )
        .unwrap_or((0.0, f64::NEG_INFINITY));
        RigRun {
            angle_rad: run.setup.angle_rad,
            equilibrium: self.a.p0,
            grasp_contacts: self.a.grasp_contacts,
            grasp_time_s: self.a.grasp_time_s,
            cable_held_m: run.rig.drive().held_m(),
            samples: std::mem::take(&mut self.samples),
            events: std::mem::take(&mut self.events),
            end,
            u_release_m: released_at,
            snap,
            f_h_n: f_h,
            u_peak_m: u_peak,
            steps: run.steps,
            sim_s: self.a.grasp_time_s + self.pull_steps as f64 * run.dt,
            wall_s: 0.0,
            time_step_s: run.dt,
            pgs_iterations: run.spec.pgs(),
            step_halvings: 0,
        }
    }
}
