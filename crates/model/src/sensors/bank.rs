//! The filtered channels of one model: which coordinates' accelerations are filtered, the
//! design for the current communication step (redesigned when the step's substep count
//! changes) and the undo of a diverged step. The stepping loop calls `begin` once per
//! communication step, `push` after each substep's force evaluation, `abort` when the step
//! diverged.

use super::antialias::{self, Design, DesignError};
use super::decimator::{Decimator, DecimatorState, Undo};

#[derive(Debug, Clone)]
pub struct FilterBank {
    /// Coordinates whose accelerations are filtered, one channel each.
    coordinates: Vec<usize>,
    decimator: Option<Decimator>,
    undo: Undo,
    held: Vec<f64>,
}

impl FilterBank {
    pub fn new(coordinates: Vec<usize>) -> FilterBank {
        let held = vec![0.0; coordinates.len()];
        FilterBank {
            coordinates,
            decimator: None,
            undo: Undo::default(),
            held,
        }
    }

    /// The substeps a step that needs `n` takes (`antialias::substeps_for`).
    pub fn substeps_for(n: usize) -> usize {
        antialias::substeps_for(n)
    }

    /// The design in use (after the first step).
    pub fn design(&self) -> Option<&Design> {
        self.decimator.as_ref().map(|d| &d.design)
    }

    /// Readies the filter for a step of `substeps` substeps: designs it if the count changed,
    /// and restarts a history of another count from the accelerations `a` held (the state's,
    /// at the start of the step); keeps what the step will change, for `abort`.
    pub fn begin(
        &mut self,
        st: &mut DecimatorState,
        substeps: usize,
        a: &[f64],
    ) -> Result<(), DesignError> {
        if self.design().map(|d| d.substeps) != Some(substeps) {
            let design = Design::for_substeps(substeps)?;
            self.decimator = Some(Decimator::new(design, self.coordinates.len()));
        }
        let dec = self.decimator.as_ref().expect("designed above");
        dec.save(st, &mut self.undo);
        if st.substeps != substeps {
            for (h, &i) in self.held.iter_mut().zip(&self.coordinates) {
                *h = a[i];
            }
            dec.start(st, &self.held);
        }
        Ok(())
    }

    /// One substep's accelerations.
    #[inline]
    pub fn push(&self, st: &mut DecimatorState, a: &[f64]) {
        if let Some(dec) = &self.decimator {
            dec.push(st, |c| a[self.coordinates[c]]);
        }
    }

    /// Undoes the step since `begin`.
    pub fn abort(&self, st: &mut DecimatorState) {
        if let Some(dec) = &self.decimator {
            dec.restore(st, &self.undo);
        }
    }

    /// The filtered value of each channel at the last communication point.
    pub fn outputs(&self, st: &DecimatorState, out: &mut [f64]) {
        if let Some(dec) = &self.decimator {
            if st.substeps == dec.design.substeps {
                for (c, o) in out.iter_mut().enumerate().take(self.coordinates.len()) {
                    *o = dec.output(st, c);
                }
            }
        }
    }

    /// Whether a history fits this bank (any count of substeps: a fresh bank designs for it).
    pub fn check(&self, st: &DecimatorState) -> Result<(), String> {
        if st.substeps == 0 {
            return Ok(());
        }
        let design = Design::for_substeps(st.substeps).map_err(|e| e.to_string())?;
        if design.substeps != st.substeps {
            return Err(format!(
                "its anti-alias filter history is for {} internal steps per communication step, \
                 which no step takes",
                st.substeps
            ));
        }
        Decimator::new(design, self.coordinates.len()).check(st)
    }
}
