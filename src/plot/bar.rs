//! Grouped bar charts: one group per category, one bar per series.
use std::path::Path;

use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use super::{register_font, PlotError, FONT, HEIGHT, PALETTE, WIDTH};

/// The chart of a bar plot on `root`: one unit of x per category, labelled at its middle, and
/// the y range `y` with its label.
fn category_axes<'a, 'b>(
    root: &'a DrawingArea<BitMapBackend<'b>, plotters::coord::Shift>,
    title: &str,
    y_label: &str,
    categories: &[String],
    y: std::ops::Range<f64>,
) -> Result<
    ChartContext<'a, BitMapBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    Box<dyn std::error::Error>,
> {
    let n = categories.len() as f64;
    let mut ctx = ChartBuilder::on(root)
        .caption(title, (FONT, 30))
        .margin(20)
        .x_label_area_size(60)
        .y_label_area_size(100)
        .build_cartesian_2d(0.0..n, y)?;
    ctx.configure_mesh()
        .disable_x_mesh()
        .x_labels(categories.len() * 2 + 1)
        .x_label_formatter(&|x: &f64| {
            let i = x.floor() as usize;
            if (x - x.floor() - 0.5).abs() < 0.26 && i < categories.len() {
                categories[i].clone()
            } else {
                String::new()
            }
        })
        .y_desc(y_label)
        .label_style((FONT, 20))
        .axis_desc_style((FONT, 22))
        .draw()?;
    Ok(ctx)
}

/// Draws the legend of `ctx` at the upper right in `font` px and writes `root` out.
fn legend_and_present<'a, 'b: 'a>(
    ctx: &mut ChartContext<'a, BitMapBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    root: &DrawingArea<BitMapBackend<'b>, plotters::coord::Shift>,
    font: u32,
) -> Result<(), Box<dyn std::error::Error>> {
    ctx.configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .label_font((FONT, font))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()?;
    root.present()?;
    Ok(())
}

/// `result` of drawing `path`, its error as a [`PlotError::Draw`].
fn drawn(path: &Path, result: Result<(), Box<dyn std::error::Error>>) -> Result<(), PlotError> {
    result.map_err(|e| PlotError::Draw {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}

/// Writes a grouped bar chart: one group per category, one bar per series in it.
pub fn bar_chart(
    path: &Path,
    title: &str,
    y_label: &str,
    categories: &[String],
    series: &[(String, Vec<f64>)],
) -> Result<(), PlotError> {
    register_font()?;
    let values = series
        .iter()
        .flat_map(|(_, v)| v.iter().copied())
        .filter(|v| v.is_finite());
    let (lo, hi) = values.fold((0.0f64, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
    if categories.is_empty() || series.is_empty() {
        return Err(PlotError::Empty {
            title: title.into(),
        });
    }
    let pad = 0.08 * (hi - lo).max(1e-9);
    let draw = || -> Result<(), Box<dyn std::error::Error>> {
        let root = BitMapBackend::new(path, (WIDTH, HEIGHT)).into_drawing_area();
        root.fill(&WHITE)?;
        let n = categories.len() as f64;
        let mut ctx = category_axes(&root, title, y_label, categories, (lo - pad)..(hi + pad))?;
        let k = series.len() as f64;
        let width = 0.8 / k;
        for (j, (name, vals)) in series.iter().enumerate() {
            let color = PALETTE[j % PALETTE.len()];
            let bars = vals
                .iter()
                .enumerate()
                .filter(|(_, v)| v.is_finite())
                .map(|(i, v)| {
                    let x0 = i as f64 + 0.1 + j as f64 * width;
                    Rectangle::new([(x0, 0.0), (x0 + width * 0.9, *v)], color.filled())
                });
            ctx.draw_series(bars)?
                .label(name.as_str())
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 6), (x + 20, y + 6)], color.filled())
                });
        }
        ctx.draw_series(LineSeries::new(
            vec![(0.0, 0.0), (n, 0.0)],
            BLACK.stroke_width(1),
        ))?;
        legend_and_present(&mut ctx, &root, 20)
    };
    drawn(path, draw())
}

/// Writes a stacked bar chart: one bar per category, each `layers` entry's value for it stacked
/// in order (negative or non-finite values are drawn as 0).
pub fn stacked_bar_chart(
    path: &Path,
    title: &str,
    y_label: &str,
    categories: &[String],
    layers: &[(String, Vec<f64>)],
) -> Result<(), PlotError> {
    register_font()?;
    let height = |i: usize| -> f64 {
        layers
            .iter()
            .map(|(_, v)| {
                v.get(i)
                    .copied()
                    .filter(|x| x.is_finite())
                    .unwrap_or(0.0)
                    .max(0.0)
            })
            .sum()
    };
    let top = (0..categories.len()).map(height).fold(0.0f64, f64::max);
    if categories.is_empty() || layers.is_empty() || top <= 0.0 {
        return Err(PlotError::Empty {
            title: title.into(),
        });
    }
    let draw = || -> Result<(), Box<dyn std::error::Error>> {
        let root = BitMapBackend::new(path, (WIDTH, HEIGHT)).into_drawing_area();
        root.fill(&WHITE)?;
        let mut ctx = category_axes(&root, title, y_label, categories, 0.0..(1.25 * top))?;
        let mut base = vec![0.0; categories.len()];
        for (j, (name, vals)) in layers.iter().enumerate() {
            let color = PALETTE[(j + 1) % PALETTE.len()];
            let mut bars = Vec::new();
            for (i, b) in base.iter_mut().enumerate() {
                let v = vals
                    .get(i)
                    .copied()
                    .filter(|x| x.is_finite())
                    .unwrap_or(0.0);
                let v = v.max(0.0);
                let x0 = i as f64 + 0.15;
                bars.push(Rectangle::new(
                    [(x0, *b), (x0 + 0.7, *b + v)],
                    color.filled(),
                ));
                *b += v;
            }
            ctx.draw_series(bars)?
                .label(name.as_str())
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 6), (x + 20, y + 6)], color.filled())
                });
        }
        legend_and_present(&mut ctx, &root, 18)
    };
    drawn(path, draw())
}
