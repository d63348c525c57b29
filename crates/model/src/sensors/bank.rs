//! The filtered channels of one model: which coordinates' accelerations are filtered (and the
//! housing sensors' signals, one per stage after them), the design for the current
//! communication step (redesigned when the step's substep count
//! changes) and the undo of a diverged step. The stepping loop calls `begin` once per
//! communication step, `push` after each substep's force evaluation, `abort` when the step
//! diverged.

use super::antialias::{self, Design, DesignError};
use super::decimator::{Decimator, DecimatorState, HistoryError, Undo, LANES};
use super::housing::{HousingSensor, Window};

#[derive(Debug, Clone)]
pub struct FilterBank {
    /// Coordinates whose accelerations are filtered, one channel each.
    coordinates: Vec<usize>,
    /// One housing sensor per stage, stage 1 first (channels after the coordinates').
    housing: Vec<HousingSensor>,
    decimator: Option<Decimator>,
    undo: Undo,
    held: Vec<f64>,
    /// Each housing sensor's window base, made the window at the step's start by `begin` (a
    /// function of the state's carrier angle and the sensor angle alone, so a restored run
    /// computes the same one; `housing_samples` leaves it at the step's end, where the next
    /// step starts).
    windows: Vec<Window>,
    /// One substep's samples, channel by channel, padded with zeros to whole groups of `LANES`
    /// (`Decimator::push`).
    samples: Vec<f64>,
}

impl FilterBank {
    pub fn new(coordinates: Vec<usize>, housing: Vec<HousingSensor>) -> FilterBank {
        let held = vec![0.0; coordinates.len() + housing.len()];
        FilterBank {
            windows: vec![Window::default(); housing.len()],
            samples: vec![0.0; held.len().div_ceil(LANES) * LANES],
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

    /// The housing sensor of stage `stage` (0: stage 1), to move it.
    pub fn housing_mut(&mut self, stage: usize) -> Option<&mut HousingSensor> {
        self.housing.get_mut(stage)
    }

    /// The housing signals for positions `q` and spring forces `f` (point values), one per
    /// stage, into `out`.
    pub fn housing_samples(&mut self, q: &[f64], f: &[f64], out: &mut [f64]) {
        // Keeps each window at these positions: the end of a step, where the next one starts.
        for ((o, h), w) in out.iter_mut().zip(&self.housing).zip(&mut self.windows) {
            *o = h.sample_at(w, q, f);
        }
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
            let n = self.coordinates.len();
            for (h, housing) in self.held[n..].iter_mut().zip(&self.housing) {
                *h = housing.sample(q, f);
            }
            dec.start(st, &self.held);
        }
        for (w, housing) in self.windows.iter_mut().zip(&self.housing) {
            housing.window_at(w, q);
        }
        Ok(())
    }

    /// One substep's accelerations `a`, positions `q` and spring forces `f`.
    #[inline]
    pub fn push(&mut self, st: &mut DecimatorState, a: &[f64], q: &[f64], f: &[f64]) {
        if let Some(dec) = &self.decimator {
            let n = self.coordinates.len();
            let (carriers, housing) = self.samples.split_at_mut(n);
            for (x, &i) in carriers.iter_mut().zip(&self.coordinates) {
                *x = a[i];
            }
            for ((x, h), w) in housing.iter_mut().zip(&self.housing).zip(&mut self.windows) {
                *x = h.sample_from(w, q, f);
            }
            dec.push(st, &self.samples);
        }
    }

    /// Undoes the step since `begin`.
    pub fn abort(&self, st: &mut DecimatorState) {
        if let Some(dec) = &self.decimator {
            dec.restore(st, &self.undo);
        }
    }

    /// The filtered value of each coordinate's channel at the last communication point, and
    /// each housing channel's.
    pub fn outputs(&self, st: &DecimatorState, out: &mut [f64], housing: &mut [f64]) {
        if let Some(dec) = &self.decimator {
            if st.substeps == dec.design.substeps {
                // One pass over the last stage's taps per group of `LANES` channels.
                let n = self.coordinates.len();
                let mut group = [0.0; LANES];
                for c in 0..self.channels() {
                    if c % LANES == 0 {
                        group = dec.output_group(st, c / LANES);
                    }
                    let y = group[c % LANES];
                    if c < n {
                        if let Some(o) = out.get_mut(c) {
                            *o = y;
                        }
                    } else if let Some(o) = housing.get_mut(c - n) {
                        *o = y;
                    }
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
