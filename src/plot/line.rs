//! Line charts: every series of a [`Chart`] on linear or logarithmic axes, with a legend.
use std::path::Path;

use plotters::coord::ranged1d::{AsRangedCoord, Ranged, ValueFormatter};
use plotters::prelude::*;

use super::{register_font, Chart, PlotError, FONT, HEIGHT, PALETTE, WIDTH};

/// Finite bounds of all points, padded by 5 % (and widened when flat).
fn bounds(chart: &Chart) -> Option<((f64, f64), (f64, f64))> {
    let pts = chart
        .series
        .iter()
        .flat_map(|s| s.points.iter())
        .filter(|(x, y)| {
            x.is_finite()
                && y.is_finite()
                && (!chart.log_x || *x > 0.0)
                && (!chart.log_y || *y > 0.0)
        });
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    let mut any = false;
    for &(x, y) in pts {
        any = true;
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if !any {
        return None;
    }
    if x1 <= x0 {
        x1 = x0 + 1.0;
    }
    if chart.log_y {
        return Some(((x0, x1), (y0 / 1.5, y1 * 1.5)));
    }
    let pad = if y1 > y0 {
        0.05 * (y1 - y0)
    } else {
        y0.abs().max(1.0) * 0.1
    };
    Some(((x0, x1), (y0 - pad, y1 + pad)))
}

/// Writes `chart` as a PNG at `path`.
pub fn line_chart(path: &Path, chart: &Chart) -> Result<(), PlotError> {
    register_font()?;
    let ((x0, x1), (y0, y1)) = bounds(chart).ok_or_else(|| PlotError::Empty {
        title: chart.title.clone(),
    })?;
    let err = |e: &dyn std::fmt::Display| PlotError::Draw {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    match (chart.log_x, chart.log_y) {
        (false, false) => draw(path, chart, x0..x1, y0..y1),
        (true, false) => draw(path, chart, (x0..x1).log_scale(), y0..y1),
        (false, true) => draw(path, chart, x0..x1, (y0..y1).log_scale()),
        (true, true) => draw(path, chart, (x0..x1).log_scale(), (y0..y1).log_scale()),
    }
    .map_err(|e| err(&e))
}

fn draw<X, Y>(
    path: &Path,
    chart: &Chart,
    x_range: X,
    y_range: Y,
) -> Result<(), Box<dyn std::error::Error>>
where
    X: AsRangedCoord<Value = f64>,
    X::CoordDescType: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: AsRangedCoord<Value = f64>,
    Y::CoordDescType: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let root = BitMapBackend::new(path, (WIDTH, HEIGHT)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut ctx = ChartBuilder::on(&root)
        .caption(&chart.title, (FONT, 30))
        .margin(20)
        .x_label_area_size(60)
        .y_label_area_size(100)
        .build_cartesian_2d(x_range, y_range)?;
    let sci = |v: &f64| format!("{v:.0e}");
    let plain = |v: &f64| {
        let a = v.abs();
        if a != 0.0 && !(1e-3..1e5).contains(&a) {
            format!("{v:.1e}")
        } else {
            let s = format!("{v:.3}");
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        }
    };
    let mut mesh = ctx.configure_mesh();
    if chart.log_y {
        mesh.y_label_formatter(&sci);
    } else {
        mesh.y_label_formatter(&plain);
    }
    mesh.x_label_formatter(&plain);
    mesh.x_desc(chart.x_label.as_str())
        .y_desc(chart.y_label.as_str())
        .label_style((FONT, 20))
        .axis_desc_style((FONT, 22))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    for (i, s) in chart.series.iter().enumerate() {
        let color = if s.grey {
            RGBColor(150, 150, 150)
        } else {
            PALETTE[i % PALETTE.len()]
        };
        let style = ShapeStyle::from(&color).stroke_width(if s.grey { 1 } else { 2 });
        let pts: Vec<(f64, f64)> = s
            .points
            .iter()
            .copied()
            .filter(|(x, y)| {
                x.is_finite()
                    && y.is_finite()
                    && (!chart.log_x || *x > 0.0)
                    && (!chart.log_y || *y > 0.0)
            })
            .collect();
        let anno = if s.dashed {
            ctx.draw_series(DashedLineSeries::new(pts, 10, 6, style))?
        } else {
            ctx.draw_series(LineSeries::new(pts, style))?
        };
        if !s.name.is_empty() {
            // the swatch as the line is drawn: one stroke, or two with a gap for a dashed one
            let (first_end, second_start) = if s.dashed { (12, 18) } else { (15, 15) };
            anno.label(s.name.as_str()).legend(move |(x, y)| {
                EmptyElement::at((x, y))
                    + PathElement::new(vec![(0, 0), (first_end, 0)], color.stroke_width(3))
                    + PathElement::new(vec![(second_start, 0), (30, 0)], color.stroke_width(3))
            });
        }
    }
    ctx.configure_series_labels()
        .position(chart.legend_position())
        .label_font((FONT, 20))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()?;
    root.present()?;
    Ok(())
}
