//! The pull-test sequence (section 5.2): the fingers close on the free object until it settles,
//! then a kinematic carriage pulls it along W at constant speed until every contact is lost (or
//! the maximum travel), while the load cell is sampled like the rig's 100 Hz DAQ.

use super::build::{PhalanxContact, RigWorld, MAX_RIG_PHALANGES};
use super::{RigError, RigSpec};
use crate::hand::Hand;
use crate::statics::{ContactSet, Policy, StaticModel, Vec2};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// One load-cell sample: the average over the simulation steps since the previous sample.
#[derive(Clone, Debug)]
pub struct RigSample {
    /// Simulation time since the pull started (s).
    pub t_s: f64,
    /// Carriage travel along e_u (m) and the object's free displacement along e_v (m).
    pub u_m: f64,
    pub v_m: f64,
    /// Load cell: force the carriage applies to the object along e_u (the disturbing force F,
    /// positive when the fingers pull the object back) and along e_v (N).
    pub force_u_n: f64,
    pub force_v_n: f64,
    /// Object centre and carriage position (m).
    pub object: Vec2,
    pub carriage: Vec2,
    /// θ_j of [left, right] finger, flexion positive (rad).
    pub angles_rad: [Vec<f64>; 2],
    /// Contacts of [left, right] finger's phalanges at the end of the sample.
    pub contacts: [Vec<PhalanxContact>; 2],
    /// Which phalanges touch (with hysteresis).
    pub touching: [Vec<bool>; 2],
    /// Palm force on the object (N).
    pub palm_force_n: f64,
}

impl RigSample {
    /// Touching phalanges as in the static model, e.g. "L12/R12".
    pub fn contacts_label(&self) -> String {
        touch_label(&self.touching, self.palm_force_n)
    }
}

/// The static model's contact label ([`ContactSet::label`]) of the rig's touching phalanges,
/// with "/P" when the palm pushes on the object.
fn touch_label(touching: &[Vec<bool>; 2], palm_force_n: f64) -> String {
    let set = |t: &Vec<bool>| {
        ContactSet(
            t.iter()
                .enumerate()
                .filter(|(_, &on)| on)
                .fold(0, |bits, (j, _)| bits | 1 << j),
        )
        .label(t.len())
    };
    let mut s = format!("L{}/R{}", set(&touching[0]), set(&touching[1]));
    if palm_force_n > 0.0 {
        s.push_str("/P");
    }
    s
}

/// A change of the touching phalanges during the pull.
#[derive(Clone, Debug)]
pub struct RigEvent {
    pub t_s: f64,
    pub u_m: f64,
    pub force_n: f64,
    pub before: String,
    pub after: String,
    pub changes: Vec<String>,
}

impl RigRun {
    /// Where the quasi-static part of the pull ends: the snap, or the release, or the last
    /// sample (m).
    pub fn quasi_static_end_m(&self) -> f64 {
        self.u_snap_m
            .or(self.u_release_m)
            .unwrap_or_else(|| self.samples.last().map_or(0.0, |s| s.u_m))
    }

    /// Why the quasi-static part ended: "snap", or the pull's end.
    pub fn end_reason(&self) -> &'static str {
        if self.u_snap_m.is_some() {
            "snap"
        } else {
            self.end.as_str()
        }
    }
}

/// Why the pull stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RigEnd {
    /// Every contact was lost: the object left the hand.
    Released,
    /// The maximum travel was reached with contact remaining.
    MaxTravel,
}

impl RigEnd {
    pub fn as_str(self) -> &'static str {
        match self {
            RigEnd::Released => "released",
            RigEnd::MaxTravel => "max_travel",
        }
    }
}

/// A finished pull.
#[derive(Clone, Debug)]
pub struct RigRun {
    pub angle_rad: f64,
    /// Where the object settled in the grasp (m), and the touching phalanges there.
    pub equilibrium: Vec2,
    pub grasp_contacts: String,
    /// Simulated time of the grasp phase (s).
    pub grasp_time_s: f64,
    pub samples: Vec<RigSample>,
    pub events: Vec<RigEvent>,
    pub end: RigEnd,
    /// Travel at which every contact was lost (m).
    pub u_release_m: Option<f64>,
    /// Travel at which the object snapped sideways out of its quasi-static equilibrium
    /// (|dv/du| above [`RigSpec::snap_dv_du`]), if it did before the release (m).
    pub u_snap_m: Option<f64>,
    /// Largest load-cell force over the quasi-static part of the pull (up to the snap or the
    /// release) and where (N, m).
    pub f_h_n: f64,
    pub u_peak_m: f64,
    /// Steps of the whole run (grasp and pull), simulated seconds, wall seconds.
    pub steps: u64,
    pub sim_s: f64,
    pub wall_s: f64,
}

/// Where samples go while the rig runs (a recording); an error stops the run.
pub trait SampleSink {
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
#[derive(Clone, Debug)]
pub struct PullSetup<'a> {
    pub scenario: &'a str,
    pub hand: &'a Hand,
    pub radius_m: f64,
    pub speed_m_per_s: f64,
    pub max_travel_m: f64,
    pub angle_rad: f64,
    /// Set from outside (a signal handler) to stop the run early.
    pub stop: Option<&'a AtomicBool>,
}

impl<'a> PullSetup<'a> {
    /// The pull of scenario `s` along W = `angle_rad`.
    pub fn for_scenario(
        s: &'a crate::scenario::Scenario,
        angle_rad: f64,
        stop: Option<&'a AtomicBool>,
    ) -> PullSetup<'a> {
        PullSetup {
            scenario: &s.name,
            hand: &s.hand,
            radius_m: s.object_radius_m,
            speed_m_per_s: s.pull.speed_m_per_s,
            max_travel_m: s.pull.max_travel_m,
            angle_rad,
            stop,
        }
    }
}

struct Watch<'a> {
    scenario: &'a str,
    spec: &'a RigSpec,
}

impl Watch<'_> {
    fn check(&self, rig: &RigWorld, t: f64, u: f64, penetration: f64) -> Result<(), RigError> {
        let blow = |quantity: &str, value: f64, limit: f64| RigError::BlowUp {
            scenario: self.scenario.to_string(),
            time_s: t,
            u_mm: u * 1e3,
            quantity: quantity.to_string(),
            value,
            limit,
        };
        if let Some(what) = rig.non_finite() {
            return Err(blow(&format!("non-finite {what}"), f64::NAN, 0.0));
        }
        let v = rig.max_speed();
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

fn max_penetration(c: &[Vec<PhalanxContact>]) -> f64 {
    c.iter()
        .flatten()
        .fold(0.0f64, |m, p| m.max(p.penetration_m))
}

fn touch_threshold(hand: &Hand) -> f64 {
    3e-3 * hand.force_scale_n()
}

/// Run one pull test: grasp, settle, pull along W. Samples go to `sink` as they are taken, so a
/// failure (a blow-up) leaves everything up to it in the sink.
pub fn run_pull(
    setup: &PullSetup,
    spec: &RigSpec,
    sink: &mut dyn SampleSink,
) -> Result<RigRun, RigError> {
    let wall = Instant::now();
    let hand = setup.hand;
    let n = hand.phalanges();
    if n > MAX_RIG_PHALANGES {
        return Err(RigError::TooManyPhalanges {
            scenario: setup.scenario.to_string(),
            n,
            max: MAX_RIG_PHALANGES,
        });
    }
    let watch = Watch {
        scenario: setup.scenario,
        spec,
    };
    let dt = spec.time_step();
    // The fingers start closed on the object held just above the palm (their static contact
    // configuration there), as when the cable is tensioned around a placed object; then the
    // object is released and finds its grasp.
    let start = Vec2::new(0.0, setup.radius_m + hand.thickness_m + spec.start_gap_m);
    let model = StaticModel::new(hand, setup.radius_m);
    let pose = model
        .solve(start, None, Policy::MostClosed)
        .ok()
        .map(|st| [st.left.theta[..n].to_vec(), st.right.theta[..n].to_vec()]);
    let mut rig = RigWorld::new(hand, setup.radius_m, spec, start, pose.as_ref());
    let mut steps: u64 = 0;

    let stopped = || setup.stop.is_some_and(|s| s.load(Ordering::Relaxed));
    // Grasp phase: the object is free in the plane, damped so that it settles; the fingers close.
    rig.set_object_damping(20.0);
    rig.set_phalanx_damping(spec.phalanx_damping_per_s.max(5.0));
    let mut t = 0.0;
    let mut calm = 0.0;
    loop {
        rig.apply_cable();
        rig.step();
        steps += 1;
        t += dt;
        let (contacts, _) = rig.contacts();
        watch.check(&rig, t, 0.0, max_penetration(&contacts))?;
        if stopped() {
            return Err(RigError::Interrupted {
                scenario: setup.scenario.to_string(),
                time_s: t,
                u_mm: 0.0,
            });
        }
        let speed = rig.object_speed();
        calm = if speed < spec.settle_speed_m_per_s {
            calm + dt
        } else {
            0.0
        };
        let touching = contacts
            .iter()
            .flatten()
            .filter(|c| c.force_n > 0.0)
            .count();
        if t >= 0.5 && calm >= 0.1 && touching > 0 {
            break;
        }
        if t >= spec.grasp_max_time_s {
            return Err(RigError::NotSettled {
                scenario: setup.scenario.to_string(),
                time_s: t,
                speed_m_per_s: speed,
                contacts: touching,
            });
        }
    }
    // Pull set-up: no damping on the object, the carriage holds it along W, free across W.
    rig.set_object_damping(0.0);
    rig.set_phalanx_damping(spec.phalanx_damping_per_s);
    rig.attach_carriage(setup.angle_rad);
    let hold_steps = (0.2 / dt).ceil() as u64;
    for _ in 0..hold_steps {
        rig.apply_cable();
        rig.step();
        steps += 1;
        t += dt;
    }
    let grasp_time_s = t;
    let p0 = rig.object_position();
    let eu = Vec2::new(setup.angle_rad.cos(), setup.angle_rad.sin());
    let ev = Vec2::new(-setup.angle_rad.sin(), setup.angle_rad.cos());
    let off = touch_threshold(hand);
    let on = 2.0 * off;
    let (c0, palm0) = rig.contacts();
    let mut touching: [Vec<bool>; 2] =
        [0, 1].map(|f| c0[f].iter().map(|c| c.force_n > on).collect());
    let grasp_contacts = touch_label(&touching, palm0.norm());

    // Pull phase.
    let task = crate::progress::start(
        &format!("pull {:.0}°", setup.angle_rad.to_degrees()),
        (setup.max_travel_m * 1e4).ceil() as u64,
    );
    let mut shown = 0u64;
    let sample_period = 1.0 / spec.sample_rate_hz;
    let mut samples: Vec<RigSample> = Vec::new();
    let mut events = Vec::new();
    let mut acc = (0.0, 0.0, 0.0, 0.0, 0.0, 0usize); // t, u, v, f_u, f_v, count
    let mut next_sample = sample_period;
    let mut k: u64 = 0;
    let mut released_at: Option<f64> = None;
    let end = loop {
        k += 1;
        let tp = k as f64 * dt;
        let u_cmd = setup.speed_m_per_s * tp;
        rig.move_carriage(p0 + eu * u_cmd);
        rig.apply_cable();
        rig.step();
        steps += 1;
        let f = rig.load_cell();
        let obj = rig.object_position();
        acc.0 += tp;
        acc.1 += u_cmd;
        acc.2 += (obj - p0).dot(&ev);
        acc.3 += f.dot(&eu);
        acc.4 += f.dot(&ev);
        acc.5 += 1;
        if tp + 1e-12 < next_sample {
            if rig.max_speed() > spec.max_speed_m_per_s || rig.non_finite().is_some() {
                watch.check(&rig, grasp_time_s + tp, u_cmd, 0.0)?;
            }
            continue;
        }
        next_sample += sample_period;
        if stopped() {
            return Err(RigError::Interrupted {
                scenario: setup.scenario.to_string(),
                time_s: grasp_time_s + tp,
                u_mm: u_cmd * 1e3,
            });
        }
        let m = acc.5 as f64;
        let (contacts, palm) = rig.contacts();
        watch.check(&rig, grasp_time_s + tp, u_cmd, max_penetration(&contacts))?;
        let before = touch_label(&touching, 0.0);
        let mut changes = Vec::new();
        for fi in 0..2 {
            for j in 0..n {
                let fj = contacts[fi][j].force_n;
                let was = touching[fi][j];
                let now = if was { fj > off } else { fj > on };
                if now != was {
                    changes.push(format!(
                        "{}{} {}",
                        if fi == 0 { "L" } else { "R" },
                        j + 1,
                        if now { "gained" } else { "lost" }
                    ));
                }
                touching[fi][j] = now;
            }
        }
        let s = RigSample {
            t_s: acc.0 / m,
            u_m: acc.1 / m,
            v_m: acc.2 / m,
            force_u_n: acc.3 / m,
            force_v_n: acc.4 / m,
            object: obj,
            carriage: rig.carriage_position().unwrap_or(obj),
            angles_rad: [rig.angles(0), rig.angles(1)],
            contacts: [contacts[0].clone(), contacts[1].clone()],
            touching: touching.clone(),
            palm_force_n: palm.norm(),
        };
        acc = (0.0, 0.0, 0.0, 0.0, 0.0, 0);
        if !changes.is_empty() {
            events.push(RigEvent {
                t_s: s.t_s,
                u_m: s.u_m,
                force_n: s.force_u_n,
                before,
                after: touch_label(&touching, 0.0),
                changes,
            });
        }
        sink.sample(&s)?;
        let tenths_mm = (u_cmd * 1e4) as u64;
        if tenths_mm > shown {
            task.inc(tenths_mm - shown);
            shown = tenths_mm;
        }
        let any = touching.iter().flatten().any(|&b| b);
        samples.push(s);
        if any {
            released_at = None;
        } else if released_at.is_none() {
            released_at = Some(u_cmd);
        }
        if let Some(ur) = released_at {
            if u_cmd - ur >= 1e-3 {
                break RigEnd::Released;
            }
        }
        if u_cmd >= setup.max_travel_m {
            break RigEnd::MaxTravel;
        }
    };
    task.finish();
    let u_snap_m = samples
        .windows(2)
        .find(|w| {
            let du = w[1].u_m - w[0].u_m;
            du > 0.0 && ((w[1].v_m - w[0].v_m) / du).abs() > spec.snap_dv_du
        })
        .map(|w| w[0].u_m)
        .filter(|&u| released_at.is_none_or(|r| u < r));
    let quasi_static_end = u_snap_m.or(released_at).unwrap_or(f64::INFINITY);
    let (mut f_h, mut u_peak) = (f64::NEG_INFINITY, 0.0);
    for s in samples.iter().take_while(|s| s.u_m <= quasi_static_end) {
        if s.force_u_n > f_h {
            f_h = s.force_u_n;
            u_peak = s.u_m;
        }
    }
    Ok(RigRun {
        angle_rad: setup.angle_rad,
        equilibrium: p0,
        grasp_contacts,
        grasp_time_s,
        samples,
        events,
        end,
        u_release_m: released_at,
        u_snap_m,
        f_h_n: f_h,
        u_peak_m: u_peak,
        steps,
        sim_s: grasp_time_s + k as f64 * dt,
        wall_s: wall.elapsed().as_secs_f64(),
    })
}
