//! The zero-order-hold discretisation of a continuous model and its white noise.
//!
//! Sampled noise (Van Loan 1978, IEEE TAC 23(3)): over one hold interval `h`,
//! `W_d = ∫₀ʰ e^{At} G Gᵀ e^{Aᵀt} dt`. Van Loan's block exponential holds `e^{−Ah}`, which
//! overflows on the hydraulic modes (|λ| h ≈ 10²–10³ at a 5 ms step); it is taken over
//! `h / 2^k` with `‖[A B]‖ h / 2^k ≤ ½` and doubled exactly: `W_{2h} = W_h + Φ_h W_h Φ_hᵀ`,
//! `Φ_{2h} = Φ_h²`.
use nalgebra::DMatrix;

/// The zero-order-hold discretisation of `ẋ = A x + B u + G w` (`w` unit white noise) over
/// one hold interval.
#[derive(Clone, Debug)]
pub struct Sampled {
    /// `Φ = e^{Ah}`.
    pub a: DMatrix<f64>,
    /// `Γ = ∫₀ʰ e^{At} dt B`.
    pub b: DMatrix<f64>,
    /// `W_d = ∫₀ʰ e^{At} G Gᵀ e^{Aᵀt} dt`.
    pub noise: DMatrix<f64>,
}

/// Discretises `(a, b)` with the noise input `g` over `h` [s].
pub fn sample(a: &DMatrix<f64>, b: &DMatrix<f64>, g: &DMatrix<f64>, h: f64) -> Sampled {
    let (n, m) = (a.nrows(), b.ncols());
    let mut abar = DMatrix::<f64>::zeros(n + m, n + m);
    abar.view_mut((0, 0), (n, n)).copy_from(a);
    abar.view_mut((0, n), (n, m)).copy_from(b);
    let norm = abar.abs().row_sum().max() * h;
    let k = if norm > 0.5 {
        (norm / 0.5).log2().ceil() as i32
    } else {
        0
    };
    let hs = h / 2f64.powi(k);
    let gg = g * g.transpose();
    let mut noise = van_loan(&(-a), &gg, &a.transpose(), hs);
    let mut phi = (&abar * hs).exp();
    for _ in 0..k {
        let phi_x = phi.view((0, 0), (n, n)).into_owned();
        noise = &noise + &phi_x * &noise * phi_x.transpose();
        phi = &phi * &phi;
    }
    Sampled {
        a: phi.view((0, 0), (n, n)).into_owned(),
        b: phi.view((0, n), (n, m)).into_owned(),
        noise: (&noise + noise.transpose()) * 0.5,
    }
}

/// `W_h = F₂₂ᵀ F₁₂` of `F = exp([−A GGᵀ; 0 Aᵀ] h)` (Van Loan), over an `h` short enough that
/// `e^{−Ah}` stays finite.
fn van_loan(f: &DMatrix<f64>, q: &DMatrix<f64>, g: &DMatrix<f64>, h: f64) -> DMatrix<f64> {
    let n = f.nrows();
    let mut m = DMatrix::<f64>::zeros(2 * n, 2 * n);
    m.view_mut((0, 0), (n, n)).copy_from(f);
    m.view_mut((0, n), (n, n)).copy_from(q);
    m.view_mut((n, n), (n, n)).copy_from(g);
    let e = (m * h).exp();
    e.view((n, n), (n, n)).transpose() * e.view((0, n), (n, n))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sampled_first_order_lag_and_its_noise_match_the_closed_form() {
        // ẋ = −a x + u, noise √q w: Φ = e^{−ah}, Γ = (1 − Φ)/a, W_d = q (1 − Φ²)/(2a)
        let (a, q, h): (f64, f64, f64) = (3.0e3, 2.0, 0.005);
        let s = sample(
            &DMatrix::from_element(1, 1, -a),
            &DMatrix::from_element(1, 1, 1.0),
            &DMatrix::from_element(1, 1, q.sqrt()),
            h,
        );
        let phi = (-a * h).exp();
        // relative 1e-9: the doubling of 15 exact steps, each a 2n × 2n exponential
        let close = |x: f64, y: f64| (x - y).abs() <= 1e-9 * y.abs().max(1e-300);
        assert!(close(s.a[(0, 0)], phi));
        assert!(close(s.b[(0, 0)], (1.0 - phi) / a));
        assert!(close(s.noise[(0, 0)], q * (1.0 - phi * phi) / (2.0 * a)));
    }
}
