//! Spectral estimates of sampled two-track profiles: Welch PSD and cross-PSD (Hann window,
//! 50 % overlap, one-sided), octave-band averages (taken before logs), and the ISO 8608 fit
//! of `G_d(n₀)` and waviness `w` with the class it falls in.
use std::f64::consts::PI;

use rustfft::num_complex::Complex;
use rustfft::FftPlanner;
use serde::Serialize;

use super::iso8608::{Iso8608Class, N0};

/// One-sided auto and cross spectra of two equally sampled signals.
#[derive(Clone, Debug)]
pub struct Spectrum {
    /// Frequencies [cycles/m] (bins 1 .. N/2 − 1).
    pub freq: Vec<f64>,
    /// PSD of the first signal [m³].
    pub pxx: Vec<f64>,
    /// PSD of the second signal [m³].
    pub pyy: Vec<f64>,
    /// Cross PSD `2 X conj(Y) dx / Σw²` [m³].
    pub pxy: Vec<Complex<f64>>,
}

/// Welch estimate with segments of `segment` samples (a power of two is fastest) spaced `dx`
/// [m]; `x` and `y` of equal length ≥ `segment` ≥ 4, else the spectrum is empty.
pub fn welch(x: &[f64], y: &[f64], dx: f64, segment: usize) -> Spectrum {
    if x.len() != y.len() || x.len() < segment || segment < 4 {
        return Spectrum {
            freq: Vec::new(),
            pxx: Vec::new(),
            pyy: Vec::new(),
            pxy: Vec::new(),
        };
    }
    let window: Vec<f64> = (0..segment)
        .map(|i| 0.5 - 0.5 * (2.0 * PI * i as f64 / segment as f64).cos())
        .collect();
    let norm: f64 = window.iter().map(|w| w * w).sum();
    let fft = FftPlanner::new().plan_fft_forward(segment);
    let half = segment / 2;
    let mut pxx = vec![0.0; half];
    let mut pyy = vec![0.0; half];
    let mut pxy = vec![Complex::new(0.0, 0.0); half];
    let mut bx = vec![Complex::new(0.0, 0.0); segment];
    let mut by = vec![Complex::new(0.0, 0.0); segment];
    let step = segment / 2;
    let mut count = 0;
    let mut start = 0;
    while start + segment <= x.len() {
        let mean = |s: &[f64]| s.iter().sum::<f64>() / s.len() as f64;
        let (mx, my) = (
            mean(&x[start..start + segment]),
            mean(&y[start..start + segment]),
        );
        for i in 0..segment {
            bx[i] = Complex::new((x[start + i] - mx) * window[i], 0.0);
            by[i] = Complex::new((y[start + i] - my) * window[i], 0.0);
        }
        fft.process(&mut bx);
        fft.process(&mut by);
        for k in 1..half {
            pxx[k] += bx[k].norm_sqr();
            pyy[k] += by[k].norm_sqr();
            pxy[k] += bx[k] * by[k].conj();
        }
        count += 1;
        start += step;
    }
    let scale = 2.0 * dx / (norm * count as f64);
    let n = segment as f64 * dx;
    Spectrum {
        freq: (1..half).map(|k| k as f64 / n).collect(),
        pxx: pxx[1..].iter().map(|p| p * scale).collect(),
        pyy: pyy[1..].iter().map(|p| p * scale).collect(),
        pxy: pxy[1..].iter().map(|p| p * scale).collect(),
    }
}

/// Band averages of a spectrum between two edges [cycles/m].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BandEstimate {
    /// Lower edge [cycles/m].
    pub lo: f64,
    /// Upper edge [cycles/m].
    pub hi: f64,
    /// Frequency whose ISO law value is the band's mean: `n_eff⁻² = mean n⁻²` [cycles/m].
    pub n_eff: f64,
    /// Mean PSD of the first (left) track in the band [m³].
    pub g_left: f64,
    /// Mean PSD of the second (right) track [m³].
    pub g_right: f64,
    /// `G_d(n₀)` of the left track from this band with w = 2: `Σ G / Σ (n₀/n)²` [m³].
    pub g_d_n0_left: f64,
    /// The same for the right track [m³].
    pub g_d_n0_right: f64,
    /// Coherency `Re ΣG_lr / √(ΣG_l ΣG_r)` [–].
    pub coherency: f64,
    /// Number of spectral lines in the band.
    pub lines: usize,
}

/// Octave bands with edges `0.02 · 2^k` up to 2 cycles/m (the last one partial).
pub fn validation_bands() -> Vec<(f64, f64)> {
    let mut edges = vec![0.02];
    let mut edge = 0.02;
    while edge * 2.0 < 2.0 {
        edge *= 2.0;
        edges.push(edge);
    }
    edges.push(2.0);
    edges.windows(2).map(|w| (w[0], w[1])).collect()
}

/// Averages `s` over each `(lo, hi)` band (lines with lo ≤ n < hi); empty bands are skipped.
pub fn band_estimates(s: &Spectrum, bands: &[(f64, f64)]) -> Vec<BandEstimate> {
    bands
        .iter()
        .filter_map(|&(lo, hi)| {
            let idx: Vec<usize> = (0..s.freq.len())
                .filter(|&i| s.freq[i] >= lo && s.freq[i] < hi)
                .collect();
            if idx.is_empty() {
                return None;
            }
            let m = idx.len() as f64;
            let sum = |v: &[f64]| idx.iter().map(|&i| v[i]).sum::<f64>();
            let law: f64 = idx.iter().map(|&i| (N0 / s.freq[i]).powi(2)).sum();
            let (gl, gr) = (sum(&s.pxx), sum(&s.pyy));
            let cross: f64 = idx.iter().map(|&i| s.pxy[i].re).sum();
            Some(BandEstimate {
                lo,
                hi,
                n_eff: N0 / (law / m).sqrt(),
                g_left: gl / m,
                g_right: gr / m,
                g_d_n0_left: gl / law,
                g_d_n0_right: gr / law,
                coherency: cross / (gl * gr).sqrt(),
                lines: idx.len(),
            })
        })
        .collect()
}

/// An ISO 8608 fit of one track.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ClassFit {
    /// Fitted `G_d(n₀)` with w fixed at 2: geometric mean of the band estimates [m³].
    pub g_d_n0: f64,
    /// Fitted waviness (free least-squares slope of log G against log n) [–].
    pub waviness: f64,
    /// Class with the nearest geometric mean.
    pub class: Iso8608Class,
}

/// Fits a track from its band means `(n_eff, G)` and per-band `G_d(n₀)` estimates.
pub fn fit_class(bands: &[(f64, f64, f64)]) -> ClassFit {
    let m = bands.len() as f64;
    let g_d_n0 = (bands.iter().map(|b| b.2.ln()).sum::<f64>() / m).exp();
    let xs: Vec<f64> = bands.iter().map(|b| (b.0 / N0).ln()).collect();
    let ys: Vec<f64> = bands.iter().map(|b| b.1.ln()).collect();
    let (mx, my) = (xs.iter().sum::<f64>() / m, ys.iter().sum::<f64>() / m);
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    ClassFit {
        g_d_n0,
        waviness: -sxy / sxx,
        class: Iso8608Class::nearest(g_d_n0),
    }
}

/// Fits of the left and right tracks from band estimates.
pub fn fit_tracks(bands: &[BandEstimate]) -> [ClassFit; 2] {
    let l: Vec<_> = bands
        .iter()
        .map(|b| (b.n_eff, b.g_left, b.g_d_n0_left))
        .collect();
    let r: Vec<_> = bands
        .iter()
        .map(|b| (b.n_eff, b.g_right, b.g_d_n0_right))
        .collect();
    [fit_class(&l), fit_class(&r)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn welch_recovers_the_variance_of_white_noise() {
        // white noise of variance 1 at dx: one-sided PSD 2 dx everywhere
        let mut state = 12345u64;
        let mut noise = || {
            // xorshift + Box–Muller: a self-contained deterministic normal source
            let mut u = || {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                (state >> 11) as f64 / (1u64 << 53) as f64
            };
            let (a, b) = (u().max(1e-300), u());
            (-2.0 * a.ln()).sqrt() * (2.0 * PI * b).cos()
        };
        let x: Vec<f64> = (0..1 << 16).map(|_| noise()).collect();
        let s = welch(&x, &x, 0.1, 1024);
        let mean = s.pxx.iter().sum::<f64>() / s.pxx.len() as f64;
        // 127 segments × 511 lines: the mean is within 1 % of 2 dx = 0.2
        assert!((mean / 0.2 - 1.0).abs() < 0.01, "{mean}");
    }

    #[test]
    fn bands_cover_point_zero_two_to_two() {
        let b = validation_bands();
        assert_eq!(b.first().unwrap().0, 0.02);
        assert_eq!(b.last().unwrap().1, 2.0);
        assert_eq!(b.len(), 7);
    }
}
