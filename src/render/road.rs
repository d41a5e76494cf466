//! The charts of `hisrl road`: a generated profile's first 200 m, and its PSD against the ISO
//! 8608 class mean and limits.
use hisrl_envs::roads::spectrum::{BandEstimate, ClassFit, Spectrum};
use hisrl_envs::roads::{Iso8608Class, Iso8608Config, N0};

use crate::plot::{Chart, Series};

/// The first 200 m of both tracks [mm].
pub fn profile_chart(cfg: &Iso8608Config, coherence: &str, zl: &[f64], zr: &[f64]) -> Chart {
    let shown = ((200.0 / cfg.dx) as usize).min(zl.len());
    Chart {
        title: format!(
            "ISO 8608 class {} profile (seed {}, {} coherence), first {:.0} m",
            cfg.class.letter(),
            cfg.seed,
            coherence,
            (shown - 1) as f64 * cfg.dx
        ),
        x_label: "distance x [m]".into(),
        y_label: "height [mm]".into(),
        series: vec![
            Series::solid(
                "left track z_l",
                (0..shown)
                    .map(|k| (k as f64 * cfg.dx, 1e3 * zl[k]))
                    .collect(),
            ),
            Series::solid(
                "right track z_r",
                (0..shown)
                    .map(|k| (k as f64 * cfg.dx, 1e3 * zr[k]))
                    .collect(),
            ),
        ],
        log_x: false,
        log_y: false,
    }
}

/// Both tracks' Welch PSD, the left octave-band means, the class mean and the class limits.
pub fn psd_chart(
    cfg: &Iso8608Config,
    spectrum: &Spectrum,
    bands: &[BandEstimate],
    fits: &[ClassFit],
) -> Chart {
    let lines = |v: &[f64]| -> Vec<(f64, f64)> {
        spectrum
            .freq
            .iter()
            .zip(v)
            .filter(|(f, _)| **f >= 0.01 && **f <= 10.0)
            .map(|(f, g)| (*f, *g))
            .collect()
    };
    let law = |g: f64| -> Vec<(f64, f64)> {
        [0.01, 10.0]
            .iter()
            .map(|&n| (n, g * (N0 / n).powi(2)))
            .collect()
    };
    let mut series = vec![
        Series::solid("left track (Welch)", lines(&spectrum.pxx)),
        Series::solid("right track (Welch)", lines(&spectrum.pyy)),
        Series::solid(
            "left, octave-band means",
            bands.iter().map(|b| (b.n_eff, b.g_left)).collect(),
        ),
        Series::dashed(
            format!("class {} mean", cfg.class.letter()),
            law(cfg.class.g_d_n0()),
        ),
    ];
    // the class limits (geometric midpoints between class means, 2 × mean): A|B … G|H
    for (i, c) in Iso8608Class::ALL[..7].iter().enumerate() {
        let name = if i == 0 {
            "class limits A|B … G|H"
        } else {
            ""
        };
        series.push(Series::grey(name, law(2.0 * c.g_d_n0())));
    }
    Chart {
        title: format!(
            "displacement PSD: fitted class {} / {} (left / right)",
            fits[0].class.letter(),
            fits[1].class.letter()
        ),
        x_label: "spatial frequency n [cycles/m]".into(),
        y_label: "G_d(n) [m³]".into(),
        series,
        log_x: true,
        log_y: true,
    }
}
