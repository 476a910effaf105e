//! The smoothed Heaviside projection of Wang, Lazarov & Sigmund 2011 (eq. 9): the filtered
//! density x~ becomes xPhys = (tanh(beta eta) + tanh(beta (x~ - eta))) / (tanh(beta eta) +
//! tanh(beta (1 - eta))), with beta raised by continuation (doubled every `beta_every` SIMP
//! iterations up to `beta_max`) so that the design approaches 0/1. Pair it with MMA: OC steps
//! of the move limit flip projected densities once beta is a few units, and OC then oscillates
//! (tests/update.rs).

/// Threshold eta and the beta continuation.
#[derive(Debug, Clone, Copy, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct Projection {
    pub eta: f64,
    /// Initial sharpness.
    pub beta: f64,
    pub beta_max: f64,
    /// Iterations between doublings of beta.
    pub beta_every: usize,
}

impl Default for Projection {
    /// eta 0.5, beta from 1 doubled every 50 iterations up to 16.
    fn default() -> Self {
        Projection { eta: 0.5, beta: 1.0, beta_max: 16.0, beta_every: 50 }
    }
}

impl Projection {
    /// Error message unless 0 < eta < 1, 0 < beta <= beta_max (finite) and beta_every >= 1.
    pub fn check(&self) -> Result<(), String> {
        let ok = self.eta > 0.0
            && self.eta < 1.0
            && self.beta > 0.0
            && self.beta_max.is_finite()
            && self.beta <= self.beta_max
            && self.beta_every >= 1;
        if ok {
            Ok(())
        } else {
            Err(format!(
                "projection needs 0 < eta < 1, 0 < beta <= beta_max (finite) and beta_every >= 1, got {self:?}"
            ))
        }
    }

    /// The sharpness of SIMP iteration `iteration` (1-based): beta doubled after every
    /// `beta_every` iterations, at most beta_max.
    pub fn beta_at(&self, iteration: usize) -> f64 {
        let doublings = (iteration.saturating_sub(1) / self.beta_every).min(64) as i32;
        (self.beta * 2f64.powi(doublings)).min(self.beta_max)
    }

    /// Projected density of the filtered density `x` at sharpness `beta`.
    pub fn project(&self, x: f64, beta: f64) -> f64 {
        let eta = self.eta;
        ((beta * eta).tanh() + (beta * (x - eta)).tanh()) / ((beta * eta).tanh() + (beta * (1.0 - eta)).tanh())
    }

    /// d xPhys / d x~ at the filtered density `x`.
    pub fn derivative(&self, x: f64, beta: f64) -> f64 {
        let eta = self.eta;
        let t = (beta * (x - eta)).tanh();
        beta * (1.0 - t * t) / ((beta * eta).tanh() + (beta * (1.0 - eta)).tanh())
    }
}
