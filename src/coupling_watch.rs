//! Watches the torque a master exchanges at one port (the load or the drive) for the signature of
//! an unstable explicit coupling: an oscillation near the communication rate whose amplitude
//! grows from one block of steps to the next.
//!
//! With a stiff load held over each step, the one-step delay of a Jacobi master gives the speed
//! recurrence w_{k+1} = w_k - a w_{k-1}, a = c h / J (src/ports.rs of the model crate): for
//! 1/4 < a its roots are complex with |z| = sqrt(a) and an angle of arccos(1 / (2 sqrt(a))), a
//! period of 6 steps at the onset a = 1 and fewer beyond; without the delay (a Gauss-Seidel
//! master) the root 1 - a alternates every step and grows for a > 2. Either way the exchanged
//! torque changes direction at least once every 4 steps. The watch counts those direction
//! changes and the largest change per block of BLOCK steps. BLOCKS consecutive blocks that all
//! oscillate so, with a change that grows block after block (by GROWTH over them, and no longer
//! small against the mean torque) or that stays large against it (a limit cycle, as a fan's
//! one-sided torque makes), are a finding. It also estimates the port's torque slope from the
//! exchanged torques and speeds (least squares of dT on dw), from which the stable
//! communication step J / c follows.

/// Steps per block.
const BLOCK: usize = 16;
/// Blocks the verdict looks back over.
const BLOCKS: usize = 4;
/// Direction changes per block that mark an oscillation of at most 8 steps' period.
const MIN_REVERSALS: usize = BLOCK / 4;
/// Growth of the largest change over the blocks looked back over that marks an instability.
const GROWTH: f64 = 1.5;
/// Largest change relative to the mean torque below which an oscillation is too small to
/// matter (rounding, the mesh's own ripple passed through).
const SMALL: f64 = 1e-2;
/// Largest change relative to the mean torque above which a sustained oscillation is a limit
/// cycle of the coupling whether it still grows or not.
const LARGE: f64 = 0.2;

/// What the watch saw when it raised a finding.
#[derive(Debug, Clone, PartialEq)]
pub struct Finding {
    /// Largest step-to-step change of the torque in the last block, N.m.
    pub amplitude: f64,
    /// The same in the first of the blocks looked back over, N.m.
    pub earlier_amplitude: f64,
    /// Mean torque over the last block, N.m.
    pub mean_torque: f64,
    /// Steps looked back over.
    pub steps: usize,
    /// The port's torque slope estimated from the exchanged values, N.m.s/rad.
    pub slope: f64,
    /// The slope above which explicit coupling is unstable for the lag found, N.m.s/rad:
    /// J / h with the delay, 2 J / h without.
    pub limit: f64,
    /// Whether the torque followed the speed of the communication point before the last
    /// (the one-step delay of a Jacobi master) rather than the last one (a Gauss-Seidel master
    /// that steps this model first).
    pub delayed: bool,
}

/// Least-squares fit of the torque changes on the speed changes at one lag.
#[derive(Debug, Clone, Copy, Default)]
struct Fit {
    dt_dw: f64,
    dw_dw: f64,
}

impl Fit {
    fn add(&mut self, dt: f64, dw: f64) {
        self.dt_dw += dt * dw;
        self.dw_dw += dw * dw;
    }
    fn slope(&self) -> f64 {
        if self.dw_dw > 0.0 {
            self.dt_dw / self.dw_dw
        } else {
            0.0
        }
    }
    /// The fraction of the torque changes' variance the fit explains.
    fn r2(&self, dt_dt: f64) -> f64 {
        if self.dw_dw > 0.0 && dt_dt > 0.0 {
            self.dt_dw * self.dt_dw / (self.dw_dw * dt_dt)
        } else {
            0.0
        }
    }
}

/// One block's summary.
#[derive(Debug, Clone, Copy, Default)]
struct Block {
    reversals: usize,
    largest: f64,
    mean: f64,
}

#[derive(Debug, Clone, Default)]
pub struct CouplingWatch {
    /// The last torque and the last two speeds.
    last: Option<(f64, f64, f64)>,
    last_change: f64,
    current: Block,
    torque_sum: f64,
    steps: usize,
    /// The last BLOCKS blocks, oldest first.
    history: Vec<Block>,
    /// Fits at lag 0 (the torque follows the last speed) and lag 1 (the one before).
    fits: [Fit; 2],
    dt_dt: f64,
    raised: bool,
}

impl CouplingWatch {
    /// Takes the torque exchanged at the start of a step and this model's port speed at the
    /// last communication point (which the master passed to the other model), with
    /// `delay_limit` = J / h, the slope above which explicit coupling with a one-step delay
    /// is unstable at this step (without the delay: 2 J / h). Returns a finding once, the first
    /// time the signature is seen with an estimated slope above the limit of the lag found.
    pub fn observe(&mut self, torque: f64, speed: f64, delay_limit: f64) -> Option<Finding> {
        if self.raised || !(torque.is_finite() && speed.is_finite()) {
            return None;
        }
        if let Some((t0, w0, w1)) = self.last {
            let dt = torque - t0;
            // Changes below the rounding of the torque are no oscillation.
            if dt.abs() > 1e-9 * (torque.abs() + 1.0) {
                if self.last_change * dt < 0.0 {
                    self.current.reversals += 1;
                }
                self.last_change = dt;
            }
            self.current.largest = self.current.largest.max(dt.abs());
            self.fits[0].add(dt, speed - w0);
            if w1.is_finite() {
                self.fits[1].add(dt, w0 - w1);
            }
            self.dt_dt += dt * dt;
        }
        let before = self.last.map_or(f64::NAN, |l| l.1);
        self.last = Some((torque, speed, before));
        self.torque_sum += torque;
        self.steps += 1;
        if self.steps < BLOCK {
            return None;
        }
        self.current.mean = self.torque_sum / BLOCK as f64;
        if self.history.len() == BLOCKS {
            self.history.remove(0);
        }
        self.history.push(self.current);
        let delayed = self.fits[1].r2(self.dt_dt) > self.fits[0].r2(self.dt_dt);
        let slope = self.fits[usize::from(delayed)].slope();
        let limit = if delayed {
            delay_limit
        } else {
            2.0 * delay_limit
        };
        self.current = Block::default();
        self.torque_sum = 0.0;
        self.steps = 0;
        self.fits = [Fit::default(); 2];
        self.dt_dt = 0.0;
        let h = &self.history;
        if h.len() < BLOCKS || h.iter().any(|b| b.reversals < MIN_REVERSALS) {
            return None;
        }
        let (first, last) = (h[0], h[BLOCKS - 1]);
        let scale = last.mean.abs().max(f64::MIN_POSITIVE);
        let growing = h.windows(2).all(|w| w[1].largest >= w[0].largest)
            && last.largest > GROWTH * first.largest
            && last.largest > SMALL * scale;
        let sustained = h
            .iter()
            .all(|b| b.largest > LARGE * b.mean.abs().max(f64::MIN_POSITIVE));
        // The oscillation is the coupling's only if the port is stiff enough for it to be: the
        // mesh harmonics near the step rate oscillate too, at any stiffness.
        let stiff = slope.abs() > limit;
        if !((growing || sustained) && stiff) {
            return None;
        }
        self.raised = true;
        Some(Finding {
            amplitude: last.largest,
            earlier_amplitude: first.largest,
            mean_torque: last.mean,
            steps: BLOCK * BLOCKS,
            slope,
            limit,
            delayed,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const FAN_SLOPE: f64 = 80.0;
    const J: f64 = 0.00585;

    /// J / h for the step at which the fan's coupling number c h / J is `a`.
    fn stable_slope(a: f64) -> f64 {
        J / (a * J / FAN_SLOPE)
    }

    /// A fan load T = c w on an inertia J, coupled with a one-step delay (a Jacobi master) at
    /// step h: the torque each step receives (computed from the speed one communication point
    /// earlier) and the model's speed at the last communication point.
    fn jacobi_fan(a: f64, steps: usize) -> Vec<(f64, f64)> {
        let (c, j) = (FAN_SLOPE, J);
        let h = a * j / c;
        let (mut w_prev, mut w) = (6.9, 6.9 + 1e-6);
        let mut out = Vec::new();
        for _ in 0..steps {
            let t = c * w_prev;
            out.push((t, w));
            let w_next = w - h / j * (t - c * 6.9);
            w_prev = w;
            w = w_next;
        }
        out
    }

    #[test]
    fn an_unstable_jacobi_coupling_is_found_once_with_its_slope() {
        let mut watch = CouplingWatch::default();
        let findings: Vec<_> = jacobi_fan(1.3, 400)
            .into_iter()
            .filter_map(|(t, w)| watch.observe(t, w, stable_slope(1.3)))
            .collect();
        assert_eq!(findings.len(), 1, "{findings:?}");
        let slope = findings[0].slope;
        assert!((slope - 80.0).abs() < 1e-6 * 80.0, "{slope}");
        assert!(findings[0].delayed);
        assert!(findings[0].amplitude > findings[0].earlier_amplitude);
    }

    #[test]
    fn a_stable_coupling_and_a_steady_torque_raise_nothing() {
        for a in [0.2, 0.8] {
            let mut watch = CouplingWatch::default();
            assert!(jacobi_fan(a, 400)
                .into_iter()
                .all(|(t, w)| watch.observe(t, w, stable_slope(a)).is_none()));
        }
        let mut watch = CouplingWatch::default();
        // A slow ramp of the load (a start-up) is no oscillation.
        assert!((0..400)
            .map(|k| (274.0 * k as f64 / 400.0, 6.9 * k as f64 / 400.0))
            .all(|(t, w)| watch.observe(t, w, 1.0).is_none()));
    }

    #[test]
    fn a_growing_oscillation_of_a_soft_port_is_not_the_coupling() {
        // The same growing oscillation, but the port's estimated slope (80) is below J / h:
        // at this step the coupling itself would be stable, so the watch stays silent.
        let mut watch = CouplingWatch::default();
        assert!(jacobi_fan(1.3, 400)
            .into_iter()
            .all(|(t, w)| watch.observe(t, w, 2.0 * FAN_SLOPE).is_none()));
    }
}
