//! Eigenvalues with a bounded QR iteration, and the spectral radius by Gelfand's formula.
use nalgebra::linalg::balancing::balance_parlett_reinsch;
use nalgebra::{Complex, DMatrix, Schur};

/// QR sweeps per state the eigenvalue solver may take before it gives up. Francis' double-shift
/// QR converges in ~2 sweeps per eigenvalue on well-posed matrices (Golub & Van Loan, 4th ed.,
/// §7.5.6); the shipped presets need far fewer than this bound, and a malformed preset the fuzzer
/// built looped for minutes without one.
const QR_SWEEPS_PER_STATE: usize = 100;

/// The eigenvalues of the square matrix `a`, from its real Schur form, or `None` when an entry
/// is not finite or the QR iteration does not converge in [`QR_SWEEPS_PER_STATE`] sweeps per state. (nalgebra's own
/// `complex_eigenvalues` iterates without bound; this one returns the same values when it
/// converges, to the bit.)
pub fn eigenvalues(a: &DMatrix<f64>) -> Option<Vec<Complex<f64>>> {
    if a.iter().any(|x| !x.is_finite()) {
        return None;
    }
    let sweeps = QR_SWEEPS_PER_STATE * a.nrows().max(1);
    let schur = Schur::try_new(a.clone(), f64::EPSILON, sweeps).or_else(|| {
        // a badly scaled matrix may converge once balanced (a similarity: same eigenvalues)
        let mut balanced = a.clone();
        balance_parlett_reinsch(&mut balanced);
        Schur::try_new(balanced, f64::EPSILON, sweeps)
    })?;
    Some(schur.complex_eigenvalues().iter().copied().collect())
}

/// The spectral radius of `m` by Gelfand's formula `ρ = lim ‖m^j‖^(1/j)` over `j = 2^40`
/// (repeated squaring, renormalised each time so the powers neither overflow nor underflow):
/// `log ‖m^(2^(k+1))‖ = 2 log ‖m^(2^k)‖ + log ‖q_k²‖` with `q_k` the normalised power. (nalgebra's
/// Schur iteration, unbounded by default, can loop for ever on the design models.)
pub fn spectral_radius(m: &DMatrix<f64>) -> f64 {
    let norm = m.norm();
    if norm == 0.0 || !norm.is_finite() {
        return if norm == 0.0 { 0.0 } else { f64::INFINITY };
    }
    let mut q = m / norm;
    let mut log_power = norm.ln();
    let mut j = 1.0_f64;
    for _ in 0..40 {
        q = &q * &q;
        let n = q.norm();
        if n == 0.0 {
            return 0.0;
        }
        q /= n;
        log_power = 2.0 * log_power + n.ln();
        j *= 2.0;
    }
    (log_power / j).exp()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_spectral_radius_is_found_either_side_of_one() {
        for r in [0.3, 0.95, 0.9984, 1.02] {
            let m = DMatrix::from_row_slice(2, 2, &[r * 0.6, -r * 0.8, r * 0.8, r * 0.6]);
            // 1e-9: Gelfand's estimate at j = 2^40 carries √2 (the Frobenius norm of a
            // rotation) to the power 1/j
            assert!(
                (spectral_radius(&m) / r - 1.0).abs() < 1e-9,
                "{r}: {}",
                spectral_radius(&m)
            );
        }
    }
}
