//! Heat maps: one coloured cell per row and column on a diverging scale, with a colour bar.
use std::path::Path;

use plotters::prelude::*;

use super::{register_font, PlotError, FONT};

/// A heat map: one coloured cell per row and column with its text printed in it, and a colour
/// bar. Values are coloured on a diverging scale centred at 0 (blue below, red above, white at
/// 0), saturating at ±`limit`; a cell without a value is grey.
#[derive(Clone, Debug)]
pub struct HeatMap {
    /// Title.
    pub title: String,
    /// Row labels, top to bottom.
    pub rows: Vec<String>,
    /// Column labels, left to right.
    pub columns: Vec<String>,
    /// Row axis name.
    pub row_label: String,
    /// Column axis name.
    pub column_label: String,
    /// `values[row][column]`, `None`: no value.
    pub values: Vec<Vec<Option<f64>>>,
    /// Text in each cell (first line large, the rest small).
    pub text: Vec<Vec<String>>,
    /// Colour-bar title with unit (short: the bar is 200 px wide).
    pub scale_label: String,
    /// Saturation of the colour scale (> 0).
    pub limit: f64,
    /// Colour-bar tick formatter scale: ticks are printed as `value · tick_scale`.
    pub tick_scale: f64,
}

/// The diverging colour of `v` in `[-limit, limit]`: blue, white, red.
fn diverging(v: f64, limit: f64) -> RGBColor {
    let t = (v / limit).clamp(-1.0, 1.0);
    let (end, t) = if t < 0.0 {
        ((33.0, 102.0, 172.0), -t)
    } else {
        ((178.0, 24.0, 43.0), t)
    };
    let mix = |w: f64, e: f64| (w + (e - w) * t).round() as u8;
    RGBColor(mix(247.0, end.0), mix(247.0, end.1), mix(247.0, end.2))
}

/// Writes `map` as a PNG at `path`; its size grows with the number of cells.
pub fn heat_map(path: &Path, map: &HeatMap) -> Result<(), PlotError> {
    register_font()?;
    let (n_rows, n_cols) = (map.rows.len(), map.columns.len());
    if n_rows == 0 || n_cols == 0 || !map.limit.is_finite() || map.limit <= 0.0 {
        return Err(PlotError::Empty {
            title: map.title.clone(),
        });
    }
    let row_area = 30
        + 11 * map
            .rows
            .iter()
            .map(|r| r.chars().count())
            .max()
            .unwrap_or(4) as u32;
    let cell_w = 150u32.max(
        12 * map
            .columns
            .iter()
            .map(|c| c.chars().count())
            .max()
            .unwrap_or(4) as u32
            + 10,
    );
    // wide enough for the title at 26 px (about 13 px a character)
    let title_w = 13 * map.title.chars().count() as u32 + 60;
    let width = (row_area + cell_w * n_cols as u32 + 260)
        .max(700)
        .max(title_w);
    let height = 200 + 90 * n_rows as u32;
    let draw = || -> Result<(), Box<dyn std::error::Error>> {
        let root = BitMapBackend::new(path, (width, height)).into_drawing_area();
        root.fill(&WHITE)?;
        let (left, right) = root.split_horizontally(width - 200);
        let rows = map.rows.clone();
        let cols = map.columns.clone();
        let mut ctx = ChartBuilder::on(&left)
            .caption(&map.title, (FONT, 26))
            .margin(20)
            .x_label_area_size(70)
            .y_label_area_size(row_area)
            .build_cartesian_2d(0.0..n_cols as f64, 0.0..n_rows as f64)?;
        let centre = |x: f64| (x - x.floor() - 0.5).abs() < 0.26;
        ctx.configure_mesh()
            .disable_mesh()
            .x_labels(n_cols * 2 + 1)
            .y_labels(n_rows * 2 + 1)
            .x_label_formatter(&|x: &f64| {
                let i = x.floor() as usize;
                if centre(*x) && i < cols.len() {
                    cols[i].clone()
                } else {
                    String::new()
                }
            })
            .y_label_formatter(&|y: &f64| {
                // row 0 at the top
                let i = y.floor() as usize;
                if centre(*y) && i < rows.len() {
                    rows[rows.len() - 1 - i].clone()
                } else {
                    String::new()
                }
            })
            .x_desc(map.column_label.as_str())
            .y_desc(map.row_label.as_str())
            .label_style((FONT, 20))
            .axis_desc_style((FONT, 22))
            .draw()?;
        for (r, row) in map.values.iter().enumerate() {
            let y = (n_rows - 1 - r) as f64;
            for (c, v) in row.iter().enumerate() {
                let x = c as f64;
                let color = v.map_or(RGBColor(200, 200, 200), |v| diverging(v, map.limit));
                ctx.draw_series(std::iter::once(Rectangle::new(
                    [(x, y), (x + 1.0, y + 1.0)],
                    color.filled(),
                )))?;
                ctx.draw_series(std::iter::once(Rectangle::new(
                    [(x, y), (x + 1.0, y + 1.0)],
                    WHITE.stroke_width(2),
                )))?;
                let dark = v.is_some_and(|v| (v / map.limit).abs() > 0.6);
                let ink = if dark { WHITE } else { BLACK };
                let lines = map
                    .text
                    .get(r)
                    .and_then(|t| t.get(c))
                    .cloned()
                    .unwrap_or_default();
                let lines: Vec<&str> = lines.lines().collect();
                let n = lines.len() as f64;
                for (k, line) in lines.iter().enumerate() {
                    let size = if k == 0 { 22 } else { 15 };
                    let style = TextStyle::from((FONT, size).into_font()).color(&ink).pos(
                        plotters::style::text_anchor::Pos::new(
                            plotters::style::text_anchor::HPos::Center,
                            plotters::style::text_anchor::VPos::Center,
                        ),
                    );
                    let dy = 0.5 + (n - 1.0) * 0.14 - k as f64 * 0.28;
                    ctx.draw_series(std::iter::once(Text::new(
                        line.to_string(),
                        (x + 0.5, y + dy),
                        style,
                    )))?;
                }
            }
        }
        // the colour bar
        let lim = map.limit;
        let scale = map.tick_scale;
        let mut bar = ChartBuilder::on(&right)
            .margin_top(80)
            .margin_bottom(90)
            .margin_right(20)
            .y_label_area_size(70)
            .caption(map.scale_label.as_str(), (FONT, 18))
            .build_cartesian_2d(0.0..1.0, -lim..lim)?;
        bar.configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_labels(9)
            .y_label_formatter(&|v: &f64| match v * scale {
                t if t.abs() < 1e-9 => "0".into(),
                t => format!("{t:+.0}"),
            })
            .label_style((FONT, 16))
            .draw()?;
        let steps = 100;
        bar.draw_series((0..steps).map(|i| {
            let a = -lim + 2.0 * lim * i as f64 / steps as f64;
            let b = a + 2.0 * lim / steps as f64;
            Rectangle::new([(0.0, a), (1.0, b)], diverging(0.5 * (a + b), lim).filled())
        }))?;
        root.present()?;
        Ok(())
    };
    draw().map_err(|e| PlotError::Draw {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}
