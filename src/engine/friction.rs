//! F_h against the friction coefficient μ: the rig's pull of a scenario under Coulomb friction at
//! each μ and direction (in parallel), beside the frictionless static model's F_h. Friction can
//! only help the fingers hold (section 2), so F_h should not fall as μ grows; the table says
//! where it does.

use crate::model::{ContactModel, Scenario};
use crate::rig::{run_pull, NoSink, PullSetup, RigError};
use crate::statics::{find_grasp, hold_curve, HoldOptions, NoGrasp, StaticModel};
use rayon::prelude::*;

/// The friction coefficients of `handrig friction`'s table by default.
pub const DEFAULT_MUS: [f64; 5] = [0.0, 0.1, 0.2, 0.3, 0.5];

/// One pull at one μ.
#[derive(Clone, Debug, serde::Serialize)]
pub struct FrictionPull {
    /// W (degrees).
    pub angle_deg: f64,
    /// μ on the phalanges (and the palm, unless the scenario sets the palm's).
    pub mu: f64,
    /// The rig's F_h (N).
    pub f_h_n: f64,
    /// Where it is (mm).
    pub u_peak_mm: f64,
    /// Why the rig's quasi-static part ended.
    pub end: String,
    /// Where the object settled in the grasp (mm).
    pub grasp_mm: [f64; 2],
    /// The touching phalanges there.
    pub grasp_contacts: String,
}

/// One direction's row: its pulls in the order of μ.
#[derive(Clone, Debug, serde::Serialize)]
pub struct FrictionRow {
    /// W (degrees).
    pub angle_deg: f64,
    /// The frictionless static model's refined F_h (N).
    pub static_f_h_n: f64,
    /// The pulls, μ ascending.
    pub pulls: Vec<FrictionPull>,
}

impl FrictionRow {
    /// The first μ step at which F_h falls by more than `tolerance_rel` of the smaller μ's F_h:
    /// (μ before, μ after, F_h before, F_h after).
    pub fn first_fall(&self, tolerance_rel: f64) -> Option<(f64, f64, f64, f64)> {
        self.pulls.windows(2).find_map(|w| {
            (w[1].f_h_n < w[0].f_h_n * (1.0 - tolerance_rel))
                .then_some((w[0].mu, w[1].mu, w[0].f_h_n, w[1].f_h_n))
        })
    }
}

/// Why the study failed.
#[derive(Debug, thiserror::Error)]
pub enum FrictionStudyError {
    /// The static model has no grasp to draw the reference from.
    #[error("scenario `{scenario}`: the static model has no stable grasp ({reason})")]
    NoStaticGrasp {
        /// The scenario's name.
        scenario: String,
        /// Why.
        reason: NoGrasp,
    },
    /// A pull failed.
    #[error("μ = {mu}, W = {angle_deg}°: {error}")]
    Rig {
        /// μ of the failed pull.
        mu: f64,
        /// Its direction (degrees).
        angle_deg: f64,
        /// The rig's error.
        error: RigError,
    },
}

/// The rig's F_h at each μ of `mus` (ascending) and each of `directions_deg`, under the Coulomb
/// contact model with the scenario's other settings.
pub fn f_h_against_mu(
    s: &Scenario,
    mus: &[f64],
    directions_deg: &[f64],
) -> Result<Vec<FrictionRow>, FrictionStudyError> {
    let model = StaticModel::new(&s.hand, s.object_radius_m);
    let grasp = find_grasp(&model).map_err(|reason| FrictionStudyError::NoStaticGrasp {
        scenario: s.name.clone(),
        reason,
    })?;
    let jobs: Vec<(f64, f64)> = directions_deg
        .iter()
        .flat_map(|&w| mus.iter().map(move |&mu| (w, mu)))
        .collect();
    let pulls = jobs
        .par_iter()
        .map(|&(w, mu)| pull_at(s, w, mu))
        .collect::<Result<Vec<_>, _>>()?;
    let opts = HoldOptions {
        max_travel_m: s.pull.max_travel_m,
        ..HoldOptions::default()
    };
    Ok(directions_deg
        .iter()
        .map(|&w| FrictionRow {
            angle_deg: w,
            static_f_h_n: hold_curve(&model, &grasp, w.to_radians(), &opts).f_h_refined_n,
            pulls: pulls.iter().filter(|p| p.angle_deg == w).cloned().collect(),
        })
        .collect())
}

fn pull_at(s: &Scenario, angle_deg: f64, mu: f64) -> Result<FrictionPull, FrictionStudyError> {
    let mut spec = s.rig.clone();
    spec.contact_model = ContactModel::Coulomb;
    spec.friction_coefficient = mu;
    let setup = PullSetup::new(
        &s.name,
        &s.hand,
        s.object_radius_m,
        &s.pull,
        angle_deg.to_radians(),
    );
    let run = run_pull(&setup, &spec, &mut NoSink).map_err(|error| FrictionStudyError::Rig {
        mu,
        angle_deg,
        error,
    })?;
    Ok(FrictionPull {
        angle_deg,
        mu,
        f_h_n: run.f_h_n,
        u_peak_mm: run.u_peak_m * 1e3,
        end: run.end_reason(),
        grasp_mm: [run.equilibrium.x * 1e3, run.equilibrium.y * 1e3],
        grasp_contacts: run.grasp_contacts.to_string(),
    })
}
