//! A first-order low-pass filter on a wrench.

use handsight_robot::Wrench;

/// First-order low-pass `y += alpha (x - y)` with
/// `alpha = 1 - exp(-2 pi f_c dt)`: the exact discretisation of a first-order
/// lag, stable for any step. An infinite cutoff passes the input through.
#[derive(Clone, Debug, PartialEq)]
pub struct WrenchFilter {
    cutoff_hz: f64,
    state: Option<Wrench>,
}

impl WrenchFilter {
    /// A filter with cutoff `cutoff_hz` (> 0, may be infinite), not yet primed.
    pub fn new(cutoff_hz: f64) -> Self {
        Self {
            cutoff_hz,
            state: None,
        }
    }

    /// Changes the cutoff; the state is kept, so the output does not jump.
    pub fn set_cutoff_hz(&mut self, cutoff_hz: f64) {
        self.cutoff_hz = cutoff_hz;
    }

    /// The last output, if any.
    pub fn value(&self) -> Option<Wrench> {
        self.state
    }

    /// Filters one sample taken `dt_s` after the previous one. The first
    /// sample primes the filter (no start-up transient from zero).
    pub fn update(&mut self, sample: Wrench, dt_s: f64) -> Wrench {
        let alpha = 1.0 - (-2.0 * std::f64::consts::PI * self.cutoff_hz * dt_s).exp();
        let next = match self.state {
            None => sample,
            Some(previous) => previous + (sample - previous) * alpha,
        };
        self.state = Some(next);
        next
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    #[test]
    fn step_response_is_the_first_order_lag() {
        let cutoff_hz = 5.0;
        let dt_s = 0.01;
        let mut filter = WrenchFilter::new(cutoff_hz);
        filter.update(Wrench::zero(), dt_s);
        let step = Wrench::new(Vector3::new(1.0, 0.0, 0.0), Vector3::zeros());
        let tau_s = 1.0 / (2.0 * std::f64::consts::PI * cutoff_hz);
        for k in 1..=50 {
            let y = filter.update(step, dt_s).force.x;
            let expected = 1.0 - (-(k as f64) * dt_s / tau_s).exp();
            assert!((y - expected).abs() < 1e-12, "step {k}: {y} vs {expected}");
        }
    }

    #[test]
    fn infinite_cutoff_passes_through() {
        let mut filter = WrenchFilter::new(f64::INFINITY);
        filter.update(Wrench::zero(), 0.01);
        let w = Wrench::new(Vector3::new(1.0, 2.0, 3.0), Vector3::new(4.0, 5.0, 6.0));
        assert_eq!(filter.update(w, 0.01), w);
    }
}
