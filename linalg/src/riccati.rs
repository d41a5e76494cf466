//! The discrete algebraic Riccati equation (structure-preserving doubling), the discrete LQ
//! gain, and the discrete Lyapunov equation.
use nalgebra::DMatrix;

/// Why a Riccati or Lyapunov equation has no usable solution.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RiccatiError {
    /// The doubling iteration did not converge (or met a singular matrix).
    #[error("the Riccati iteration did not converge (residual {residual:e})")]
    NoConvergence {
        /// Relative change at the last iteration (∞ when a matrix was singular).
        residual: f64,
    },
}

/// Solves `P = Q + AᵀPA − (AᵀPB + N)(R + BᵀPB)⁻¹(BᵀPA + Nᵀ)` by structure-preserving doubling.
pub fn dare(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    n: &DMatrix<f64>,
) -> Result<DMatrix<f64>, RiccatiError> {
    let singular = RiccatiError::NoConvergence {
        residual: f64::INFINITY,
    };
    let m = a.nrows();
    let rinv = r.clone().try_inverse().ok_or(singular.clone())?;
    let mut ak = a - b * &rinv * n.transpose();
    let mut gk = b * &rinv * b.transpose();
    let mut hk = q - n * &rinv * n.transpose();
    let eye = DMatrix::<f64>::identity(m, m);
    let mut residual = f64::INFINITY;
    for _ in 0..200 {
        let w = &eye + &gk * &hk;
        let lu = w.lu();
        let (Some(wa), Some(wg)) = (lu.solve(&ak), lu.solve(&gk)) else {
            return Err(singular);
        };
        let h_next = &hk + ak.transpose() * &hk * &wa;
        let g_next = &gk + &ak * wg * ak.transpose();
        let a_next = &ak * wa;
        residual = (&h_next - &hk).norm() / h_next.norm().max(1e-300);
        hk = (&h_next + h_next.transpose()) * 0.5;
        gk = g_next;
        ak = a_next;
        if residual < 1e-12 {
            return Ok(hk);
        }
    }
    Err(RiccatiError::NoConvergence { residual })
}

/// The gain `K = (R + BᵀPB)⁻¹(BᵀPA + Nᵀ)` of the discrete LQ problem, so that `u = −K x`.
pub fn lq_gain(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    n: &DMatrix<f64>,
) -> Result<DMatrix<f64>, RiccatiError> {
    let p = dare(a, b, q, r, n)?;
    let lhs = r + b.transpose() * &p * b;
    let rhs = b.transpose() * &p * a + n.transpose();
    lhs.lu().solve(&rhs).ok_or(RiccatiError::NoConvergence {
        residual: f64::INFINITY,
    })
}

/// Solves the discrete Lyapunov equation `P = Φ P Φᵀ + W` (`Φ` stable) by doubling:
/// `P = Σ Φᵏ W Φᵏᵀ`.
pub fn dlyap(phi: &DMatrix<f64>, w: &DMatrix<f64>) -> Result<DMatrix<f64>, RiccatiError> {
    let mut p = w.clone();
    let mut f = phi.clone();
    let mut residual = f64::INFINITY;
    for _ in 0..60 {
        let add = &f * &p * f.transpose();
        residual = add.norm() / p.norm().max(1e-300);
        p += add;
        if residual < 1e-14 {
            return Ok((&p + p.transpose()) * 0.5);
        }
        f = &f * &f;
    }
    Err(RiccatiError::NoConvergence { residual })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_lyapunov_solution_is_the_geometric_sum() {
        let phi = DMatrix::from_row_slice(2, 2, &[0.5, 0.2, 0.0, 0.9]);
        let w = DMatrix::from_row_slice(2, 2, &[1.0, 0.1, 0.1, 0.5]);
        let p = dlyap(&phi, &w).unwrap();
        let residual = (&phi * &p * phi.transpose() + &w - &p).norm();
        assert!(residual < 1e-10 * p.norm());
    }
}
