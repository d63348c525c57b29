//! The filtered channels of one model: which coordinates' accelerations are filtered (and the
//! housing sensor's signal, the last channel, when there is one), the design for the current
//! communication step (redesigned when the step's substep count
//! changes) and the undo of a diverged step. The stepping loop calls `begin` once per
//! communication step, `push` after each substep's force evaluation, `abort` when the step
//! diverged.

use super::antialias::{self, Design, DesignError};
use super::decimator::{Decimator, DecimatorState, HistoryError, Undo};
use super::housing::HousingSensor;

#[derive(Debug, Clone)]
pub struct FilterBank {
    /// Coordinates whose accelerations are filtered, one channel each.
    coordinates: Vec<usize>,
    housing: Option<HousingSensor>,
    decimator: Option<Decimator>,
    undo: Undo,
    held: Vec<f64>,
}

impl FilterBank {
    pub fn new(coordinates: Vec<usize>, housing: Option<HousingSensor>) -> FilterBank {
        let held = vec![0.0; coordinates.len() + usize::from(housing.is_some())];
        FilterBank {
            coordinates,
            housing,
            decimator: None,
            undo: Undo::default(),
            held,
        }
    }

    /// The substeps a step that needs `n` takes (`antialias::substeps_for`).
    pub fn substeps_for(n: usize) -> usize {
        antialias::substeps_for(n)
    }

    fn channels(&self) -> usize {
        self.held.len()
    }

    /// The housing sensor, to move it.
    pub fn housing_mut(&mut self) -> Option<&mut HousingSensor> {
        self.housing.as_mut()
    }

    /// The housing signal for positions `q` and spring forces `f` (point value).
    pub fn housing_sample(&self, q: &[f64], f: &[f64]) -> Option<f64> {
        self.housing.as_ref().map(|h| h.sample(q, f))
    }

    /// The design in use (after the first step).
    pub fn design(&self) -> Option<&Design> {
        self.decimator.as_ref().map(|d| &d.design)
    }

    /// Readies the filter for a step of `substeps` substeps: designs it if the count changed,
    /// and restarts a history of another count from the signals held (the accelerations `a`,
    /// positions `q` and spring forces `f` of the state at the start of the step); keeps what
    /// the step will change, for `abort`.
    pub fn begin(
        &mut self,
        st: &mut DecimatorState,
        substeps: usize,
        (a, q, f): (&[f64], &[f64], &[f64]),
    ) -> Result<(), DesignError> {
        if self.design().map(|d| d.substeps) != Some(substeps) {
            let design = Design::for_substeps(substeps)?;
            self.decimator = Some(Decimator::new(design, self.channels()));
        }
        let dec = self.decimator.as_ref().expect("designed above");
        dec.save(st, &mut self.undo);
        if st.substeps != substeps || st.channels != self.held.len() {
            for (h, &i) in self.held.iter_mut().zip(&self.coordinates) {
                *h = a[i];
            }
            if let Some(housing) = &self.housing {
                self.held[self.coordinates.len()] = housing.sample(q, f);
            }
            dec.start(st, &self.held);
        }
        Ok(())
    }

    /// One substep's accelerations `a`, positions `q` and spring forces `f`.
    #[inline]
    pub fn push(&self, st: &mut DecimatorState, a: &[f64], q: &[f64], f: &[f64]) {
        if let Some(dec) = &self.decimator {
            let n = self.coordinates.len();
            let housing = self.housing.as_ref().map_or(0.0, |h| h.sample(q, f));
            dec.push(st, |c| {
                if c < n {
                    a[self.coordinates[c]]
                } else {
                    housing
                }
            });
        }
    }

    /// Undoes the step since `begin`.
    pub fn abort(&self, st: &mut DecimatorState) {
        if let Some(dec) = &self.decimator {
            dec.restore(st, &self.undo);
        }
    }

    /// The filtered value of each coordinate's channel at the last communication point, and
    /// the housing channel's.
    pub fn outputs(&self, st: &DecimatorState, out: &mut [f64], housing: &mut f64) {
        if let Some(dec) = &self.decimator {
            if st.substeps == dec.design.substeps {
                for (c, o) in out.iter_mut().enumerate().take(self.coordinates.len()) {
                    *o = dec.output(st, c);
                }
                if self.housing.is_some() {
                    *housing = dec.output(st, self.coordinates.len());
                }
            }
        }
    }

    /// Whether a history fits this bank (any count of substeps: a fresh bank designs for it).
    pub fn check(&self, st: &DecimatorState) -> Result<(), HistoryError> {
        if st.substeps == 0 {
            return Ok(());
        }
        let design = Design::for_substeps(st.substeps)?;
        if design.substeps != st.substeps {
            return Err(HistoryError::NoSuchStep {
                substeps: st.substeps,
            });
        }
        Decimator::new(design, self.channels()).check(st)
    }
}
