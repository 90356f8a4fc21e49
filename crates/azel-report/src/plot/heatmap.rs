//! Heat maps over a rectangular grid with overlaid curves and marked points,
//! and a colour bar: the phase-margin map of Fig. 6 with the boundary (14) and
//! the design point.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::legend::{self, Entry, Swatch};
use super::svg::Svg;
use super::{
    FONT, Format, PlotError, Series, draw_err, ensure_font, format_of, palette, tick_label,
};

/// A marked point (e.g. the design point), drawn as a labelled cross.
#[derive(Debug, Clone, PartialEq)]
pub struct Mark {
    /// Legend entry.
    pub label: String,
    /// Position, x.
    pub x: f64,
    /// Position, y.
    pub y: f64,
}

/// Values on the grid `x[i] x y[j]`, coloured by value.
///
/// `values[j * x.len() + i]` is the value at `(x[i], y[j])` (row-major in `y`,
/// the layout of `azel_design::map::PhaseMap`). `NaN` cells are drawn grey and
/// named by `nan_label` in the caption (e.g. "unstable"); `+inf` cells take the
/// top colour.
#[derive(Debug, Clone, PartialEq)]
pub struct HeatMap {
    /// Title.
    pub title: String,
    /// x axis label with unit.
    pub x_label: String,
    /// y axis label with unit.
    pub y_label: String,
    /// What the colour means, with unit (colour-bar label).
    pub value_label: String,
    /// Meaning of `NaN` cells.
    pub nan_label: String,
    /// Grid columns, ascending.
    pub x: Vec<f64>,
    /// Grid rows, ascending.
    pub y: Vec<f64>,
    /// Cell values (layout above).
    pub values: Vec<f64>,
    /// Colour range `(lo, hi)`; `None` takes the finite values' range.
    pub range: Option<(f64, f64)>,
    /// Curves drawn over the map (clipped to it), each cased in black so a light
    /// colour shows on the light end of the colour map too. The first curve
    /// without a colour is white, the others take [`palette`].
    pub curves: Vec<Series>,
    /// Marked points.
    pub marks: Vec<Mark>,
    /// Size in pixels.
    pub size: (u32, u32),
}

/// A perceptually ordered colour for `t` in `[0, 1]` (a viridis approximation).
pub fn colormap(t: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        1.0
    };
    let s = t * (STOPS.len() - 1) as f64;
    let k = (s.floor() as usize).min(STOPS.len() - 2);
    let f = s - k as f64;
    let (a, b) = (STOPS[k], STOPS[k + 1]);
    let mix = |p: f64, q: f64| (p + (q - p) * f).round().clamp(0.0, 255.0) as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

impl HeatMap {
    /// Writes the map to `path` (`.svg` or `.png`).
    ///
    /// # Errors
    /// [`PlotError`] for an unknown extension, a grid whose sizes do not match
    /// `values`, fewer than 2 points per axis, or a backend failure.
    pub fn render(&self, path: &Path) -> Result<(), PlotError> {
        self.check(path)?;
        match format_of(path)? {
            Format::Svg => self.draw(&Svg::new(path, self.size).into_drawing_area(), path),
            Format::Png => self.draw(
                &BitMapBackend::new(path, self.size).into_drawing_area(),
                path,
            ),
        }
    }

    /// The SVG document [`HeatMap::render`] writes to an `.svg` `path`, drawn in
    /// memory (so that it can be drawn before its folder may be written).
    ///
    /// # Errors
    /// As [`HeatMap::render`], naming `path`.
    pub fn render_svg(&self, path: &Path) -> Result<String, PlotError> {
        self.check(path)?;
        let mut doc = String::new();
        self.draw(
            &Svg::with_string(&mut doc, self.size).into_drawing_area(),
            path,
        )?;
        Ok(doc)
    }

    fn check(&self, path: &Path) -> Result<(), PlotError> {
        ensure_font();
        let (nx, ny) = (self.x.len(), self.y.len());
        if nx < 2 || ny < 2 || self.values.len() != nx * ny {
            return Err(PlotError::Data {
                path: path.display().to_string(),
                reason: format!(
                    "heat map `{}`: {nx} x {ny} grid with {} values (need >= 2 x 2 and one value per cell)",
                    self.title,
                    self.values.len()
                ),
            });
        }
        Ok(())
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
        root.fill(&WHITE).map_err(e)?;
        let (lo, hi) = self.range.unwrap_or_else(|| {
            self.values
                .iter()
                .filter(|v| v.is_finite())
                .fold((f64::MAX, f64::MIN), |(a, b), &v| (a.min(v), b.max(v)))
        });
        let (lo, hi) = if lo < hi {
            (lo, hi)
        } else {
            (lo - 1.0, lo + 1.0)
        };
        let t = |v: f64| (v - lo) / (hi - lo);
        let colour = |k: usize, c: &Series| {
            c.color
                .unwrap_or_else(|| if k == 0 { WHITE } else { palette(k) })
        };
        let red = RGBColor(220, 20, 60);
        let mut entries: Vec<Entry> = self
            .curves
            .iter()
            .enumerate()
            .map(|(k, c)| Entry {
                label: c.name.clone(),
                swatch: Swatch::Cased(colour(k, c)),
            })
            .collect();
        entries.extend(self.marks.iter().map(|m| Entry {
            label: m.label.clone(),
            swatch: Swatch::Cross(red),
        }));
        let strip = legend::height(root, &entries);
        let (top, legend_area) = root.split_vertically(self.size.1.saturating_sub(strip));
        let (main, bar) = top.split_horizontally(self.size.0.saturating_sub(110));
        let (nx, ny) = (self.x.len(), self.y.len());
        // Cell edges: midpoints between grid values, extended by half a step at the ends.
        let edges = |v: &[f64]| -> Vec<f64> {
            let n = v.len();
            let mut out = Vec::with_capacity(n + 1);
            out.push(v[0] - 0.5 * (v[1] - v[0]));
            for k in 1..n {
                out.push(0.5 * (v[k - 1] + v[k]));
            }
            out.push(v[n - 1] + 0.5 * (v[n - 1] - v[n - 2]));
            out
        };
        let (xe, ye) = (edges(&self.x), edges(&self.y));
        let x_tol = 1e-6 * (xe[nx] - xe[0]).abs();
        let y_tol = 1e-6 * (ye[ny] - ye[0]).abs();
        let x_fmt = move |v: &f64| tick_label(*v, x_tol);
        let y_fmt = move |v: &f64| tick_label(*v, y_tol);
        let mut chart = ChartBuilder::on(&main)
            .caption(
                format!("{} (grey: {})", self.title, self.nan_label),
                (FONT, 18),
            )
            .margin_top(8)
            .margin_left(10)
            .margin_bottom(2)
            .margin_right(24)
            .x_label_area_size(44)
            .y_label_area_size(84)
            .build_cartesian_2d(xe[0]..xe[nx], ye[0]..ye[ny])
            .map_err(e)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .x_label_formatter(&x_fmt)
            .y_label_formatter(&y_fmt)
            .label_style((FONT, 13))
            .axis_desc_style((FONT, 15))
            .draw()
            .map_err(e)?;
        let grey = RGBColor(190, 190, 190);
        chart
            .draw_series((0..ny).flat_map(|j| {
                let (xe, ye) = (&xe, &ye);
                (0..nx).map(move |i| {
                    let v = self.values[j * nx + i];
                    let c = if v.is_nan() { grey } else { colormap(t(v)) };
                    Rectangle::new([(xe[i], ye[j]), (xe[i + 1], ye[j + 1])], c.filled())
                })
            }))
            .map_err(e)?;
        let (x0, x1, y0, y1) = (xe[0], xe[nx], ye[0], ye[ny]);
        let inside = |&(x, y): &(f64, f64)| {
            x.is_finite() && y.is_finite() && x >= x0 && x <= x1 && y >= y0 && y <= y1
        };
        for (k, c) in self.curves.iter().enumerate() {
            let col = colour(k, c);
            // Split where the curve leaves the map, so no chord is drawn across it.
            let mut segs: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
            for p in &c.points {
                if inside(p) {
                    segs.last_mut().expect("one segment").push(*p);
                } else if !segs.last().expect("one segment").is_empty() {
                    segs.push(Vec::new());
                }
            }
            for seg in segs.into_iter().filter(|s| !s.is_empty()) {
                chart
                    .draw_series(LineSeries::new(seg.clone(), BLACK.stroke_width(6)))
                    .map_err(e)?;
                chart
                    .draw_series(LineSeries::new(seg, col.stroke_width(3)))
                    .map_err(e)?;
            }
        }
        for m in &self.marks {
            chart
                .draw_series(std::iter::once(Cross::new(
                    (m.x, m.y),
                    9,
                    WHITE.stroke_width(6),
                )))
                .map_err(e)?;
            chart
                .draw_series(std::iter::once(Cross::new(
                    (m.x, m.y),
                    8,
                    red.stroke_width(3),
                )))
                .map_err(e)?;
        }
        legend::draw(&legend_area, &entries, path)?;
        // Colour bar.
        let mut cb = ChartBuilder::on(&bar)
            .margin_top(40)
            .margin_bottom(52)
            .margin_right(8)
            .y_label_area_size(50)
            .build_cartesian_2d(0.0..1.0, lo..hi)
            .map_err(e)?;
        cb.configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_desc(&self.value_label)
            .y_label_formatter(&|v: &f64| tick_label(*v, 1e-6 * (hi - lo)))
            .label_style((FONT, 12))
            .axis_desc_style((FONT, 13))
            .draw()
            .map_err(e)?;
        let steps = 64;
        cb.draw_series((0..steps).map(|k| {
            let a = lo + (hi - lo) * k as f64 / steps as f64;
            let b = lo + (hi - lo) * (k + 1) as f64 / steps as f64;
            Rectangle::new([(0.0, a), (1.0, b)], colormap(t(0.5 * (a + b))).filled())
        }))
        .map_err(e)?;
        root.present().map_err(e)
    }
}
