//! The static model checked on random hands against the independent reference
//! ([`super::reference`]): grasp existence at several radii, r_min and r_max on the 1 mm grid,
//! F_h in three directions, and that the default stops hide no grasp the wide stops find.

use super::hands::RandomHand;
use super::reference::{ReferenceError, ReferenceGrasp, ReferenceModel};
use crate::statics::analysis::grasp_and_hold;
use crate::statics::{find_grasp, StaticModel};
use rayon::prelude::*;
use std::fmt::Write as _;

/// The pull directions of a campaign's curves (degrees).
pub const CAMPAIGN_DIRECTIONS_DEG: [f64; 3] = [30.0, 60.0, 90.0];

/// F_h agrees when the production's refined F_h is within this fraction of the reference's.
pub const F_H_TOLERANCE: f64 = 0.005;

/// Random radii probed per hand besides the reference radius and the range's edges.
const RANDOM_PROBES: usize = 4;

/// Grasp existence at one radius in both models.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RadiusProbe {
    /// The radius (mm).
    pub r_mm: f64,
    /// Whether the static model has a stable grasp there.
    pub production: bool,
    /// Whether the reference has one.
    pub reference: bool,
}

/// F_h in one direction in both models.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DirectionCheck {
    /// W (degrees).
    pub angle_deg: f64,
    /// The static model's refined F_h (N) and where its curve ends (mm).
    pub production_n: f64,
    /// Where the static model's curve ends (mm).
    pub production_end_mm: f64,
    /// The reference's refined F_h (N).
    pub reference_n: f64,
    /// Where the reference's curve ends (mm).
    pub reference_end_mm: f64,
}

impl DirectionCheck {
    /// |F_h − F_h,ref| / F_h,ref.
    pub fn relative_error(&self) -> f64 {
        (self.production_n - self.reference_n).abs() / self.reference_n.abs().max(1e-12)
    }

    /// Within [`F_H_TOLERANCE`].
    pub fn agrees(&self) -> bool {
        self.relative_error() <= F_H_TOLERANCE
    }
}

/// One hand's checks.
#[derive(Clone, Debug)]
pub struct HandCheck {
    /// The hand's name (`random-<seed>-<index>`) and N.
    pub name: String,
    /// N.
    pub phalanges: usize,
    /// The static model's r_min and r_max over the whole grid (mm), with the wide stops.
    pub range_mm: Option<(f64, f64)>,
    /// Every radius probed: the reference radius, the range's edges and their neighbours
    /// outside it, and random radii of the domain.
    pub probes: Vec<RadiusProbe>,
    /// F_h per direction when both models grasp the reference object.
    pub directions: Vec<DirectionCheck>,
    /// Whether the default stops keep the grasp of the reference object that the wide stops
    /// find with every joint inside the default stops; `None` when that grasp does not exist or
    /// has a joint outside them.
    pub default_stops_keep_grasp: Option<bool>,
    /// Why the reference could not check the hand.
    pub skipped: Option<ReferenceError>,
}

impl HandCheck {
    /// Probes where the two models disagree on grasp existence.
    pub fn existence_disagreements(&self) -> impl Iterator<Item = &RadiusProbe> {
        self.probes.iter().filter(|p| p.production != p.reference)
    }

    /// Whether r_min is exact on the grid: graspable in the reference, and the radius below it
    /// not (or outside the domain).
    pub fn r_min_exact(&self) -> Option<bool> {
        let (lo, _) = self.range_mm?;
        Some(self.edge_holds(lo, lo - 1.0))
    }

    /// Whether r_max is exact on the grid.
    pub fn r_max_exact(&self) -> Option<bool> {
        let (_, hi) = self.range_mm?;
        Some(self.edge_holds(hi, hi + 1.0))
    }

    fn edge_holds(&self, inside: f64, outside: f64) -> bool {
        let at = |r: f64| self.probes.iter().find(|p| (p.r_mm - r).abs() < 1e-9);
        at(inside).is_some_and(|p| p.reference) && at(outside).is_none_or(|p| !p.reference)
    }
}

/// Check one random hand against the reference.
pub fn check_hand(h: &RandomHand) -> HandCheck {
    let hand = h.hand_without_stops();
    let mut out = HandCheck {
        name: h.name(),
        phalanges: h.phalanges(),
        range_mm: None,
        probes: Vec::new(),
        directions: Vec::new(),
        default_stops_keep_grasp: None,
        skipped: None,
    };
    let scenario = match h.scenario(true) {
        Ok(s) => s,
        Err(_) => return out,
    };
    let found = grasp_and_hold(&scenario, &CAMPAIGN_DIRECTIONS_DEG);
    let radii = &found.radii;
    out.range_mm = radii
        .r_min_m
        .zip(radii.r_max_m)
        .map(|(a, b)| (mm(a), mm(b)));
    let grid_mm: Vec<f64> = radii.radii_m.iter().map(|&r| mm(r)).collect();
    let production = |r_mm: f64| {
        grid_mm
            .iter()
            .position(|&g| (g - r_mm).abs() < 1e-9)
            .map(|i| radii.outcomes[i].is_ok())
    };
    // The reference object's model and grasps serve its probe and its hold curves.
    let model = match ReferenceModel::new(&hand, h.reference_radius_mm * 1e-3) {
        Ok(m) => m,
        Err(e) => {
            out.skipped = Some(e);
            return out;
        }
    };
    let grasps = model.grasps();
    let probes = probe_radii(h, &grid_mm, out.range_mm);
    let reference: Result<Vec<bool>, ReferenceError> = probes
        .par_iter()
        .map(|&r| match r == h.reference_radius_mm {
            true => Ok(!grasps.is_empty()),
            false => Ok(ReferenceModel::new(&hand, r * 1e-3)?.graspable()),
        })
        .collect();
    let reference = match reference {
        Ok(r) => r,
        Err(e) => {
            out.skipped = Some(e);
            return out;
        }
    };
    out.probes = probes
        .iter()
        .zip(reference)
        .filter_map(|(&r_mm, reference)| {
            Some(RadiusProbe {
                r_mm,
                production: production(r_mm)?,
                reference,
            })
        })
        .collect();
    out.directions = directions(&model, grasps.first(), &found.hold);
    out.default_stops_keep_grasp = default_stops_keep_grasp(h, &found.grasp);
    out
}

fn mm(m: f64) -> f64 {
    crate::math::tidy(m * 1e3)
}

/// The radii to probe (mm): the reference radius, r_min and r_max with their outer
/// neighbours, and [`RANDOM_PROBES`] radii of the grid drawn from the hand's own stream.
fn probe_radii(h: &RandomHand, grid_mm: &[f64], range: Option<(f64, f64)>) -> Vec<f64> {
    let mut probes = vec![h.reference_radius_mm];
    if let Some((lo, hi)) = range {
        probes.extend([lo - 1.0, lo, hi, hi + 1.0]);
    }
    let mut state = h.seed ^ h.index.wrapping_mul(0x9e37_79b9_7f4a_7c15);
    for _ in 0..RANDOM_PROBES {
        // SplitMix64: a fixed sequence per hand.
        state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        if !grid_mm.is_empty() {
            probes.push(grid_mm[(z % grid_mm.len() as u64) as usize]);
        }
    }
    probes.retain(|&r| grid_mm.iter().any(|&g| (g - r).abs() < 1e-9));
    probes.sort_by(f64::total_cmp);
    probes.dedup();
    probes
}

/// F_h in [`CAMPAIGN_DIRECTIONS_DEG`] from both models' grasps of the reference object.
fn directions(
    model: &ReferenceModel,
    grasp: Option<&ReferenceGrasp>,
    hold: &Option<crate::statics::HoldSummary>,
) -> Vec<DirectionCheck> {
    let (Some(hold), Some(grasp)) = (hold, grasp) else {
        return Vec::new();
    };
    hold.curves
        .par_iter()
        .map(|c| {
            let r = model.hold(grasp, c.angle_rad);
            DirectionCheck {
                angle_deg: crate::math::tidy(c.angle_rad.to_degrees()),
                production_n: c.f_h_refined_n,
                production_end_mm: mm(c.u_end_m),
                reference_n: r.f_h_n,
                reference_end_mm: mm(r.end_u_m),
            }
        })
        .collect()
}

/// Whether the default stops keep the wide stops' grasp of the reference object when its joints
/// all lie inside the default stops.
fn default_stops_keep_grasp(h: &RandomHand, wide: &crate::statics::GraspOutcome) -> Option<bool> {
    let g = wide.as_ref().ok()?;
    let hand = h.hand();
    let inside = (0..hand.phalanges()).all(|j| {
        let (th, joint) = (g.state.right.theta[j], &hand.joints[j]);
        th > joint.min_rad && th < joint.max_rad
    });
    if !inside {
        return None;
    }
    let model = StaticModel::new(&hand, h.reference_radius_mm * 1e-3);
    Some(find_grasp(&model).is_ok())
}

/// The checks of many hands and their figures.
#[derive(Clone, Debug)]
pub struct CampaignReport {
    /// Every hand's checks, in index order.
    pub hands: Vec<HandCheck>,
}

/// Check hands `0..count` of the campaign seeded `seed`, in parallel.
pub fn run_campaign(seed: u64, count: u64) -> CampaignReport {
    let hands: Vec<RandomHand> = super::random_hands(seed, count);
    CampaignReport {
        hands: hands.par_iter().map(check_hand).collect(),
    }
}

impl CampaignReport {
    /// (probes, disagreeing probes).
    pub fn existence(&self) -> (usize, usize) {
        let all = self.hands.iter().map(|h| h.probes.len()).sum();
        let bad = self
            .hands
            .iter()
            .map(|h| h.existence_disagreements().count())
            .sum();
        (all, bad)
    }

    /// (edges checked, edges not exact) over r_min and r_max.
    pub fn edges(&self) -> (usize, usize) {
        let edges = self
            .hands
            .iter()
            .flat_map(|h| [h.r_min_exact(), h.r_max_exact()])
            .flatten();
        edges.fold((0, 0), |(n, bad), ok| (n + 1, bad + !ok as usize))
    }

    /// (curves compared, curves within [`F_H_TOLERANCE`]).
    pub fn f_h(&self) -> (usize, usize) {
        let curves = self.hands.iter().flat_map(|h| &h.directions);
        curves.fold((0, 0), |(n, ok), d| (n + 1, ok + d.agrees() as usize))
    }

    /// (grasps inside the default stops, kept by them).
    pub fn default_stops(&self) -> (usize, usize) {
        let kept = self.hands.iter().filter_map(|h| h.default_stops_keep_grasp);
        kept.fold((0, 0), |(n, ok), k| (n + 1, ok + k as usize))
    }

    /// The figures and the worst cases, for people.
    pub fn summary(&self) -> String {
        let mut s = String::new();
        let (probes, bad_probes) = self.existence();
        let (edges, bad_edges) = self.edges();
        let (curves, good_curves) = self.f_h();
        let (stops, kept) = self.default_stops();
        let grasping = self.hands.iter().filter(|h| h.range_mm.is_some()).count();
        let _ = writeln!(
            s,
            "{} hands ({grasping} grasp some radius); grasp existence: {bad_probes} of {probes} probes disagree; r_min/r_max: {bad_edges} of {edges} edges not exact; F_h within {:.1} %: {good_curves} of {curves} curves; default stops keep {kept} of {stops} grasps",
            self.hands.len(),
            100.0 * F_H_TOLERANCE
        );
        for h in &self.hands {
            for p in h.existence_disagreements() {
                let _ = writeln!(
                    s,
                    "  existence {} r = {} mm: static {}, reference {}",
                    h.name, p.r_mm, p.production, p.reference
                );
            }
            for (edge, ok) in [("r_min", h.r_min_exact()), ("r_max", h.r_max_exact())] {
                if ok == Some(false) {
                    let _ = writeln!(s, "  {edge} {} range {:?} mm", h.name, h.range_mm);
                }
            }
            if h.default_stops_keep_grasp == Some(false) {
                let _ = writeln!(s, "  default stops lose the grasp of {}", h.name);
            }
        }
        let mut worst: Vec<(&HandCheck, &DirectionCheck)> = self
            .hands
            .iter()
            .flat_map(|h| h.directions.iter().map(move |d| (h, d)))
            .filter(|(_, d)| !d.agrees())
            .collect();
        worst.sort_by(|a, b| b.1.relative_error().total_cmp(&a.1.relative_error()));
        for (h, d) in worst.iter().take(12) {
            let _ = writeln!(
                s,
                "  F_h {} (N = {}) W = {}°: static {:.4} N (ends {:.1} mm), reference {:.4} N (ends {:.1} mm), {:+.2} %",
                h.name,
                h.phalanges,
                d.angle_deg,
                d.production_n,
                d.production_end_mm,
                d.reference_n,
                d.reference_end_mm,
                100.0 * (d.production_n - d.reference_n) / d.reference_n
            );
        }
        s
    }
}
