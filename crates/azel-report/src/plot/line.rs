//! Line charts: titled axes with units, a legend strip below the plot area,
//! optional log-x and horizontal limit lines; several charts can be stacked in
//! one file ([`render_panels`]).

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::legend::{self, Entry, Swatch};
use super::svg::Svg;
use super::{FONT, Format, PlotError, draw_err, ensure_font, format_of, palette, tick_label};

/// Colour of reference lines (spec limits, 0 dB, -180 deg).
const REFERENCE_GREY: RGBColor = RGBColor(110, 110, 110);

/// `(min, max)` of an axis.
type Range = (f64, f64);

/// One named curve.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend entry (also the SVG text tests look for).
    pub name: String,
    /// `(x, y)` points in drawing order; non-finite points break the line.
    pub points: Vec<(f64, f64)>,
    /// Colour; `None` takes the next of [`palette`].
    pub color: Option<RGBColor>,
    /// Line width in pixels (default 2). Use 1 for dense, jagged traces: the
    /// bitmap backend joins wide lines with mitres, which spike at sharp turns.
    pub width: u32,
}

impl Series {
    /// A series with the palette's colour.
    pub fn new(name: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Series {
            name: name.into(),
            points,
            color: None,
            width: 2,
        }
    }
}

/// A horizontal reference line (a spec limit, 0 dB, -180 deg).
#[derive(Debug, Clone, PartialEq)]
pub struct HLine {
    /// Legend entry.
    pub label: String,
    /// Height, in the y axis's unit.
    pub y: f64,
}

/// A line chart. Axis labels should carry units, e.g. `"frequency (rad/s)"`.
#[derive(Debug, Clone, PartialEq)]
pub struct LineChart {
    /// Title above the plot area.
    pub title: String,
    /// x axis label with unit.
    pub x_label: String,
    /// y axis label with unit.
    pub y_label: String,
    /// Logarithmic x axis (every x must then be > 0; others are dropped).
    pub log_x: bool,
    /// The curves.
    pub series: Vec<Series>,
    /// Horizontal lines, drawn dashed-grey with a legend entry each.
    pub hlines: Vec<HLine>,
    /// Size in pixels of a single chart (`render`); panels share the width.
    /// The legend strip below the plot area is part of it.
    pub size: (u32, u32),
}

impl LineChart {
    /// An empty chart, 900 x 450 px, linear axes.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        LineChart {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            log_x: false,
            series: Vec::new(),
            hlines: Vec::new(),
            size: (900, 450),
        }
    }

    /// Adds a horizontal limit line.
    pub fn hline(&mut self, label: impl Into<String>, y: f64) -> &mut Self {
        self.hlines.push(HLine {
            label: label.into(),
            y,
        });
        self
    }

    /// Writes the chart to `path` (`.svg` or `.png`).
    ///
    /// # Errors
    /// [`PlotError`] for an unknown extension, no finite data, or a backend failure.
    pub fn render(&self, path: &Path) -> Result<(), PlotError> {
        render_panels(path, self.size, &[self])
    }

    /// The chart as SVG markup (what [`LineChart::render`] writes to a `.svg`).
    ///
    /// # Errors
    /// As [`LineChart::render`].
    pub fn to_svg_string(&self) -> Result<String, PlotError> {
        ensure_font();
        let path = Path::new("(in memory).svg");
        let mut out = String::new();
        {
            let root = Svg::with_string(&mut out, self.size).into_drawing_area();
            draw_all(&root, &[self], path)?;
        }
        Ok(out)
    }

    /// The legend entries: the series, then the reference lines.
    fn legend_entries(&self) -> Vec<Entry> {
        let mut out: Vec<Entry> = self
            .series
            .iter()
            .enumerate()
            .filter(|(_, s)| !s.name.is_empty())
            .map(|(i, s)| Entry {
                label: s.name.clone(),
                swatch: Swatch::Line(s.color.unwrap_or_else(|| palette(i)), s.width.max(2)),
            })
            .collect();
        out.extend(self.hlines.iter().map(|h| Entry {
            label: h.label.clone(),
            swatch: Swatch::Dashed(REFERENCE_GREY),
        }));
        out
    }

    fn ranges(&self, path: &Path) -> Result<(Range, Range), PlotError> {
        let ok = |x: f64, y: f64| x.is_finite() && y.is_finite() && (!self.log_x || x > 0.0);
        let pts = self
            .series
            .iter()
            .flat_map(|s| s.points.iter())
            .filter(|(x, y)| ok(*x, *y));
        let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for &(x, y) in pts {
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
        for h in &self.hlines {
            if h.y.is_finite() {
                y0 = y0.min(h.y);
                y1 = y1.max(h.y);
            }
        }
        if x0 > x1 || y0 > y1 {
            return Err(PlotError::Data {
                path: path.display().to_string(),
                reason: format!("chart `{}` has no finite points", self.title),
            });
        }
        if x1 <= x0 {
            x1 = if self.log_x { x0 * 10.0 } else { x0 + 1.0 };
        }
        let pad = if y1 > y0 { 0.05 * (y1 - y0) } else { 1.0 };
        Ok(((x0, x1), (y0 - pad, y1 + pad)))
    }

    fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        path: &Path,
    ) -> Result<(), PlotError>
    where
        DB::ErrorType: 'static,
    {
        let ((x0, x1), (y0, y1)) = self.ranges(path)?;
        let e = |err| draw_err(path, err);
        let entries = self.legend_entries();
        let (h_total, strip) = (area.dim_in_pixel().1, legend::height(area, &entries));
        let (plot_area, legend_area) = area.split_vertically(h_total.saturating_sub(strip));
        let mut b = ChartBuilder::on(&plot_area);
        b.caption(&self.title, (FONT, 20))
            .margin_top(8)
            .margin_left(10)
            .margin_bottom(2)
            // Room for half of the last x tick label.
            .margin_right(30)
            .x_label_area_size(44)
            .y_label_area_size(84);
        let keep = |x: f64, y: f64| x.is_finite() && y.is_finite() && (!self.log_x || x > 0.0);
        let y_tol = 1e-6 * (y1 - y0).abs().max(f64::MIN_POSITIVE);
        let x_tol = 1e-6 * (x1 - x0).abs().max(f64::MIN_POSITIVE);
        let y_fmt = move |v: &f64| tick_label(*v, y_tol);
        let log = self.log_x;
        let x_fmt = move |v: &f64| {
            // Log axes: tolerance relative to the tick itself.
            if log {
                tick_label(*v, 1e-9 * v.abs())
            } else {
                tick_label(*v, x_tol)
            }
        };
        macro_rules! body {
            ($chart:ident) => {{
                $chart
                    .configure_mesh()
                    .x_desc(&self.x_label)
                    .y_desc(&self.y_label)
                    .x_label_formatter(&x_fmt)
                    .y_label_formatter(&y_fmt)
                    .label_style((FONT, 13))
                    .axis_desc_style((FONT, 15))
                    .draw()
                    .map_err(e)?;
                for h in &self.hlines {
                    $chart
                        .draw_series(DashedLineSeries::new(
                            vec![(x0, h.y), (x1, h.y)],
                            6,
                            4,
                            REFERENCE_GREY.stroke_width(1),
                        ))
                        .map_err(e)?;
                }
                for (i, s) in self.series.iter().enumerate() {
                    let c = s.color.unwrap_or_else(|| palette(i));
                    let w = s.width.max(1);
                    // Split at non-finite points so gaps stay gaps.
                    let mut segs: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
                    for &(x, y) in &s.points {
                        if keep(x, y) {
                            segs.last_mut().expect("one segment").push((x, y));
                        } else if !segs.last().expect("one segment").is_empty() {
                            segs.push(Vec::new());
                        }
                    }
                    for seg in segs.into_iter().filter(|s| !s.is_empty()) {
                        $chart
                            .draw_series(LineSeries::new(seg, c.stroke_width(w)))
                            .map_err(e)?;
                    }
                }
            }};
        }
        if self.log_x {
            let mut chart = b
                .build_cartesian_2d((x0..x1).log_scale(), y0..y1)
                .map_err(e)?;
            body!(chart);
        } else {
            let mut chart = b.build_cartesian_2d(x0..x1, y0..y1).map_err(e)?;
            body!(chart);
        }
        legend::draw(&legend_area, &entries, path)
    }
}

/// Stacks `charts` vertically in one file of `size` per panel (`.svg` or `.png`):
/// e.g. a Bode plot's magnitude over its phase.
///
/// # Errors
/// As [`LineChart::render`].
pub fn render_panels(
    path: &Path,
    size: (u32, u32),
    charts: &[&LineChart],
) -> Result<(), PlotError> {
    ensure_font();
    let n = u32::try_from(charts.len().max(1)).unwrap_or(u32::MAX);
    let total = (size.0, size.1.saturating_mul(n));
    match format_of(path)? {
        Format::Svg => {
            let root = Svg::new(path, total).into_drawing_area();
            draw_all(&root, charts, path)
        }
        Format::Png => {
            let root = BitMapBackend::new(path, total).into_drawing_area();
            draw_all(&root, charts, path)
        }
    }
}

pub(super) fn draw_all<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    charts: &[&LineChart],
    path: &Path,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(|e| draw_err(path, e))?;
    let areas = root.split_evenly((charts.len().max(1), 1));
    for (c, a) in charts.iter().zip(&areas) {
        c.draw(a, path)?;
    }
    root.present().map_err(|e| draw_err(path, e))
}
