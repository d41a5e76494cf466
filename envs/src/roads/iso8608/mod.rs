//! Streaming ISO 8608 random road profiles for two correlated tracks.
//!
//! Displacement PSD (spatial form, one-sided, cycles/m): `G_d(n) = G_d(n₀) (n/n₀)^−2`,
//! `n₀ = 0.1 cycles/m`, class geometric means `G_d(n₀) = 16·4^k × 1e-6 m³` for A..H.
//! Each track is a spatial Ornstein–Uhlenbeck process `dz/dx = −a z + σ w(x)` with
//! `a = 2π n₀₀` (low cut-off) and `σ² = 2π² n₀² G_d(n₀)`, whose PSD
//! `G(n) = G_d(n₀) n₀² / (n² + n₀₀²)` is the ISO law above `n₀₀`. It is generated exactly
//! (AR(1): `z_{k+1} = φ z_k + √(σ² (1 − φ²) / 2a) ξ_k`, `φ = e^{−a dx}`) on a fixed grid `dx`
//! into a ring buffer, smoothed by a one-pole spatial low-pass (anti-alias, tyre enveloping)
//! and interpolated by cubic Hermite splines (C¹) at the contact points: the road is a function of (seed, x) only.
//! Heights are relative to the profile at x = 0, so a car at equilibrium starts on it level.
//!
//! Left/right: `z_i = c + e_i`. The independent parts `e_i` are OU processes with corner
//! `n_c`; the common part `c = γ (u − v)`, with `u`, `v` OU processes of corners `n₀₀`, `n_c`
//! driven by the same noise and `γ² = (n_c + n₀₀)/(n_c − n₀₀)`, has PSD
//! `G(n) − G_e(n)`. Each track keeps the exact ISO PSD and the coherency is
//! `ρ(n) = (n_c² − n₀₀²)/(n² + n_c²)`. `identical` and `independent` are the two extremes.
pub use class::{Coherence, Iso8608Class, N0};
pub use config::Iso8608Config;
pub use shaping::RoadShaping;

mod class;
mod config;
mod processes;
mod shaping;

use processes::{CorrelatedPair, Ou, Tracks};

use std::f64::consts::PI;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::{Road, TrackSample};
use crate::error::ConfigError;

/// Ring-buffer capacity in grid points (a power of two; 82 m at dx = 0.02 m, beyond the 50 m
/// preview limit; reading further back regenerates from the seed).
const CAPACITY: usize = 1 << 12;

/// A streaming two-track ISO 8608 road.
#[derive(Clone, Debug)]
pub struct Iso8608Road {
    cfg: Iso8608Config,
    rng: ChaCha8Rng,
    tracks: Tracks,
    lowpass: [f64; 2],
    beta: f64,
    ring: Vec<[f64; 2]>,
    /// Grid points generated so far (indices `0..generated`).
    generated: usize,
    /// Profile heights at x = 0, subtracted from every sample [m].
    origin: [f64; 2],
}

impl Iso8608Road {
    /// A road from its settings (validated).
    pub fn new(cfg: Iso8608Config) -> Result<Self, ConfigError> {
        cfg.validate()?;
        let mut road = Self {
            rng: ChaCha8Rng::seed_from_u64(cfg.seed),
            tracks: Tracks::Identical(Ou {
                phi: 0.0,
                step: 0.0,
                state: 0.0,
            }),
            lowpass: [0.0; 2],
            beta: (-2.0 * PI * cfg.lowpass_cutoff * cfg.dx).exp(),
            ring: vec![[0.0; 2]; CAPACITY],
            generated: 0,
            origin: [0.0; 2],
            cfg,
        };
        road.restart();
        Ok(road)
    }

    /// The settings.
    pub fn config(&self) -> &Iso8608Config {
        &self.cfg
    }

    /// Regenerates from x = 0 (the same profile: it depends on the seed only).
    fn restart(&mut self) {
        let cfg = &self.cfg;
        self.rng = ChaCha8Rng::seed_from_u64(cfg.seed);
        let rng = &mut self.rng;
        let s2 = cfg.sigma2();
        let a1 = 2.0 * PI * cfg.low_cutoff;
        let a2 = 2.0 * PI * cfg.coherence_corner;
        self.tracks = match cfg.coherence {
            Coherence::Identical => Tracks::Identical(Ou::new(a1, s2, cfg.dx, rng)),
            Coherence::Independent => {
                Tracks::Independent(Ou::new(a1, s2, cfg.dx, rng), Ou::new(a1, s2, cfg.dx, rng))
            }
            Coherence::Model => Tracks::Model {
                common: CorrelatedPair::new([a1, a2], s2, cfg.dx, rng),
                gamma: ((a2 + a1) / (a2 - a1)).sqrt(),
                left: Ou::new(a2, s2, cfg.dx, rng),
                right: Ou::new(a2, s2, cfg.dx, rng),
            },
        };
        self.generated = 0;
        let z = self.raw();
        self.lowpass = z;
        self.origin = z;
        self.ring[0] = [0.0; 2];
        self.generated = 1;
    }

    /// The unfiltered track heights of the current process state [m].
    #[inline]
    fn raw(&self) -> [f64; 2] {
        match &self.tracks {
            Tracks::Identical(p) => [p.state, p.state],
            Tracks::Independent(l, r) => [l.state, r.state],
            Tracks::Model {
                common,
                gamma,
                left,
                right,
            } => {
                let c = gamma * (common.state[0] - common.state[1]);
                [c + left.state, c + right.state]
            }
        }
    }

    /// Generates one more grid point.
    #[inline]
    fn advance(&mut self) {
        let rng = &mut self.rng;
        match &mut self.tracks {
            Tracks::Identical(p) => p.advance(rng),
            Tracks::Independent(l, r) => {
                l.advance(rng);
                r.advance(rng);
            }
            Tracks::Model {
                common,
                left,
                right,
                ..
            } => {
                common.advance(rng);
                left.advance(rng);
                right.advance(rng);
            }
        }
        let z = self.raw();
        for i in 0..2 {
            self.lowpass[i] = self.beta * self.lowpass[i] + (1.0 - self.beta) * z[i];
        }
        self.ring[self.generated % CAPACITY] = [
            self.lowpass[0] - self.origin[0],
            self.lowpass[1] - self.origin[1],
        ];
        self.generated += 1;
    }

    /// Grid heights at index `k` (generating ahead, or restarting if `k` has left the buffer).
    #[inline]
    fn grid(&mut self, k: usize) -> [f64; 2] {
        if k + CAPACITY < self.generated {
            self.restart();
        }
        while self.generated <= k {
            self.advance();
        }
        self.ring[k % CAPACITY]
    }
}

impl Road for Iso8608Road {
    /// Cubic Hermite (Catmull–Rom) interpolation of the grid at `x` [m] (x < 0 reads x = 0); 0
    /// at x = 0. With `u = x/dx = k + w` and the grid slopes `m_k = (z_{k+1} − z_{k−1}) / 2`
    /// (one-sided at k = 0), `z(x) = h₀₀ z_k + h₁₀ m_k + h₀₁ z_{k+1} + h₁₁ m_{k+1}`: height and
    /// slope are continuous, so the road rate the tyre sees has no jumps at grid points (a
    /// jump every `dx / v` ≈ 1.3 ms at 15 m/s would make every adaptive integrator step on the
    /// grid).
    fn sample(&mut self, x: f64) -> TrackSample {
        let u = (x.max(0.0)) / self.cfg.dx;
        let k = u.floor() as usize;
        let w = u - k as f64;
        let a = self.grid(k);
        let b = self.grid(k + 1);
        let c = self.grid(k + 2);
        let before = if k == 0 { None } else { Some(self.grid(k - 1)) };
        let (w2, w3) = (w * w, w * w * w);
        let (h00, h10, h01, h11) = (
            2.0 * w3 - 3.0 * w2 + 1.0,
            w3 - 2.0 * w2 + w,
            -2.0 * w3 + 3.0 * w2,
            w3 - w2,
        );
        let (d00, d10, d01, d11) = (
            6.0 * w2 - 6.0 * w,
            3.0 * w2 - 4.0 * w + 1.0,
            -6.0 * w2 + 6.0 * w,
            3.0 * w2 - 2.0 * w,
        );
        let mut s = TrackSample::default();
        for i in 0..2 {
            let m0 = match before {
                Some(z) => 0.5 * (b[i] - z[i]),
                None => b[i] - a[i],
            };
            let m1 = 0.5 * (c[i] - a[i]);
            s.height[i] = h00 * a[i] + h10 * m0 + h01 * b[i] + h11 * m1;
            s.slope[i] = (d00 * a[i] + d10 * m0 + d01 * b[i] + d11 * m1) / self.cfg.dx;
        }
        s
    }
}
