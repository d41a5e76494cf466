//! ISO 2631-1 frequency weightings (analog definitions of ISO 2631-1 Annex A / ISO 8041) as
//! digital filters: each analog biquad mapped by the bilinear transform, pre-warped at its own
//! characteristic frequency. `Wk`: vertical acceleration; `We`: rotational (roll) acceleration.
//!
//! ```text
//! band limit  H_h = s² / (s² + ω₁ s/Q₁ + ω₁²),   H_l = ω₂² / (s² + ω₂ s/Q₁ + ω₂²),  Q₁ = 1/√2
//! transition  H_t = (1 + s/ω₃) / (1 + s/(Q₄ ω₄) + s²/ω₄²)
//! step        H_s = (s² + s ω₅/Q₅ + ω₅²) / (s² + s ω₆/Q₆ + ω₆²)   (0.5 → 1 for Wk)
//! Wk: f₁ 0.4, f₂ 100, f₃ = f₄ 12.5, Q₄ 0.63, f₅ 2.37, Q₅ 0.91, f₆ 3.35, Q₆ 0.91 Hz
//! We: f₁ 0.4, f₂ 100, f₃ = f₄ 1.0,  Q₄ 0.63, no step
//! ```
//!
//! The band-limiting low-pass is left out when `f₂` is above 0.45 of the sample rate (at the
//! 200 Hz control rate it sits at Nyquist, where the bilinear map already closes the band).
use std::f64::consts::{FRAC_1_SQRT_2, PI};

use nalgebra::{Complex, DMatrix};

use hisrl_linalg::StateSpace;

/// Which ISO 2631-1 weighting.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Weighting {
    /// Vertical whole-body acceleration (seated, z axis).
    Wk,
    /// Rotational acceleration (roll, pitch, yaw).
    We,
}

/// An analog biquad `(b₀ + b₁ s + b₂ s²) / (a₀ + a₁ s + a₂ s²)` with its pre-warp frequency.
#[derive(Clone, Copy, Debug)]
struct AnalogSection {
    b: [f64; 3],
    a: [f64; 3],
    warp: f64,
}

impl AnalogSection {
    fn response(&self, w: f64) -> Complex<f64> {
        let s = Complex::new(0.0, w);
        (s * s * self.b[2] + s * self.b[1] + self.b[0])
            / (s * s * self.a[2] + s * self.a[1] + self.a[0])
    }
}

fn sections(weighting: Weighting) -> Vec<AnalogSection> {
    let w = |f: f64| 2.0 * PI * f;
    let (w1, w2) = (w(0.4), w(100.0));
    let q1 = FRAC_1_SQRT_2;
    let mut out = vec![
        AnalogSection {
            b: [0.0, 0.0, 1.0],
            a: [w1 * w1, w1 / q1, 1.0],
            warp: w1,
        },
        AnalogSection {
            b: [w2 * w2, 0.0, 0.0],
            a: [w2 * w2, w2 / q1, 1.0],
            warp: w2,
        },
    ];
    let (f3, f4, q4) = match weighting {
        Weighting::Wk => (12.5, 12.5, 0.63),
        Weighting::We => (1.0, 1.0, 0.63),
    };
    let (w3, w4) = (w(f3), w(f4));
    out.push(AnalogSection {
        b: [1.0, 1.0 / w3, 0.0],
        a: [1.0, 1.0 / (q4 * w4), 1.0 / (w4 * w4)],
        warp: w4,
    });
    if weighting == Weighting::Wk {
        let (w5, q5, w6, q6) = (w(2.37), 0.91, w(3.35), 0.91);
        out.push(AnalogSection {
            b: [w5 * w5, w5 / q5, 1.0],
            a: [w6 * w6, w6 / q6, 1.0],
            warp: (w5 * w6).sqrt(),
        });
    }
    out
}

/// |W(f)| of the analog definition at `f` [Hz].
pub fn analog_gain(weighting: Weighting, f: f64) -> f64 {
    let w = 2.0 * PI * f;
    sections(weighting)
        .iter()
        .map(|s| s.response(w))
        .fold(Complex::new(1.0, 0.0), |a, b| a * b)
        .norm()
}

/// One digital biquad in transposed direct form II.
#[derive(Clone, Copy, Debug, Default)]
struct Biquad {
    b: [f64; 3],
    a: [f64; 2],
    z: [f64; 2],
}

impl Biquad {
    fn bilinear(s: &AnalogSection, fs: f64) -> Self {
        let k = s.warp / (s.warp / (2.0 * fs)).tan();
        let (b, a) = (s.b, s.a);
        let a0 = a[0] + a[1] * k + a[2] * k * k;
        Self {
            b: [
                (b[0] + b[1] * k + b[2] * k * k) / a0,
                (2.0 * b[0] - 2.0 * b[2] * k * k) / a0,
                (b[0] - b[1] * k + b[2] * k * k) / a0,
            ],
            a: [
                (2.0 * a[0] - 2.0 * a[2] * k * k) / a0,
                (a[0] - a[1] * k + a[2] * k * k) / a0,
            ],
            z: [0.0; 2],
        }
    }

    #[inline]
    fn process(&mut self, x: f64) -> f64 {
        let y = self.b[0] * x + self.z[0];
        self.z[0] = self.b[1] * x - self.a[0] * y + self.z[1];
        self.z[1] = self.b[2] * x - self.a[1] * y;
        y
    }

    /// The biquad as a discrete system (transposed direct form II): `A = [−a₁ 1; −a₂ 0]`,
    /// `B = [b₁ − a₁b₀; b₂ − a₂b₀]`, `C = [1 0]`, `D = b₀`.
    fn state_space(&self) -> StateSpace {
        let ([b0, b1, b2], [a1, a2]) = (self.b, self.a);
        StateSpace {
            a: DMatrix::from_row_slice(2, 2, &[-a1, 1.0, -a2, 0.0]),
            b: DMatrix::from_row_slice(2, 1, &[b1 - a1 * b0, b2 - a2 * b0]),
            c: DMatrix::from_row_slice(1, 2, &[1.0, 0.0]),
            d: DMatrix::from_element(1, 1, b0),
        }
    }

    fn response(&self, f: f64, fs: f64) -> Complex<f64> {
        let z1 = Complex::from_polar(1.0, -2.0 * PI * f / fs);
        (z1 * z1 * self.b[2] + z1 * self.b[1] + self.b[0])
            / (z1 * z1 * self.a[1] + z1 * self.a[0] + 1.0)
    }
}

/// A frequency-weighting filter running at a fixed sample rate.
#[derive(Clone, Debug)]
pub struct WeightingFilter {
    stages: Vec<Biquad>,
    fs: f64,
}

impl WeightingFilter {
    /// The `weighting` at sample rate `fs` [Hz].
    pub fn new(weighting: Weighting, fs: f64) -> Self {
        let stages = sections(weighting)
            .iter()
            .filter(|s| s.warp < 0.45 * 2.0 * PI * fs)
            .map(|s| Biquad::bilinear(s, fs))
            .collect();
        Self { stages, fs }
    }

    /// Filters one sample.
    #[inline]
    pub fn process(&mut self, x: f64) -> f64 {
        self.stages.iter_mut().fold(x, |v, s| s.process(v))
    }

    /// Clears the filter state.
    pub fn reset(&mut self) {
        for s in &mut self.stages {
            s.z = [0.0; 2];
        }
    }

    /// The filter as a discrete system `z' = A z + B x`, `y = C z + D x`: the cascade of its
    /// biquads in transposed direct form II, from a zero state.
    pub fn state_space(&self) -> StateSpace {
        self.stages
            .iter()
            .map(Biquad::state_space)
            .reduce(|acc, next| acc.then(&next))
            .unwrap_or_else(|| unreachable!("every weighting has stages"))
    }

    /// |W| of the digital filter at `f` [Hz].
    pub fn gain(&self, f: f64) -> f64 {
        self.stages
            .iter()
            .map(|s| s.response(f, self.fs))
            .fold(Complex::new(1.0, 0.0), |a, b| a * b)
            .norm()
    }
}

/// A second-order Butterworth high-pass (`Q = 1/√2`, bilinear with pre-warping, the same
/// biquad as the weightings): the band above `fc` of a signal sampled at `fs`, e.g. the chatter
/// of an actuator force.
#[derive(Clone, Debug)]
pub struct HighPass {
    stage: Biquad,
    fs: f64,
}

impl HighPass {
    /// The filter with corner `fc` [Hz] at sample rate `fs` [Hz] (`fc < fs/2`).
    pub fn new(fc: f64, fs: f64) -> Self {
        let w = 2.0 * PI * fc;
        let section = AnalogSection {
            b: [0.0, 0.0, 1.0],
            a: [w * w, w / FRAC_1_SQRT_2, 1.0],
            warp: w,
        };
        Self {
            stage: Biquad::bilinear(&section, fs),
            fs,
        }
    }

    /// Filters one sample.
    #[inline]
    pub fn process(&mut self, x: f64) -> f64 {
        self.stage.process(x)
    }

    /// |H| of the digital filter at `f` [Hz].
    pub fn gain(&self, f: f64) -> f64 {
        self.stage.response(f, self.fs).norm()
    }

    /// The filter as a discrete system `z' = A z + B x`, `y = C z + D x` (its biquad in
    /// transposed direct form II), from a zero state.
    pub fn state_space(&self) -> StateSpace {
        self.stage.state_space()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const WK: [(f64, f64); 6] = [
        (0.5, 0.4182),
        (1.0, 0.4825),
        (2.0, 0.5314),
        (4.0, 0.9672),
        (8.0, 1.0364),
        (16.0, 0.7687),
    ];
    const WE: [(f64, f64); 3] = [(1.0, 0.8798), (4.0, 0.2531), (10.0, 0.1002)];

    #[test]
    fn the_state_space_form_filters_as_the_biquads_do() {
        for w in [Weighting::Wk, Weighting::We] {
            let mut filter = WeightingFilter::new(w, 200.0);
            let sys = filter.state_space();
            let mut z = nalgebra::DVector::<f64>::zeros(sys.a.nrows());
            for k in 0..400 {
                let x = (0.37 * k as f64).sin() + if k == 3 { 5.0 } else { 0.0 };
                let y = (&sys.c * &z)[0] + sys.d[(0, 0)] * x;
                z = &sys.a * &z + &sys.b * x;
                let expected = filter.process(x);
                // 1e-12: the same arithmetic in another order
                assert!(
                    (y - expected).abs() < 1e-12 * (1.0 + expected.abs()),
                    "{w:?} step {k}"
                );
            }
        }
    }

    #[test]
    fn the_iso_2631_test_vectors_hold_at_200_hz_and_1_khz() {
        for fs in [200.0, 1000.0] {
            for (w, table) in [(Weighting::Wk, &WK[..]), (Weighting::We, &WE[..])] {
                let filter = WeightingFilter::new(w, fs);
                for &(f, expected) in table {
                    let g = filter.gain(f);
                    // ±2 % at the sample rate used (docs/evaluation.md#metrics)
                    assert!(
                        (g / expected - 1.0).abs() < 0.02,
                        "{w:?} at {f} Hz, fs {fs}: {g}"
                    );
                    let a = analog_gain(w, f);
                    assert!(
                        (a / expected - 1.0).abs() < 0.005,
                        "{w:?} analog at {f} Hz: {a}"
                    );
                }
            }
        }
    }

    #[test]
    fn a_pure_sine_has_weighted_rms_gain_times_amplitude_over_root_two() {
        let fs = 200.0;
        for (w, f) in [
            (Weighting::Wk, 1.0),
            (Weighting::Wk, 6.3),
            (Weighting::We, 2.0),
        ] {
            let mut filter = WeightingFilter::new(w, fs);
            let amp = 1.7;
            let (mut sum, mut n) = (0.0, 0);
            for k in 0..(60.0 * fs) as usize {
                let y = filter.process(amp * (2.0 * PI * f * k as f64 / fs).sin());
                if k as f64 >= 20.0 * fs {
                    // after the 0.4 Hz high-pass has settled
                    sum += y * y;
                    n += 1;
                }
            }
            let rms = (sum / n as f64).sqrt();
            let expected = filter.gain(f) * amp / 2f64.sqrt();
            // whole periods are not exact at every f: 0.5 % covers the partial period
            assert!(
                (rms / expected - 1.0).abs() < 0.005,
                "{w:?} {f} Hz: {rms} vs {expected}"
            );
        }
    }

    #[test]
    fn the_high_pass_keeps_the_band_above_its_corner() {
        let h = HighPass::new(20.0, 200.0);
        // Butterworth: −3 dB at the (pre-warped) corner, −40 dB/decade below, 1 near Nyquist
        assert!(
            (h.gain(20.0) - FRAC_1_SQRT_2).abs() < 1e-9,
            "{}",
            h.gain(20.0)
        );
        assert!(
            h.gain(2.0) < 0.011 && h.gain(90.0) > 0.99,
            "{} {}",
            h.gain(2.0),
            h.gain(90.0)
        );
        // a 1 Hz sine of amplitude 1 leaves almost nothing, a 60 Hz one passes
        let rms = |f: f64| {
            let mut h = HighPass::new(20.0, 200.0);
            let y: Vec<f64> = (0..4000)
                .map(|k| h.process((2.0 * PI * f * k as f64 / 200.0).sin()))
                .collect();
            (y[2000..].iter().map(|v| v * v).sum::<f64>() / 2000.0).sqrt()
        };
        assert!(rms(1.0) < 2e-3 && (rms(60.0) - FRAC_1_SQRT_2).abs() < 0.02);
    }
}
