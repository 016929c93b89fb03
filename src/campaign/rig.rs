//! The rig checked on random hands against the static model of the same finger: each hand that
//! the static model grasps at its reference radius is pulled in the rig at 30°, 60° and 90° with
//! the default settings, and each direction is classified: the curves agree under the default
//! gate, or differ (with the checks that failed), or the pull failed (blow-up, no settled grasp,
//! another rig error). The static model is either the paper's finger or the rig's
//! ([`StaticFinger`]): the rig's phalanges are finite plates with a square tip.

use super::check::CAMPAIGN_DIRECTIONS_DEG;
use super::hands::RandomHand;
use crate::curve::Feature;
use crate::model::{Scenario, ScenarioError};
use crate::pulltest::{PullError, PullRequest, PullTest};
use crate::rig::RigError;
use rayon::prelude::*;
use std::fmt::Write as _;
use std::time::Instant;

/// F_h agrees when the rig's F_h is within this fraction of the static model's.
pub const RIG_F_H_TOLERANCE: f64 = 0.01;

/// Which static model a campaign compares the rig with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StaticFinger {
    /// The paper's finger: a contact ends at the fingertip (Eq. 8), a free phalanx's gap is to
    /// its infinite line (Eq. 10). The scenario's defaults.
    Paper,
    /// The rig's finger: the square tip corner holds (`fingertip_corner`), and a free phalanx is
    /// a finite plate (`finite_phalanges`).
    Rig,
}

impl StaticFinger {
    /// For people.
    pub fn describe(self) -> &'static str {
        match self {
            StaticFinger::Paper => "the paper's finger (contact ends at the tip, infinite lines)",
            StaticFinger::Rig => "the rig's finger (square tip corner, finite phalanges)",
        }
    }

    /// `h`'s scenario with its default stops, its static model of this finger.
    pub fn scenario_of(self, h: &RandomHand) -> Result<Scenario, ScenarioError> {
        let mut s = h.scenario(false)?;
        if self == StaticFinger::Rig {
            s.hand.fingertip_corner = true;
            s.hand.finite_phalanges = true;
        }
        Ok(s)
    }
}

/// How a pull failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RigFailure {
    /// [`RigError::BlowUp`] in the grasp stage, at every step of the ladder
    /// ([`crate::rig::pull::MAX_STEP_HALVINGS`]).
    GraspBlowUp,
    /// [`RigError::BlowUp`] while the carriage pulls.
    PullBlowUp,
    /// [`RigError::NotSettled`].
    NotSettled,
    /// Any other error.
    Other,
}

/// One direction's pull.
#[derive(Clone, Debug)]
pub enum RigOutcome {
    /// The pull completed and its curve was compared with the static one.
    Completed {
        /// Every check of the default gate passed.
        agrees: bool,
        /// The checks that failed: their feature and what each says.
        failed: Vec<(Feature, String)>,
        /// The rig's F_h and the static model's (N).
        f_h_n: (f64, f64),
        /// RMS of the difference relative to the static peak.
        rms_rel: f64,
        /// Why each curve ends: (static, rig).
        ends: (String, String),
        /// How many times the rig halved its step before the grasp settled.
        step_halvings: usize,
        /// Where each F_h is: (rig, static) (m).
        u_peak_m: (f64, f64),
        /// The static curve's contacts at its F_h, and whether that point is a contact change
        /// (`event`) or a smooth maximum (`sample`), e.g. `L12/R12/P sample`.
        static_peak: String,
    },
    /// The pull did not complete.
    Failed {
        /// What kind of failure.
        kind: RigFailure,
        /// The error, as a user reads it.
        message: String,
    },
}

/// One direction of one hand.
#[derive(Clone, Debug)]
pub struct RigDirection {
    /// W (degrees).
    pub angle_deg: f64,
    /// What happened.
    pub outcome: RigOutcome,
    /// Wall-clock time of the pull (s).
    pub wall_s: f64,
}

impl RigDirection {
    /// |F_h,rig − F_h,static| / F_h,static, for a completed pull.
    pub fn f_h_error(&self) -> Option<f64> {
        match &self.outcome {
            RigOutcome::Completed { f_h_n: (r, s), .. } => Some((r - s).abs() / s.abs().max(1e-12)),
            RigOutcome::Failed { .. } => None,
        }
    }

    /// Whether the pull completed and its curve agrees.
    pub fn agrees(&self) -> bool {
        matches!(self.outcome, RigOutcome::Completed { agrees: true, .. })
    }
}

/// One hand's pulls.
#[derive(Clone, Debug)]
pub struct RigHandCheck {
    /// `random-<seed>-<index>`.
    pub name: String,
    /// Its index in the campaign ([`crate::campaign::random_hand`]).
    pub index: u64,
    /// N.
    pub phalanges: usize,
    /// Why the hand was not pulled (no static grasp of the reference object, an invalid
    /// scenario).
    pub skipped: Option<String>,
    /// The pulls, in the order of [`CAMPAIGN_DIRECTIONS_DEG`].
    pub directions: Vec<RigDirection>,
}

fn failure(e: &PullError) -> RigFailure {
    match e {
        PullError::Rig {
            error: RigError::BlowUp { u_mm, .. },
            ..
        } => match *u_mm > 0.0 {
            true => RigFailure::PullBlowUp,
            false => RigFailure::GraspBlowUp,
        },
        PullError::Rig {
            error: RigError::NotSettled { .. },
            ..
        } => RigFailure::NotSettled,
        _ => RigFailure::Other,
    }
}

/// The static curve's contacts at its refined F_h and the kind of the point nearest it.
fn static_peak(c: &crate::statics::hold::HoldCurve) -> String {
    let nearest = c.points.iter().min_by(|a, b| {
        let d = |p: &crate::statics::hold::HoldPoint| (p.u_m - c.u_peak_refined_m).abs();
        d(a).total_cmp(&d(b))
    });
    nearest.map_or(String::new(), |p| format!("{} {}", p.contacts(), p.kind))
}

/// Pull one random hand (its default stops, the scenario's default rig) in every campaign
/// direction, compared with the static model of `finger`; nothing is recorded.
pub fn pull_hand(h: &RandomHand, finger: StaticFinger) -> RigHandCheck {
    let mut out = RigHandCheck {
        name: h.name(),
        index: h.index,
        phalanges: h.phalanges(),
        skipped: None,
        directions: Vec::new(),
    };
    let scenario = match finger.scenario_of(h) {
        Ok(s) => s,
        Err(e) => {
            out.skipped = Some(e.to_string());
            return out;
        }
    };
    let request = PullRequest::unrecorded();
    let test = match PullTest::new(&scenario, &request) {
        Ok(t) => t,
        Err(e) => {
            out.skipped = Some(e.to_string());
            return out;
        }
    };
    for angle_deg in CAMPAIGN_DIRECTIONS_DEG {
        let wall = Instant::now();
        let outcome = match test.direction(angle_deg) {
            Ok(r) => RigOutcome::Completed {
                agrees: r.comparison.pass,
                failed: r
                    .comparison
                    .checks
                    .iter()
                    .filter(|c| !c.pass)
                    .map(|c| (c.feature, c.what.clone()))
                    .collect(),
                f_h_n: (r.rig.f_h_n, r.comparison.reference.peak_force_n),
                rms_rel: r.comparison.rms_rel,
                ends: (r.static_curve.end.to_string(), r.rig.end_reason()),
                step_halvings: r.rig.step_halvings,
                u_peak_m: (r.rig.u_peak_m, r.static_curve.u_peak_refined_m),
                static_peak: static_peak(&r.static_curve),
            },
            Err(e) => RigOutcome::Failed {
                kind: failure(&e),
                message: e.to_string(),
            },
        };
        out.directions.push(RigDirection {
            angle_deg,
            outcome,
            wall_s: wall.elapsed().as_secs_f64(),
        });
    }
    out
}

/// The columns of [`RigCampaignReport::csv`].
pub const CAMPAIGN_CSV_HEADER: [&str; 15] = [
    "hand",
    "phalanges",
    "angle_deg",
    "outcome",
    "f_h_rig_n",
    "f_h_static_n",
    "f_h_error_pct",
    "u_peak_rig_mm",
    "u_peak_static_mm",
    "rms_pct",
    "end_static",
    "end_rig",
    "static_peak",
    "step_halvings",
    "failed",
];

/// The pulls of many hands and their figures.
#[derive(Clone, Debug)]
pub struct RigCampaignReport {
    /// The static model compared with.
    pub finger: StaticFinger,
    /// Every hand, in index order.
    pub hands: Vec<RigHandCheck>,
}

/// Pull hands `0..count` of the campaign seeded `seed`, in parallel, compared with the static
/// model of `finger`.
pub fn run_rig_campaign(seed: u64, count: u64, finger: StaticFinger) -> RigCampaignReport {
    let hands = super::random_hands(seed, count);
    RigCampaignReport {
        finger,
        hands: hands.par_iter().map(|h| pull_hand(h, finger)).collect(),
    }
}

/// The campaign's counts.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RigCounts {
    /// Hands pulled (a static grasp of the reference object).
    pub hands: usize,
    /// Pulls tried.
    pub pulls: usize,
    /// Pulls that blew up in the grasp stage.
    pub grasp_blow_ups: usize,
    /// Pulls that blew up while pulled.
    pub pull_blow_ups: usize,
    /// Pulls whose grasp did not settle.
    pub not_settled: usize,
    /// Pulls that failed otherwise.
    pub other_failures: usize,
    /// Pulls that completed.
    pub completed: usize,
    /// Completed pulls whose curve agrees under the default gate.
    pub agree: usize,
    /// Completed pulls with F_h within [`RIG_F_H_TOLERANCE`].
    pub f_h_within: usize,
    /// Completed pulls whose grasp settled only with the step halved.
    pub halved: usize,
}

impl RigCampaignReport {
    /// Every pull with its hand.
    pub fn pulls(&self) -> impl Iterator<Item = (&RigHandCheck, &RigDirection)> {
        self.hands
            .iter()
            .flat_map(|h| h.directions.iter().map(move |d| (h, d)))
    }

    /// The counts.
    pub fn counts(&self) -> RigCounts {
        let mut c = RigCounts {
            hands: self.hands.iter().filter(|h| h.skipped.is_none()).count(),
            ..RigCounts::default()
        };
        for (_, d) in self.pulls() {
            c.pulls += 1;
            match &d.outcome {
                RigOutcome::Failed { kind, .. } => match kind {
                    RigFailure::GraspBlowUp => c.grasp_blow_ups += 1,
                    RigFailure::PullBlowUp => c.pull_blow_ups += 1,
                    RigFailure::NotSettled => c.not_settled += 1,
                    RigFailure::Other => c.other_failures += 1,
                },
                RigOutcome::Completed {
                    agrees,
                    step_halvings,
                    ..
                } => {
                    c.completed += 1;
                    c.halved += (*step_halvings > 0) as usize;
                    c.agree += *agrees as usize;
                    c.f_h_within += d.f_h_error().is_some_and(|e| e <= RIG_F_H_TOLERANCE) as usize;
                }
            }
        }
        c
    }

    /// How many completed pulls failed a check of each feature (a pull counts once per feature).
    pub fn failed_checks(&self) -> Vec<(Feature, usize)> {
        let mut out: Vec<(Feature, usize)> = Vec::new();
        for (_, d) in self.pulls() {
            let RigOutcome::Completed { failed, .. } = &d.outcome else {
                continue;
            };
            let mut seen: Vec<Feature> = failed.iter().map(|f| f.0).collect();
            seen.dedup();
            for f in seen {
                match out.iter_mut().find(|(g, _)| *g == f) {
                    Some(e) => e.1 += 1,
                    None => out.push((f, 1)),
                }
            }
        }
        out
    }

    /// Every pull as a CSV row ([`CAMPAIGN_CSV_HEADER`]): hand, N, W, outcome, both F_h and
    /// where, the error, RMS, both ends, the static peak's contacts and the failed checks; a
    /// failed pull's numbers are empty and its message is the last field. Fields are quoted
    /// where they need it (a stop list has commas).
    pub fn csv(&self) -> String {
        let header = std::iter::once(CAMPAIGN_CSV_HEADER.map(String::from).to_vec());
        let rows = self.pulls().map(|(h, d)| {
            let mut row = vec![
                h.name.clone(),
                h.phalanges.to_string(),
                d.angle_deg.to_string(),
            ];
            match &d.outcome {
                RigOutcome::Completed {
                    agrees,
                    failed,
                    f_h_n,
                    rms_rel,
                    ends,
                    step_halvings,
                    u_peak_m,
                    static_peak,
                } => row.extend([
                    if *agrees { "agrees" } else { "differs" }.to_string(),
                    format!("{:.6}", f_h_n.0),
                    format!("{:.6}", f_h_n.1),
                    format!("{:.4}", 100.0 * (f_h_n.0 - f_h_n.1) / f_h_n.1),
                    format!("{:.3}", 1e3 * u_peak_m.0),
                    format!("{:.3}", 1e3 * u_peak_m.1),
                    format!("{:.4}", 100.0 * rms_rel),
                    ends.0.clone(),
                    ends.1.clone(),
                    static_peak.clone(),
                    step_halvings.to_string(),
                    failed
                        .iter()
                        .map(|f| format!("{:?}", f.0))
                        .collect::<Vec<_>>()
                        .join(" "),
                ]),
                RigOutcome::Failed { kind, message } => {
                    row.push(format!("{kind:?}"));
                    row.resize(CAMPAIGN_CSV_HEADER.len() - 1, String::new());
                    row.push(message.clone());
                }
            }
            row
        });
        let text = crate::record::csv_text(header.chain(rows)).unwrap_or_default();
        String::from_utf8(text).unwrap_or_default()
    }

    /// The figures, the failed checks by name, the failures and the worst F_h, for people.
    pub fn summary(&self) -> String {
        let c = self.counts();
        let mut s = String::new();
        let pct = |a: usize, b: usize| 100.0 * a as f64 / b.max(1) as f64;
        let _ = writeln!(
            s,
            "against the static model of {}: {} hands, {} pulled ({} pulls): {} completed ({:.1} %), {} blow-ups in the grasp and {} in the pull, {} not settled, {} other failures; {} completed with the step halved; {} of {} completed agree ({:.1} %); F_h within {:.0} %: {} of {} ({:.1} %)",
            self.finger.describe(), self.hands.len(), c.hands, c.pulls, c.completed, pct(c.completed, c.pulls),
            c.grasp_blow_ups, c.pull_blow_ups, c.not_settled, c.other_failures, c.halved, c.agree, c.completed,
            pct(c.agree, c.completed), 100.0 * RIG_F_H_TOLERANCE, c.f_h_within, c.completed,
            pct(c.f_h_within, c.completed)
        );
        for (feature, n) in self.failed_checks() {
            let _ = writeln!(s, "  failed check {feature:?}: {n} pulls");
        }
        for (h, d) in self.pulls() {
            if let RigOutcome::Failed { message, .. } = &d.outcome {
                let _ = writeln!(
                    s,
                    "  {} (N = {}) W = {}°: {message}",
                    h.name, h.phalanges, d.angle_deg
                );
            }
        }
        let mut worst: Vec<_> = self.pulls().filter(|(_, d)| !d.agrees()).collect();
        worst.retain(|(_, d)| d.f_h_error().is_some());
        worst.sort_by(|a, b| {
            let e = |d: &RigDirection| d.f_h_error().unwrap_or(0.0);
            e(b.1).total_cmp(&e(a.1))
        });
        for (h, d) in worst.iter().take(20) {
            if let RigOutcome::Completed {
                failed,
                f_h_n,
                rms_rel,
                ends,
                ..
            } = &d.outcome
            {
                let _ = writeln!(
                    s,
                    "  {} (N = {}) W = {}°: rig {:.4} N, static {:.4} N ({:+.2} %), RMS {:.2} %, ends {}/{}; failed: {}",
                    h.name, h.phalanges, d.angle_deg, f_h_n.0, f_h_n.1,
                    100.0 * (f_h_n.0 - f_h_n.1) / f_h_n.1, 100.0 * rms_rel, ends.0, ends.1,
                    failed.iter().map(|f| f.1.as_str()).collect::<Vec<_>>().join("; ")
                );
            }
        }
        s
    }
}
