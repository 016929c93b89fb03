//! The rig's data acquisition: load-cell samples averaged over the simulation steps between two
//! DAQ ticks (as a DAQ's anti-alias filter would), and which phalanges count as touching (with
//! hysteresis, so that solver noise on a vanishing force gives one contact change, not a flicker).

use super::build::PhalanxContact;
use crate::model::{ContactSet, Contacts, Stops};

/// Sums of the per-step readings since the last sample.
#[derive(Clone, Copy, Debug, Default)]
pub struct Daq {
    t_s: f64,
    u_m: f64,
    v_m: f64,
    force_u_n: f64,
    force_v_n: f64,
    steps: usize,
}

/// One sample: the means of the readings over its steps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DaqMean {
    /// Time since the pull started (s).
    pub t_s: f64,
    /// Commanded carriage travel along e_u (m).
    pub u_m: f64,
    /// The object's free displacement along e_v (m).
    pub v_m: f64,
    /// Load cell along e_u (N).
    pub force_u_n: f64,
    /// Load cell along e_v (N).
    pub force_v_n: f64,
}

impl Daq {
    /// Add one step's readings.
    pub fn add(&mut self, r: DaqMean) {
        self.t_s += r.t_s;
        self.u_m += r.u_m;
        self.v_m += r.v_m;
        self.force_u_n += r.force_u_n;
        self.force_v_n += r.force_v_n;
        self.steps += 1;
    }

    /// The mean of the readings since the last call, and start again; `None` with no readings.
    pub fn take(&mut self) -> Option<DaqMean> {
        if self.steps == 0 {
            return None;
        }
        let m = self.steps as f64;
        let mean = DaqMean {
            t_s: self.t_s / m,
            u_m: self.u_m / m,
            v_m: self.v_m / m,
            force_u_n: self.force_u_n / m,
            force_v_n: self.force_v_n / m,
        };
        *self = Daq::default();
        Some(mean)
    }
}

/// Which phalanges touch the object, `[left, right][phalanx]`, with hysteresis: a phalanx starts
/// touching above `on_n` and stops below `off_n`. The same for the joints' stops (on the joint
/// angles: the stop reaction of rapier's limit constraint alternates between substeps as the
/// joint bounces on it) and the cables (slack at zero tension, taut again above a threshold).
#[derive(Clone, Debug, PartialEq)]
pub struct Touch {
    /// Start-touching threshold (N).
    pub on_n: f64,
    /// Stop-touching threshold (N), below `on_n`.
    pub off_n: f64,
    /// The current flags.
    pub touching: [Vec<bool>; 2],
    /// Distance from a stop within which a joint counts as on it, and beyond which it leaves
    /// it (rad).
    pub stop_on_off_rad: (f64, f64),
    /// The joints on stops.
    pub stops: [Stops; 2],
    /// Tension above which a slack cable counts as taut again (N).
    pub taut_n: f64,
    /// The slack cables.
    pub slack: [bool; 2],
    /// Whether the palm pushes on the object, with the phalanges' thresholds.
    pub palm: bool,
}

impl Touch {
    /// The flags of `contacts` read fresh: every phalanx above `on_n` touches.
    pub fn new(on_n: f64, off_n: f64, contacts: &[Vec<PhalanxContact>]) -> Touch {
        let touching = [0, 1].map(|f| contacts[f].iter().map(|c| c.force_n > on_n).collect());
        Touch {
            on_n,
            off_n,
            touching,
            stop_on_off_rad: (0.0, 0.0),
            stops: [Stops::NONE; 2],
            taut_n: 0.0,
            slack: [false; 2],
            palm: false,
        }
    }

    /// The same with thresholds for the joints: a joint counts as on a stop within `on_rad` of
    /// it (or past it: the rig's stops yield a little under load), and leaves it beyond
    /// `off_rad`; a slack cable is taut again above `taut_n` (N).
    pub fn with_joint_thresholds(self, on_rad: f64, off_rad: f64, taut_n: f64) -> Touch {
        Touch {
            stop_on_off_rad: (on_rad, off_rad),
            taut_n,
            ..self
        }
    }

    /// Update the stops from the joint angles (`[left, right][joint]`, flexion positive) against
    /// the joints' `[min, max]` stops, and the slack flags from the cable tensions.
    pub fn update_joints(
        &mut self,
        angles_rad: [&[f64]; 2],
        limits: &[[f64; 2]],
        tensions_n: [f64; 2],
    ) {
        let (on, off) = self.stop_on_off_rad;
        for f in 0..2 {
            let st = &mut self.stops[f];
            for (j, (&th, &[lo, hi])) in angles_rad[f].iter().zip(limits).enumerate() {
                let bit = 1u32 << j;
                let band = |was: bool| if was { off } else { on };
                let at_lo = th - lo < band(st.at_min.contains(j));
                let at_hi = hi - th < band(st.at_max.contains(j));
                st.at_min.0 = (st.at_min.0 & !bit) | if at_lo { bit } else { 0 };
                st.at_max.0 = (st.at_max.0 & !bit) | if at_hi && !at_lo { bit } else { 0 };
            }
            self.slack[f] = if self.slack[f] {
                tensions_n[f] <= self.taut_n
            } else {
                tensions_n[f] <= 0.0
            };
        }
    }

    /// Update the flags from new contact forces.
    pub fn update(&mut self, contacts: &[Vec<PhalanxContact>]) {
        for (flags, side) in self.touching.iter_mut().zip(contacts) {
            for (was, c) in flags.iter_mut().zip(side) {
                *was = if *was {
                    c.force_n > self.off_n
                } else {
                    c.force_n > self.on_n
                };
            }
        }
    }

    /// Update the palm's flag from its force on the object (N), with the phalanges' hysteresis.
    pub fn update_palm(&mut self, force_n: f64) {
        self.palm = force_n > if self.palm { self.off_n } else { self.on_n };
    }

    /// The touching phalanges, the joints on stops and the slack cables; `palm` when the palm
    /// pushes on the object.
    pub fn contacts(&self, palm: bool) -> Contacts {
        touching_contacts(&self.touching, palm).with_joints(self.stops, self.slack)
    }

    /// Whether any phalanx touches.
    pub fn any(&self) -> bool {
        self.touching.iter().flatten().any(|&b| b)
    }
}

/// The contacts of `[left, right]` touching flags.
pub fn touching_contacts(touching: &[Vec<bool>; 2], palm: bool) -> Contacts {
    Contacts::new(
        touching[0].len(),
        ContactSet::from_flags(&touching[0]),
        ContactSet::from_flags(&touching[1]),
        palm,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sample_is_the_mean_of_its_steps() {
        let mut d = Daq::default();
        assert!(d.take().is_none());
        for k in 1..=4 {
            let x = k as f64;
            d.add(DaqMean {
                t_s: x,
                u_m: 2.0 * x,
                v_m: -x,
                force_u_n: 10.0 * x,
                force_v_n: 0.5,
            });
        }
        let m = d.take().unwrap();
        assert_eq!(
            (m.t_s, m.u_m, m.v_m, m.force_u_n, m.force_v_n),
            (2.5, 5.0, -2.5, 25.0, 0.5)
        );
        assert!(d.take().is_none(), "taking starts a new sample");
    }

    #[test]
    fn touching_has_hysteresis() {
        let c = |f: f64| {
            vec![
                vec![PhalanxContact {
                    force_n: f,
                    ..Default::default()
                }],
                vec![PhalanxContact::default()],
            ]
        };
        let mut t = Touch::new(2.0, 1.0, &c(1.5));
        assert!(
            !t.any(),
            "between the thresholds a new contact does not start"
        );
        t.update(&c(2.5));
        assert!(t.any());
        t.update(&c(1.5));
        assert!(t.any(), "between the thresholds a contact holds");
        t.update(&c(0.5));
        assert!(!t.any());
        assert_eq!(t.contacts(true).to_string(), "L/R/P");
    }
}
