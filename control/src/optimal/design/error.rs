//! Why an optimal controller could not be designed.
use hisrl_linalg::RiccatiError;

/// Why an optimal controller could not be designed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DesignError {
    /// Only active forces can be state feedback.
    #[error("{0} needs an active-force environment (action.mode = active)")]
    NotActive(&'static str),
    /// The design model is the half car's.
    #[error(transparent)]
    HalfCar(#[from] crate::HalfCarOnly),
    /// A Riccati or Lyapunov equation did not solve.
    #[error(transparent)]
    Riccati(#[from] RiccatiError),
    /// The designed closed loop is not stable on the design model.
    #[error("the closed loop of the design model is unstable (spectral radius {radius})")]
    Unstable {
        /// Largest closed-loop eigenvalue modulus.
        radius: f64,
    },
    /// No chatter penalty searched brings the predicted force above 20 Hz down to the cap.
    #[error("no chatter penalty up to 1e8 holds the predicted force above 20 Hz to {cap} N (reached {reached} N)")]
    ChatterCap {
        /// The cap [N].
        cap: f64,
        /// The least predicted force above 20 Hz reached [N].
        reached: f64,
    },
    /// A chatter penalty that is not a finite number ≥ 0.
    #[error("chatter = {0} is not accepted: a finite number >= 0")]
    ChatterPenalty(f64),
    /// A chatter penalty on a design model without the chatter filter.
    #[error("a chatter penalty needs the design model with the chatter filter (DesignModel::with_chatter)")]
    NoChatterFilter,
    /// A penalty is not a finite positive number.
    #[error("{field} = {value} is not accepted: a finite number > 0")]
    Penalty {
        /// Which penalty.
        field: &'static str,
        /// Its value.
        value: f64,
    },
}
