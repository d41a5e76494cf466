//! ISO 8608's road classes A–H with their reference displacement PSD, and the two-track
//! coherence models.
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::error::ConfigError;

/// Reference spatial frequency `n₀` [cycles/m].
pub const N0: f64 = 0.1;

/// An ISO 8608 road class, A (very good) to H (very poor).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Iso8608Class {
    /// `G_d(n₀)` = 16e-6 m³.
    A,
    /// 64e-6 m³.
    B,
    /// 256e-6 m³.
    C,
    /// 1024e-6 m³.
    D,
    /// 4096e-6 m³.
    E,
    /// 16384e-6 m³.
    F,
    /// 65536e-6 m³.
    G,
    /// 262144e-6 m³.
    H,
}

impl Iso8608Class {
    /// All classes, A first.
    pub const ALL: [Self; 8] = [
        Self::A,
        Self::B,
        Self::C,
        Self::D,
        Self::E,
        Self::F,
        Self::G,
        Self::H,
    ];

    /// Index k (A = 0 … H = 7).
    pub fn index(self) -> usize {
        self as usize
    }

    /// The class letter.
    pub fn letter(self) -> char {
        (b'A' + self as u8) as char
    }

    /// Geometric-mean `G_d(n₀)` of the class [m³] (spatial form). The class limits are half
    /// and twice this value.
    pub fn g_d_n0(self) -> f64 {
        16e-6 * 4f64.powi(self as i32)
    }

    /// The class whose geometric mean is nearest (in log) to `g_d_n0` [m³], clamped to A..H.
    pub fn nearest(g_d_n0: f64) -> Self {
        let k = ((g_d_n0 / 16e-6).ln() / 4f64.ln()).round().clamp(0.0, 7.0) as usize;
        Self::ALL[k]
    }
}

impl FromStr for Iso8608Class {
    type Err = ConfigError;

    fn from_str(s: &str) -> Result<Self, ConfigError> {
        match s.trim().to_ascii_uppercase().as_str() {
            "A" => Ok(Self::A),
            "B" => Ok(Self::B),
            "C" => Ok(Self::C),
            "D" => Ok(Self::D),
            "E" => Ok(Self::E),
            "F" => Ok(Self::F),
            "G" => Ok(Self::G),
            "H" => Ok(Self::H),
            _ => Err(ConfigError::UnknownName {
                field: "class".into(),
                value: s.into(),
                accepted: "A, B, C, D, E, F, G, H".into(),
            }),
        }
    }
}

/// How the two tracks are correlated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Coherence {
    /// Common + independent parts, coherency `ρ(n) = (n_c² − n₀₀²)/(n² + n_c²)`.
    Model,
    /// Both tracks the same (no roll input).
    Identical,
    /// Two independent tracks (overstates roll input).
    Independent,
}

impl FromStr for Coherence {
    type Err = ConfigError;

    fn from_str(s: &str) -> Result<Self, ConfigError> {
        match s {
            "model" => Ok(Self::Model),
            "identical" => Ok(Self::Identical),
            "independent" => Ok(Self::Independent),
            _ => Err(ConfigError::UnknownName {
                field: "coherence".into(),
                value: s.into(),
                accepted: "model, identical, independent".into(),
            }),
        }
    }
}
