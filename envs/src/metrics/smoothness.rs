//! The CAPS smoothness score of a commanded signal (Mysore et al., ICRA 2021), from its
//! one-sided DFT amplitude spectrum.
use rustfft::num_complex::Complex;
use rustfft::FftPlanner;

/// The CAPS smoothness score of a signal `x` sampled at `sample_rate` [Hz] (Mysore et al.,
/// "Regularizing Action Policies for Smooth Control with Reinforcement Learning", ICRA 2021,
/// its smoothness measure), as a frequency: the amplitude-weighted sum of the frequencies of its spectrum,
///
/// ```text
/// Sm = Σ_{k=1}^{⌊N/2⌋} M_k f_k,   f_k = k f_s / N,   M_k = 2 |X_k| / N  (|X_k| / N at f_s / 2)
/// ```
///
/// with `X` the DFT of the `N` samples (no window, as in the paper) and `M_k` the one-sided
/// amplitude spectrum, so that `A sin(2π f t)` scores `A f` and a step-by-step alternation
/// `±A` scores `A f_s / 2` [Hz per unit of `x`]. The paper's `2/(n f_s) Σ M_i f_i` over its
/// `n` bins is this score divided by `n f_s / 2`: the same ranking at one length, where this
/// one reads as a frequency on a tone. Compare signals of one length: a broadband signal's
/// amplitudes add up over its many bins (white noise of std σ scores ≈ 0.22 σ √N f_s, above
/// f_s / 2 for σ = 0.1 and N = 2000), and, as there is no window (as in the paper), a signal
/// that ends away from where it began also scores its wrap-around step, up to ≈
/// `J f_s / (2π)` for a step `J`. 0 for fewer than two samples.
pub fn smoothness(x: &[f64], sample_rate: f64) -> f64 {
    if x.len() < 2 {
        return 0.0;
    }
    SmoothnessFft::new(x.len()).score(x, sample_rate)
}

/// An FFT plan and its buffers for [`smoothness`] of signals of one length.
pub(super) struct SmoothnessFft {
    fft: std::sync::Arc<dyn rustfft::Fft<f64>>,
    buffer: Vec<Complex<f64>>,
    scratch: Vec<Complex<f64>>,
}

impl SmoothnessFft {
    pub(super) fn new(len: usize) -> Self {
        let fft = FftPlanner::new().plan_fft_forward(len);
        Self {
            buffer: vec![Complex::new(0.0, 0.0); len],
            scratch: vec![Complex::new(0.0, 0.0); fft.get_inplace_scratch_len()],
            fft,
        }
    }

    /// [`smoothness`] of `x` (of the planned length, ≥ 2).
    pub(super) fn score(&mut self, x: &[f64], sample_rate: f64) -> f64 {
        let n = x.len();
        for (b, &v) in self.buffer.iter_mut().zip(x) {
            *b = Complex::new(v, 0.0);
        }
        self.fft
            .process_with_scratch(&mut self.buffer, &mut self.scratch);
        (1..=n / 2)
            .map(|k| {
                // one-sided: bins k and N − k, one and the same at f_s / 2 when N is even
                let sides = if 2 * k == n { 1.0 } else { 2.0 };
                let amplitude = sides * self.buffer[k].norm() / n as f64;
                amplitude * k as f64 * sample_rate / n as f64
            })
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 200 Hz, the control rate of every shipped env.
    const FS: f64 = 200.0;

    #[test]
    fn a_constant_action_scores_zero() {
        let x = vec![0.37; 1000];
        // rounding only: each bin holds ~N ε of the DC sum
        assert!(smoothness(&x, FS).abs() < 1e-9, "{}", smoothness(&x, FS));
        assert_eq!(smoothness(&[0.0; 64], FS), 0.0);
        assert_eq!(smoothness(&[], FS), 0.0);
        assert_eq!(smoothness(&[0.5], FS), 0.0);
    }

    #[test]
    fn a_sine_scores_its_frequency_times_its_amplitude() {
        // 7 Hz over 4 s: 28 whole periods, all of the amplitude in bin 28, so the score is
        // exact up to rounding (a period that does not fit leaks into every bin, see the doc)
        let x: Vec<f64> = (0..800)
            .map(|t| 0.6 * (2.0 * std::f64::consts::PI * 7.0 * t as f64 / FS).sin() + 0.1)
            .collect();
        let s = smoothness(&x, FS);
        assert!((s - 0.6 * 7.0).abs() < 1e-9, "{s}");
    }

    #[test]
    fn a_step_by_step_alternation_scores_the_nyquist_frequency() {
        let x: Vec<f64> = (0..1000)
            .map(|t| if t % 2 == 0 { 1.0 } else { -1.0 })
            .collect();
        let s = smoothness(&x, FS);
        // all of it in the f_s/2 bin: exact up to rounding
        assert!((s - FS / 2.0).abs() < 1e-9, "{s}");
    }

    #[test]
    fn white_noise_scores_with_the_root_of_its_length_as_documented() {
        use rand::SeedableRng;
        use rand_distr::{Distribution, StandardNormal};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let x: Vec<f64> = (0..2000)
            .map(|_| 0.1 * Distribution::<f64>::sample(&StandardNormal, &mut rng))
            .collect();
        // E|X_k| = (√π/2) σ √N for every bin, so Σ M_k f_k ≈ (√π/8) σ √N f_s = 198 Hz; the
        // Rayleigh amplitudes' spread (52 % each) averages to ≈ 2 % over the 1000 bins weighted
        // by k: 6 % is 3σ
        let want = std::f64::consts::PI.sqrt() / 8.0 * 0.1 * 2000f64.sqrt() * FS;
        let s = smoothness(&x, FS);
        assert!((s / want - 1.0).abs() < 0.06, "{s} vs {want}");
    }
}
