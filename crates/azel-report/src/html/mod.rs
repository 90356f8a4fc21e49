//! The HTML pages: a scenario's `report.html` ([`scenario`]), `index.html` of
//! `azel paper` ([`index`]), a campaign's `report.html` ([`campaign`]) and that of
//! `azel identify` ([`identify`]).
//!
//! Markup is written with `maud`, which escapes every interpolated string by
//! construction (only the inline SVG figures, which plotters wrote as XML, go
//! in as [`PreEscaped`]). The pages are self-contained: CSS in a `<style>`
//! element, figures as inline SVG (the files beside the page are linked for
//! download), nothing fetched. They are well-formed XML as well as HTML (void
//! elements are written with an explicit end tag, `<meta ...></meta>`, which
//! HTML parsers ignore), so tests parse them with an XML parser.

pub mod budget;
pub mod campaign;
pub mod identify;
pub mod index;
pub mod scenario;

use std::path::Path;

use maud::{DOCTYPE, Markup, PreEscaped, html};

use crate::ReportError;
use crate::figures::Figure;
use crate::sc::Summary;
use crate::units::{eng, sig};

const CSS: &str = "body{font-family:system-ui,-apple-system,'Segoe UI',sans-serif;\
max-width:1000px;margin:2em auto;padding:0 1em;color:#222;line-height:1.45}\
h1{font-size:1.6em;margin-bottom:.2em}h2{margin-top:1.8em;border-bottom:1px solid #ccc}\
nav{font-size:.92em;margin-bottom:.6em}\
.wide{overflow-x:auto;max-width:100%}\
table{border-collapse:collapse;margin:.6em 0;font-size:.92em}\
table.full{width:100%}\
td,th{border:1px solid #ccc;padding:.25em .55em;text-align:left;vertical-align:top}\
td{overflow-wrap:break-word}td code{overflow-wrap:anywhere}td.gain{min-width:14em}\
th{background:#f2f2f2}td.num{text-align:right;font-variant-numeric:tabular-nums;\
white-space:nowrap;overflow-wrap:normal}\
.pass{color:#0a6b2d;font-weight:bold}.fail{color:#b00020;font-weight:bold}\
.banner{padding:.6em 1em;border-radius:4px;margin:1em 0}\
.banner.pass{background:#e6f4ea}.banner.fail{background:#fde7ea}\
.warnings{background:#fff4e0;border-left:4px solid #e6a000;padding:.4em 1em}\
figure{margin:1.2em 0}figure svg{max-width:100%;height:auto;border:1px solid #eee}\
figcaption{font-size:.92em;color:#444}pre{background:#f7f7f7;padding:.6em;overflow:auto;\
font-size:.85em}details{margin:.6em 0}code{font-size:.92em}";

/// A whole page: doctype, head with the CSS, and `body`.
pub(crate) fn page(title: &str, body: Markup) -> String {
    html! {
        (DOCTYPE)
        html xmlns="http://www.w3.org/1999/xhtml" lang="en" {
            head {
                meta charset="utf-8" {}
                meta name="viewport" content="width=device-width, initial-scale=1" {}
                title { (title) }
                style { (PreEscaped(CSS)) }
            }
            body { (body) }
        }
    }
    .into_string()
}

/// `pass` or `FAIL`, coloured.
pub(crate) fn verdict(pass: bool) -> Markup {
    html! {
        @if pass { span.pass { "pass" } } @else { span.fail { "FAIL" } }
    }
}

/// A number for a table cell: four significant digits.
pub(crate) fn num(v: f64) -> String {
    eng(v, "1")
}

/// The spec table of some summaries (`with_scenario` adds a first column
/// linking each scenario's page).
pub(crate) fn spec_table(summaries: &[&Summary], with_scenario: bool) -> Markup {
    html! {
        div.wide { table {
            tr {
                @if with_scenario { th { "scenario" } }
                th { "spec" } th { "axis" } th { "value" } th { "limit" } th { "unit" } th { "verdict" }
            }
            @for s in summaries {
                @for v in &s.specs {
                    tr {
                        @if with_scenario {
                            td { a href=(format!("{}/report.html", s.scenario)) { (s.scenario) } }
                        }
                        td { (v.name) }
                        td { (v.axis) }
                        td.num { (sig(v.value, 4)) }
                        td.num { (sig(v.limit, 4)) }
                        td { (v.unit) }
                        td { (verdict(v.pass)) }
                    }
                }
            }
        } }
    }
}

/// An SVG file's markup for inlining (the XML declaration, if any, dropped).
fn inline_svg(dir: &Path, file: &str) -> Result<String, ReportError> {
    let path = dir.join(file);
    let text =
        std::fs::read_to_string(&path).map_err(ReportError::io(&path, "cannot read the figure"))?;
    let body = match text.find("<svg") {
        Some(i) => &text[i..],
        None => &text,
    };
    Ok(body.to_string())
}

/// A figure: heading, the SVG inline, the caption and download links.
/// `dir` holds the files; `prefix` is their folder relative to the page (empty
/// for the page's own folder).
pub(crate) fn figure(
    dir: &Path,
    prefix: &str,
    f: &Figure,
    title: &str,
) -> Result<Markup, ReportError> {
    let svg = inline_svg(dir, &f.svg)?;
    let href = |file: &str| {
        if prefix.is_empty() {
            file.to_string()
        } else {
            format!("{prefix}/{file}")
        }
    };
    Ok(html! {
        figure {
            h3 { (title) }
            (PreEscaped(svg))
            figcaption {
                (f.caption) " "
                a href=(href(&f.svg)) { "SVG" }
                @if let Some(p) = &f.png {
                    " · " a href=(href(p)) { "PNG" }
                }
            }
        }
    })
}

/// Writes `text` to `path` atomically (a temporary file beside it, then a
/// rename: a killed run leaves the old page or the new one, never half of one).
pub(crate) fn write(path: &Path, text: &str) -> Result<(), ReportError> {
    azel_sim::output::write_atomic(path, text.as_bytes())
        .map_err(ReportError::io(path, "cannot write"))
}
