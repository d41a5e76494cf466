//! The exact AR(1) discretisations of the Ornstein–Uhlenbeck processes behind the two tracks.
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

/// Exact discretisation of two OU processes `(a₁, a₂)` of intensity σ² driven by one noise.
#[derive(Clone, Debug)]
pub(super) struct CorrelatedPair {
    phi: [f64; 2],
    /// Cholesky factor of the increment covariance (lower: l11, l21, l22).
    l: [f64; 3],
    pub(super) state: [f64; 2],
}

impl CorrelatedPair {
    fn cholesky(c11: f64, c12: f64, c22: f64) -> [f64; 3] {
        let l11 = c11.sqrt();
        let l21 = c12 / l11;
        [l11, l21, (c22 - l21 * l21).max(0.0).sqrt()]
    }

    pub(super) fn new(a: [f64; 2], sigma2: f64, dx: f64, rng: &mut ChaCha8Rng) -> Self {
        let phi = [(-a[0] * dx).exp(), (-a[1] * dx).exp()];
        let q = |i: usize, j: usize| sigma2 * (1.0 - phi[i] * phi[j]) / (a[i] + a[j]);
        let p = |i: usize, j: usize| sigma2 / (a[i] + a[j]);
        let l0 = Self::cholesky(p(0, 0), p(0, 1), p(1, 1));
        let (x1, x2): (f64, f64) = (StandardNormal.sample(rng), StandardNormal.sample(rng));
        Self {
            phi,
            l: Self::cholesky(q(0, 0), q(0, 1), q(1, 1)),
            state: [l0[0] * x1, l0[1] * x1 + l0[2] * x2],
        }
    }

    #[inline]
    pub(super) fn advance(&mut self, rng: &mut ChaCha8Rng) {
        let (x1, x2): (f64, f64) = (StandardNormal.sample(rng), StandardNormal.sample(rng));
        self.state[0] = self.phi[0] * self.state[0] + self.l[0] * x1;
        self.state[1] = self.phi[1] * self.state[1] + self.l[1] * x1 + self.l[2] * x2;
    }
}

/// One exact AR(1) (discretised OU) process.
#[derive(Clone, Debug)]
pub(super) struct Ou {
    pub(super) phi: f64,
    pub(super) step: f64,
    pub(super) state: f64,
}

impl Ou {
    pub(super) fn new(a: f64, sigma2: f64, dx: f64, rng: &mut ChaCha8Rng) -> Self {
        let phi = (-a * dx).exp();
        let x: f64 = StandardNormal.sample(rng);
        Self {
            phi,
            step: (sigma2 * (1.0 - phi * phi) / (2.0 * a)).sqrt(),
            state: (sigma2 / (2.0 * a)).sqrt() * x,
        }
    }

    #[inline]
    pub(super) fn advance(&mut self, rng: &mut ChaCha8Rng) {
        let x: f64 = StandardNormal.sample(rng);
        self.state = self.phi * self.state + self.step * x;
    }
}

/// The processes behind the two tracks.
#[derive(Clone, Debug)]
pub(super) enum Tracks {
    Identical(Ou),
    Independent(Ou, Ou),
    Model {
        common: CorrelatedPair,
        gamma: f64,
        left: Ou,
        right: Ou,
    },
}
