//! The SVG backend of the plots: the markup plotters-svg 0.3's `SVGBackend`
//! writes, byte for byte, written without its per-attribute allocations.
//!
//! `SVGBackend` formats every attribute into a fresh `String` (`format!` for
//! each coordinate, colour and opacity) before copying it, escaped, into the
//! document: about 6,600 instructions per rectangle; drawing the four Fig. 6
//! maps of `azel run fig10-inertial-lugre` (80 x 80 cells each) took 171 M.
//! This backend writes integers, colours and an opacity of 1 straight into the
//! document and escapes only text: the same maps take 42 M, most of it now
//! plotters' coordinate mapping (callgrind, `HeatMap::render`). Each drawing
//! call produces the element `SVGBackend` produces, with the same attributes in
//! the same order; calls it does not override (`estimate_text_size`,
//! `blit_bitmap`) keep the trait's defaults here too. The tests draw every
//! chart of this crate and each primitive with both backends and compare the
//! documents.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::Path;

use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind,
    FontStyle, FontTransform,
};

/// Where the document goes: a file written by [`DrawingBackend::present`], or a
/// caller's string.
enum Target<'a> {
    File(String, &'a Path),
    Buffer(&'a mut String),
}

/// An SVG document being drawn (see the module doc).
pub struct Svg<'a> {
    target: Target<'a>,
    size: (u32, u32),
    /// Open elements, innermost last.
    open: Vec<&'static str>,
    saved: bool,
}

impl<'a> Svg<'a> {
    /// A document of `size` pixels written to `path` when presented (or dropped).
    pub fn new(path: &'a Path, size: (u32, u32)) -> Self {
        Self::start(Target::File(String::new(), path), size)
    }

    /// A document of `size` pixels appended to `buf`.
    pub fn with_string(buf: &'a mut String, size: (u32, u32)) -> Self {
        Self::start(Target::Buffer(buf), size)
    }

    fn start(target: Target<'a>, size: (u32, u32)) -> Self {
        let mut svg = Svg {
            target,
            size,
            open: Vec::new(),
            saved: false,
        };
        let b = svg.buf();
        b.push_str("<svg");
        uint_attr(b, "width", size.0);
        uint_attr(b, "height", size.1);
        let _ = write!(b, " viewBox=\"0 0 {} {}\"", size.0, size.1);
        b.push_str(" xmlns=\"http://www.w3.org/2000/svg\">\n");
        svg.open.push("svg");
        svg
    }

    fn buf(&mut self) -> &mut String {
        match &mut self.target {
            Target::File(buf, _) => buf,
            Target::Buffer(buf) => buf,
        }
    }
}

/// `key="v"` for an integer (nothing to escape).
fn int_attr(b: &mut String, key: &str, v: i32) {
    b.push(' ');
    b.push_str(key);
    b.push_str("=\"");
    if v < 0 {
        b.push('-');
    }
    push_digits(b, v.unsigned_abs());
    b.push('"');
}

fn uint_attr(b: &mut String, key: &str, v: u32) {
    b.push(' ');
    b.push_str(key);
    b.push_str("=\"");
    push_digits(b, v);
    b.push('"');
}

/// The decimal digits of `v`, as `Display` writes them.
fn push_digits(b: &mut String, mut v: u32) {
    let mut digits = [0u8; 10];
    let mut n = 0;
    loop {
        digits[n] = b'0' + (v % 10) as u8;
        n += 1;
        v /= 10;
        if v == 0 {
            break;
        }
    }
    for &d in digits[..n].iter().rev() {
        b.push(char::from(d));
    }
}

/// `key="#RRGGBB"` (upper-case hex, as `SVGBackend`'s `{:02X}`).
fn color_attr(b: &mut String, key: &str, c: BackendColor) {
    const HEX: &[u8; 16] = b"0123456789ABCDEF";
    b.push(' ');
    b.push_str(key);
    b.push_str("=\"#");
    for v in [c.rgb.0, c.rgb.1, c.rgb.2] {
        b.push(char::from(HEX[usize::from(v >> 4)]));
        b.push(char::from(HEX[usize::from(v & 15)]));
    }
    b.push('"');
}

/// `opacity="alpha"` (`Display` of the `f64`; `1` written directly).
fn opacity_attr(b: &mut String, c: BackendColor) {
    if c.alpha == 1.0 {
        b.push_str(" opacity=\"1\"");
    } else {
        let _ = write!(b, " opacity=\"{}\"", c.alpha);
    }
}

/// `key="value"` with `value` escaped.
fn text_attr(b: &mut String, key: &str, value: &str) {
    b.push(' ');
    b.push_str(key);
    b.push_str("=\"");
    escape(b, value);
    b.push('"');
}

/// `value` with the five XML special characters escaped, as `SVGBackend` does.
fn escape(b: &mut String, value: &str) {
    for c in value.chars() {
        match c {
            '<' => b.push_str("&lt;"),
            '>' => b.push_str("&gt;"),
            '&' => b.push_str("&amp;"),
            '"' => b.push_str("&quot;"),
            '\'' => b.push_str("&apos;"),
            other => b.push(other),
        }
    }
}

/// `points="x,y x,y "` (with the trailing space `SVGBackend` writes).
fn points_attr(b: &mut String, path: impl IntoIterator<Item = BackendCoord>) {
    b.push_str(" points=\"");
    for (x, y) in path {
        if x < 0 {
            b.push('-');
        }
        push_digits(b, x.unsigned_abs());
        b.push(',');
        if y < 0 {
            b.push('-');
        }
        push_digits(b, y.unsigned_abs());
        b.push(' ');
    }
    b.push('"');
}

impl DrawingBackend for Svg<'_> {
    type ErrorType = std::io::Error;

    fn get_size(&self) -> (u32, u32) {
        self.size
    }

    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        Ok(())
    }

    fn present(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        if self.saved {
            return Ok(());
        }
        while let Some(tag) = self.open.pop() {
            let b = self.buf();
            b.push_str("</");
            b.push_str(tag);
            b.push_str(">\n");
        }
        if let Target::File(buf, path) = &self.target {
            std::fs::File::create(path)
                .and_then(|mut f| f.write_all(buf.as_bytes()))
                .map_err(DrawingErrorKind::DrawingError)?;
        }
        self.saved = true;
        Ok(())
    }

    fn draw_pixel(
        &mut self,
        point: BackendCoord,
        color: BackendColor,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        if color.alpha == 0.0 {
            return Ok(());
        }
        let b = self.buf();
        b.push_str("<rect");
        int_attr(b, "x", point.0);
        int_attr(b, "y", point.1);
        b.push_str(" width=\"1\" height=\"1\" stroke=\"none\"");
        opacity_attr(b, color);
        color_attr(b, "fill", color);
        b.push_str("/>\n");
        Ok(())
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        let b = self.buf();
        b.push_str("<line");
        opacity_attr(b, color);
        color_attr(b, "stroke", color);
        uint_attr(b, "stroke-width", style.stroke_width());
        int_attr(b, "x1", from.0);
        int_attr(b, "y1", from.1);
        int_attr(b, "x2", to.0);
        int_attr(b, "y2", to.1);
        b.push_str("/>\n");
        Ok(())
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        let b = self.buf();
        b.push_str("<rect");
        int_attr(b, "x", upper_left.0);
        int_attr(b, "y", upper_left.1);
        int_attr(b, "width", bottom_right.0 - upper_left.0);
        int_attr(b, "height", bottom_right.1 - upper_left.1);
        opacity_attr(b, color);
        if fill {
            color_attr(b, "fill", color);
            b.push_str(" stroke=\"none\"");
        } else {
            b.push_str(" fill=\"none\"");
            color_attr(b, "stroke", color);
        }
        b.push_str("/>\n");
        Ok(())
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        let b = self.buf();
        b.push_str("<polyline fill=\"none\"");
        opacity_attr(b, color);
        color_attr(b, "stroke", color);
        uint_attr(b, "stroke-width", style.stroke_width());
        points_attr(b, path);
        b.push_str("/>\n");
        Ok(())
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        let b = self.buf();
        b.push_str("<polygon");
        opacity_attr(b, color);
        color_attr(b, "fill", color);
        points_attr(b, path);
        b.push_str("/>\n");
        Ok(())
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        let b = self.buf();
        b.push_str("<circle");
        int_attr(b, "cx", center.0);
        int_attr(b, "cy", center.1);
        uint_attr(b, "r", radius);
        opacity_attr(b, color);
        if fill {
            color_attr(b, "fill", color);
            b.push_str(" stroke=\"none\"");
        } else {
            b.push_str(" fill=\"none\"");
            color_attr(b, "stroke", color);
        }
        uint_attr(b, "stroke-width", style.stroke_width());
        b.push_str("/>\n");
        Ok(())
    }

    fn draw_text<S: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        let anchor = style.anchor();
        let text_anchor = match anchor.h_pos {
            HPos::Left => "start",
            HPos::Right => "end",
            HPos::Center => "middle",
        };
        let dy = match anchor.v_pos {
            VPos::Top => "0.76em",
            VPos::Center => "0.5ex",
            VPos::Bottom => "-0.5ex",
        };
        let (x0, y0) = pos;
        let b = self.buf();
        b.push_str("<text");
        int_attr(b, "x", x0);
        int_attr(b, "y", y0);
        text_attr(b, "dy", dy);
        text_attr(b, "text-anchor", text_anchor);
        text_attr(b, "font-family", style.family().as_str());
        let _ = write!(b, " font-size=\"{}\"", style.size() / 1.24);
        opacity_attr(b, color);
        color_attr(b, "fill", color);
        match style.style() {
            FontStyle::Normal => {}
            FontStyle::Bold => b.push_str(" font-weight=\"bold\""),
            other => text_attr(b, "font-style", other.as_str()),
        }
        let degrees = match style.transform() {
            FontTransform::Rotate90 => Some(90),
            FontTransform::Rotate180 => Some(180),
            FontTransform::Rotate270 => Some(270),
            FontTransform::None => None,
        };
        if let Some(d) = degrees {
            let _ = write!(b, " transform=\"rotate({d}, {x0}, {y0})\"");
        }
        b.push_str(">\n");
        escape(b, text);
        b.push_str("\n</text>\n");
        Ok(())
    }
}

impl Drop for Svg<'_> {
    fn drop(&mut self) {
        if !self.saved {
            // As SVGBackend: drop must not panic, so a failed write is ignored
            // here; every caller presents first and reports the error.
            let _ = self.present();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::{BarChart, HeatMap, LineChart, Mark, Series};
    use super::*;
    use plotters::prelude::*;
    use plotters::style::text_anchor::Pos;

    /// Draws the same calls on `SVGBackend` and on [`Svg`], returns both documents.
    fn both(size: (u32, u32), draw: impl Fn(&mut dyn FnMut(Call))) -> (String, String) {
        let (mut theirs, mut ours) = (String::new(), String::new());
        {
            let mut a = SVGBackend::with_string(&mut theirs, size);
            let mut b = Svg::with_string(&mut ours, size);
            draw(&mut |c| {
                c.apply(&mut a).expect("plotters-svg draws");
                c.apply(&mut b).expect("ours draws");
            });
            a.present().expect("presents");
            b.present().expect("presents");
        }
        (theirs, ours)
    }

    /// One backend call with its arguments.
    enum Call {
        Pixel(BackendCoord, BackendColor),
        Line(BackendCoord, BackendCoord, ShapeStyle),
        Rect(BackendCoord, BackendCoord, ShapeStyle, bool),
        Path(Vec<BackendCoord>, ShapeStyle),
        Polygon(Vec<BackendCoord>, ShapeStyle),
        Circle(BackendCoord, u32, ShapeStyle, bool),
        Text(String, Box<TextStyle<'static>>, BackendCoord),
    }

    impl Call {
        fn apply<DB: DrawingBackend>(
            &self,
            db: &mut DB,
        ) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
            match self {
                Call::Pixel(p, c) => db.draw_pixel(*p, *c),
                Call::Line(a, b, s) => db.draw_line(*a, *b, s),
                Call::Rect(a, b, s, f) => db.draw_rect(*a, *b, s, *f),
                Call::Path(p, s) => db.draw_path(p.iter().copied(), s),
                Call::Polygon(p, s) => db.fill_polygon(p.iter().copied(), s),
                Call::Circle(c, r, s, f) => db.draw_circle(*c, *r, s, *f),
                Call::Text(t, s, p) => db.draw_text(t, s.as_ref(), *p),
            }
        }
    }

    fn styles() -> Vec<ShapeStyle> {
        let style = |c: RGBAColor, filled: bool, stroke_width: u32| ShapeStyle {
            color: c,
            filled,
            stroke_width,
        };
        vec![
            style(BLACK.to_rgba(), false, 1),
            style(RGBColor(0, 114, 178).to_rgba(), false, 3),
            style(RGBColor(253, 231, 37).to_rgba(), true, 1),
            style(RGBColor(10, 11, 12).mix(0.3), false, 2),
            style(RGBColor(255, 0, 255).mix(0.0), true, 1),
            style(WHITE.mix(0.125), true, 0),
        ]
    }

    #[test]
    fn every_primitive_is_plotters_svg_s_markup() {
        super::super::ensure_font();
        let points = vec![(0, 0), (-5, 17), (123_456, -7), (i32::MAX, i32::MIN)];
        let (theirs, ours) = both((900, 720), |call| {
            for s in styles() {
                call(Call::Pixel((3, -4), s.color.to_backend_color()));
                call(Call::Line((-1, 2), (300, 400), s));
                for fill in [true, false] {
                    call(Call::Rect((94, 636), (102, 643), s, fill));
                    call(Call::Rect((-10, -20), (0, 0), s, fill));
                    call(Call::Circle((50, 60), 7, s, fill));
                }
                call(Call::Path(points.clone(), s));
                call(Call::Polygon(points.clone(), s));
                call(Call::Path(Vec::new(), s));
            }
            for (h, v) in [
                (HPos::Left, VPos::Top),
                (HPos::Center, VPos::Center),
                (HPos::Right, VPos::Bottom),
            ] {
                for t in [
                    FontTransform::None,
                    FontTransform::Rotate90,
                    FontTransform::Rotate180,
                    FontTransform::Rotate270,
                ] {
                    for style in [FontStyle::Normal, FontStyle::Bold, FontStyle::Italic] {
                        let ts = TextStyle::from((super::super::FONT, 13.0, style))
                            .pos(Pos::new(h, v))
                            .transform(t.clone())
                            .color(&RGBColor(1, 2, 3));
                        call(Call::Text(
                            "K_i <max> & \"p\" 'q' µrad".into(),
                            Box::new(ts),
                            (-3, 40),
                        ));
                    }
                }
            }
        });
        assert!(theirs.len() > 10_000, "{} bytes", theirs.len());
        assert_eq!(ours, theirs);
    }

    /// Draws `$body` on `SVGBackend` and on [`Svg`] (as `$root`); both documents.
    macro_rules! both_documents {
        ($size:expr, |$root:ident| $body:expr) => {{
            let (mut theirs, mut ours) = (String::new(), String::new());
            {
                let $root = SVGBackend::with_string(&mut theirs, $size).into_drawing_area();
                $body.expect("plotters-svg draws");
            }
            {
                let $root = Svg::with_string(&mut ours, $size).into_drawing_area();
                $body.expect("ours draws");
            }
            (theirs, ours)
        }};
    }

    fn series(name: &str, a: f64, n: u32) -> Series {
        Series::new(
            name,
            (0..=n)
                .map(|k| {
                    let t = f64::from(k) / 20.0;
                    (
                        t + 0.01,
                        a * (t * 3.0).sin() + if k == n / 2 { f64::NAN } else { 0.0 },
                    )
                })
                .collect(),
        )
    }

    #[test]
    fn every_chart_is_plotters_svg_s_markup() {
        super::super::ensure_font();
        let path = Path::new("(in memory).svg");
        // Line charts: linear and log x, reference lines, a broken curve, panels.
        let mut a = LineChart::new("Pointing <error> & \"rate\"", "time (s)", "error (mrad)");
        a.series = vec![series("azimuth", 0.3, 400), series("elevation", -0.2, 400)];
        a.series[1].width = 1;
        a.hline("spec +0.2 mrad", 0.2);
        let mut b = a.clone();
        b.log_x = true;
        b.title = "Bode".into();
        for charts in [vec![&a], vec![&a, &b]] {
            let size = (900, 450 * charts.len() as u32);
            let (theirs, ours) = both_documents!(size, |root| super::super::line::draw_all(
                &root, &charts, path
            ));
            assert!(theirs.len() > 20_000, "{} bytes", theirs.len());
            assert!(ours == theirs, "line charts differ");
        }
        // A heat map with unstable (NaN) and +inf cells, a curve leaving it, a mark.
        let n = 30;
        let axis: Vec<f64> = (0..n).map(|k| f64::from(k) * 0.1).collect();
        let values: Vec<f64> = (0..n * n)
            .map(|k| match k % 97 {
                0 => f64::NAN,
                1 => f64::INFINITY,
                _ => f64::from(k).sin() * 60.0,
            })
            .collect();
        let map = HeatMap {
            title: "map".into(),
            x_label: "K_p (V s/rad)".into(),
            y_label: "K_i (V/rad)".into(),
            value_label: "phase margin (deg)".into(),
            nan_label: "unstable".into(),
            x: axis.clone(),
            y: axis,
            values,
            range: None,
            curves: vec![
                Series::new("boundary (14)", vec![(0.0, 3.5), (1.0, 2.0), (5.0, -1.0)]),
                series("other", 1.0, 40),
            ],
            marks: vec![Mark {
                label: "design".into(),
                x: 1.2,
                y: 0.7,
            }],
            size: (900, 720),
        };
        let (theirs, ours) = both_documents!(map.size, |root| map.draw(&root, path));
        assert!(theirs.matches("<rect").count() > n as usize * n as usize);
        assert!(ours == theirs, "heat maps differ");
        // A bar chart with a missing bar.
        let bars = BarChart {
            title: "budget".into(),
            x_label: "RMS (mrad)".into(),
            categories: vec!["gyro noise".into(), "encoder".into(), "base motion".into()],
            groups: vec!["azimuth".into(), "elevation".into()],
            values: vec![vec![0.1, 0.2], vec![f64::NAN, 0.05], vec![0.3, 0.01]],
            width: 800,
        };
        let size = (bars.width, 130 + 34 * 3);
        let (theirs, ours) = both_documents!(size, |root| bars.draw(&root, path));
        assert!(theirs.contains("<rect"));
        assert!(ours == theirs, "bar charts differ");
    }

    #[test]
    fn the_digits_are_display_s() {
        for v in [0u32, 1, 9, 10, 99, 100, 12_345, u32::MAX] {
            let mut s = String::new();
            push_digits(&mut s, v);
            assert_eq!(s, v.to_string());
        }
        for v in [0i32, -1, 7, -2_147_483_648, 2_147_483_647] {
            let mut s = String::new();
            int_attr(&mut s, "x", v);
            assert_eq!(s, format!(" x=\"{v}\""));
        }
    }

    #[test]
    fn a_file_is_written_when_presented() {
        let tmp = tempfile::tempdir().expect("tmp");
        let p = tmp.path().join("a.svg");
        {
            let mut svg = Svg::new(&p, (10, 20));
            svg.draw_rect((1, 2), (3, 4), &Color::filled(&BLACK), true)
                .expect("draws");
            svg.present().expect("writes");
        }
        let (theirs, _) = both((10, 20), |call| {
            call(Call::Rect((1, 2), (3, 4), Color::filled(&BLACK), true));
        });
        assert_eq!(std::fs::read_to_string(&p).expect("reads"), theirs);
        let missing = tmp.path().join("no-such-folder").join("a.svg");
        let mut svg = Svg::new(&missing, (10, 20));
        assert!(svg.present().is_err(), "an unwritable path is an error");
    }
}
