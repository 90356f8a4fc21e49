//! Grouped horizontal bar charts: one row per category (an error source), one
//! bar per group (an axis) in it, the value along x with its unit; the category
//! names right-aligned left of the plot area, the groups in a legend below.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::legend::{self, Entry, Swatch};
use super::svg::Svg;
use super::{FONT, Format, PlotError, draw_err, ensure_font, format_of, palette, tick_label};

/// A grouped horizontal bar chart.
#[derive(Debug, Clone, PartialEq)]
pub struct BarChart {
    /// Title above the plot area.
    pub title: String,
    /// x axis label with unit.
    pub x_label: String,
    /// Row names, top to bottom.
    pub categories: Vec<String>,
    /// Group names (the legend), one bar per group in each row.
    pub groups: Vec<String>,
    /// `values[row][group]`, in the x axis's unit (non-finite: no bar).
    pub values: Vec<Vec<f64>>,
    /// Width in pixels (the height follows the row count).
    pub width: u32,
}

impl BarChart {
    /// Writes the chart to `path` (`.svg` or `.png`).
    ///
    /// # Errors
    /// [`PlotError`] for an unknown extension, no finite positive value, or a
    /// backend failure.
    pub fn render(&self, path: &Path) -> Result<(), PlotError> {
        ensure_font();
        let size = (self.width, 130 + 34 * self.categories.len().max(1) as u32);
        match format_of(path)? {
            Format::Svg => self.draw(&Svg::new(path, size).into_drawing_area(), path),
            Format::Png => self.draw(&BitMapBackend::new(path, size).into_drawing_area(), path),
        }
    }

    pub(super) fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        path: &Path,
    ) -> Result<(), PlotError>
    where
        DB::ErrorType: 'static,
    {
        let e = |err| draw_err(path, err);
        let top = self
            .values
            .iter()
            .flatten()
            .filter(|v| v.is_finite())
            .fold(0.0f64, |a, &v| a.max(v));
        if top <= 0.0 {
            return Err(PlotError::Data {
                path: path.display().to_string(),
                reason: format!("bar chart `{}` has no positive value", self.title),
            });
        }
        root.fill(&WHITE).map_err(e)?;
        let entries: Vec<Entry> = self
            .groups
            .iter()
            .enumerate()
            .map(|(i, g)| Entry {
                label: g.clone(),
                swatch: Swatch::Line(palette(i), 8),
            })
            .collect();
        let h_total = root.dim_in_pixel().1;
        let strip = legend::height(root, &entries);
        let (plot_area, legend_area) = root.split_vertically(h_total.saturating_sub(strip));
        let rows = self.categories.len().max(1) as f64;
        let x1 = 1.08 * top;
        let x_tol = 1e-6 * x1;
        let x_fmt = move |v: &f64| tick_label(*v, x_tol);
        let mut chart = ChartBuilder::on(&plot_area)
            .caption(&self.title, (FONT, 20))
            .margin_top(8)
            .margin_left(10)
            .margin_right(30)
            .x_label_area_size(44)
            .y_label_area_size(190)
            .build_cartesian_2d(0.0..x1, 0.0..rows)
            .map_err(e)?;
        chart
            .configure_mesh()
            .x_desc(&self.x_label)
            .x_label_formatter(&x_fmt)
            .y_labels(0)
            .disable_y_mesh()
            .label_style((FONT, 13))
            .axis_desc_style((FONT, 15))
            .draw()
            .map_err(e)?;
        let n_groups = self.groups.len().max(1) as f64;
        let band = 0.7 / n_groups;
        for (r, row) in self.values.iter().enumerate() {
            // Row 0 at the top.
            let y_top = rows - r as f64 - 0.15;
            for (g, &v) in row.iter().enumerate() {
                if !v.is_finite() || v <= 0.0 {
                    continue;
                }
                let (y0, y1) = (y_top - (g as f64 + 1.0) * band, y_top - g as f64 * band);
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(0.0, y0), (v.min(x1), y1)],
                        palette(g).filled(),
                    )))
                    .map_err(e)?;
            }
        }
        let style = TextStyle::from((FONT, 14).into_font())
            .pos(Pos::new(HPos::Right, VPos::Center))
            .color(&BLACK);
        for (r, name) in self.categories.iter().enumerate() {
            let (px, py) = chart.backend_coord(&(0.0, rows - r as f64 - 0.5));
            plot_area
                .draw(&Text::new(name.clone(), (px - 8, py), style.clone()))
                .map_err(e)?;
        }
        legend::draw(&legend_area, &entries, path)?;
        root.present().map_err(e)
    }
}
