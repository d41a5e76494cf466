//! The rows of the design model's cost and prediction outputs, each a signal at `k+1` over
//! `[ξ_k; u_k]`; the strut pairs take the left row, then the right one.

/// Wk-weighted body heave acceleration `a_w` [m/s²].
pub(crate) const ACC_W: usize = 0;

/// We-weighted roll acceleration `θ̈_w` [rad/s²].
pub(crate) const ROLL_ACC_W: usize = 1;

/// The strut travels `s_l`, `s_r` [m].
pub(crate) const TRAVEL: usize = 2;

/// The relative dynamic tyre loads `F_dyn,l/F_t0,l`, `F_dyn,r/F_t0,r` [–].
pub(crate) const TYRE: usize = 4;

/// The relative acting forces `F_l/F_max`, `F_r/F_max` [–].
pub(crate) const FORCE: usize = 6;

/// The roll angle `θ` [rad].
pub(crate) const ROLL_ANGLE: usize = 8;

/// The relative force changes `ΔF_l/F_max`, `ΔF_r/F_max` [–] (zero without an actuator model).
pub(crate) const RATE: usize = 9;

/// The relative forces above 20 Hz `F_hf,l/F_max`, `F_hf,r/F_max` [–] (zero without the
/// chatter filter).
pub(crate) const CHATTER: usize = 11;

/// Rows in all.
pub(crate) const OUTPUTS: usize = 13;
