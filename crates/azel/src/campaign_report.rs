//! `report.html` of a campaign: pass rates with their 95 % Wilson intervals, the
//! distribution of the pointing error (a histogram per controller, with the spec
//! limit), the worst case of each controller and how to re-run it alone, the
//! paired comparison, and the parameters that move the error most. Same page rules
//! as the scenario reports ([`crate::report`]): self-contained XHTML, inline SVG,
//! every string escaped.

use std::fmt::Write as _;
use std::path::Path;

use azel_campaign::spec::Campaign;
use azel_campaign::summary::CampaignSummary;

use crate::figures::Figure;
use crate::plot::{LineChart, PlotError, Series};
use crate::report::{esc, figure_html, head, num};

/// Writes `dir/pointing-histogram.svg` (and `.png`) and `dir/report.html`.
pub(crate) fn write(dir: &Path, c: &Campaign, s: &CampaignSummary) -> std::io::Result<()> {
    let limit = c
        .base
        .control
        .as_ref()
        .map(|k| k.specs.inertial_pointing_mrad);
    let mut figs = Vec::new();
    let chart = histogram_chart(s, limit);
    let drawn = chart
        .render(&dir.join("pointing-histogram.svg"))
        .and_then(|()| chart.render(&dir.join("pointing-histogram.png")));
    match drawn {
        Ok(()) => figs.push(Figure {
            svg: "pointing-histogram.svg".into(),
            png: Some("pointing-histogram.png".into()),
            title: "Distribution of the worst spec value per run".into(),
            caption: "For each controller, how many runs (sampled plants) ended with a \
                      given worst spec value (the larger of the two axes). A controller \
                      robust to the dispersions keeps its bars narrow and left of the \
                      spec limit."
                .into(),
        }),
        // No completed run (or no spread): the page says so in the tables instead.
        Err(PlotError::Data { .. }) => {}
        Err(e) => return Err(std::io::Error::other(e.to_string())),
    }
    let mut o = head(&format!("azel campaign {}", s.campaign));
    let _ = writeln!(
        o,
        "<h1>Campaign <code>{}</code></h1>\n<p>Base scenario <code>{}</code>, {} s per run, \
         seed {}; {} of {} runs done ({} with a static level raised to its Coulomb level). \
         Each run samples one plant and simulates it with every controller; the \
         controllers keep the gains designed for the nominal plant.</p>",
        esc(&s.campaign),
        esc(&s.base),
        num(s.duration_s),
        s.seed,
        s.runs_done,
        s.runs_planned,
        s.runs_clipped
    );
    o.push_str("<h2>Pass rates</h2>\n<table>\n<tr><th>controller</th><th>spec</th><th>pass rate</th><th>95 % interval (Wilson)</th><th>passed / runs</th></tr>\n");
    for cs in &s.controllers {
        let rows = std::iter::once(("every spec".to_string(), &cs.pass_all))
            .chain(cs.pass.iter().map(|(k, r)| (k.clone(), r)));
        for (name, r) in rows {
            let _ = writeln!(
                o,
                "<tr><td>{}</td><td>{}</td><td class=\"num\">{:.1} %</td><td class=\"num\">{:.1} – {:.1} %</td><td class=\"num\">{} / {}</td></tr>",
                esc(&cs.controller),
                esc(&name),
                100.0 * r.rate,
                100.0 * r.ci95_low,
                100.0 * r.ci95_high,
                r.pass,
                r.runs
            );
        }
    }
    o.push_str("</table>\n");
    for p in &s.paired {
        let _ = writeln!(
            o,
            "<p>On the same plants, <code>{}</code> has the smaller worst spec value in {} of {} runs \
             ({:.1} – {:.1} %); {} plants pass only with <code>{}</code>, {} only with <code>{}</code>.</p>",
            esc(&p.a),
            p.a_better.pass,
            p.a_better.runs,
            100.0 * p.a_better.ci95_low,
            100.0 * p.a_better.ci95_high,
            p.only_a_passes,
            esc(&p.a),
            p.only_b_passes,
            esc(&p.b)
        );
    }
    for f in &figs {
        figure_html(&mut o, dir, f)?;
    }
    o.push_str("<h2>Worst spec value per run</h2>\n<table>\n<tr><th>controller</th><th>runs</th><th>min</th><th>median</th><th>p90</th><th>p95</th><th>p99</th><th>max</th><th>worst run</th></tr>\n");
    for cs in &s.controllers {
        if let Some(d) = &cs.worst_spec_value {
            let _ = writeln!(
                o,
                "<tr><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td></tr>",
                esc(&cs.controller),
                d.count,
                num(d.min),
                num(d.p50),
                num(d.p90),
                num(d.p95),
                num(d.p99),
                num(d.max),
                d.max_run
            );
        }
    }
    o.push_str("</table>\n<h2>Worst cases, to re-run alone</h2>\n<ul>\n");
    for cs in &s.controllers {
        if let Some(w) = &cs.worst {
            let _ = writeln!(
                o,
                "<li><code>{}</code>: run {} (seed {}), worst spec value {}: <code>azel run {}</code></li>",
                esc(&cs.controller),
                w.run,
                w.seed,
                w.value.map_or("—".into(), num),
                esc(&w.scenario_file)
            );
        }
    }
    o.push_str("</ul>\n<h2>What moves the error</h2>\n<p>Spearman rank correlation of the worst spec value with each dispersed parameter, and with its distance from the nominal value (which catches a model that is only right at the nominal point); the eight strongest per controller.</p>\n");
    for cs in &s.controllers {
        let _ = writeln!(
            o,
            "<h3>{}</h3>\n<table>\n<tr><th>parameter</th><th>rho (value)</th><th>rho (|value - nominal|)</th></tr>",
            esc(&cs.controller)
        );
        let mut sens: Vec<_> = cs.sensitivity.iter().collect();
        sens.sort_by(|a, b| b.strength().total_cmp(&a.strength()));
        for x in sens.iter().take(8) {
            let f = |v: Option<f64>| v.map_or("—".into(), |v| format!("{v:+.3}"));
            let _ = writeln!(
                o,
                "<tr><td><code>{}</code></td><td class=\"num\">{}</td><td class=\"num\">{}</td></tr>",
                esc(&x.parameter),
                f(x.spearman),
                f(x.spearman_abs_deviation)
            );
        }
        o.push_str("</table>\n");
    }
    o.push_str("<p>Every run is a line of <code>runs.jsonl</code> (sampled parameters, metrics, verdicts); <code>summary.json</code> holds these numbers.</p>\n</body>\n</html>\n");
    std::fs::write(dir.join("report.html"), o)
}

/// The histogram of each controller's worst spec value as a staircase, with the
/// spec limit as a vertical line.
fn histogram_chart(s: &CampaignSummary, limit_mrad: Option<f64>) -> LineChart {
    let mut c = LineChart::new(
        "Worst spec value per run",
        "worst spec value over both axes (mrad)",
        "runs",
    );
    // A controller whose runs all end at the same value has a one-bin histogram of
    // no width: draw it as a narrow bar, 1 % of the span of everything drawn.
    let spans = s
        .controllers
        .iter()
        .filter_map(|cs| cs.histogram.as_ref())
        .flat_map(|h| {
            let nonzero: Vec<usize> = (0..h.counts.len()).filter(|&k| h.counts[k] > 0).collect();
            let lo = h.edges[*nonzero.first().unwrap_or(&0)];
            let hi = if nonzero.len() > 1 {
                h.edges[nonzero[nonzero.len() - 1] + 1]
            } else {
                lo
            };
            [lo, hi]
        });
    let (x_lo, x_hi) = spans
        .chain(limit_mrad)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
    let bar = 0.01 * (x_hi - x_lo).max(1e-9);
    let mut top: f64 = 0.0;
    for cs in &s.controllers {
        let Some(h) = &cs.histogram else { continue };
        let nonzero: Vec<usize> = (0..h.counts.len()).filter(|&k| h.counts[k] > 0).collect();
        let mut pts = Vec::new();
        if nonzero.len() == 1 {
            let (x, n) = (h.edges[nonzero[0]], h.counts[nonzero[0]] as f64);
            pts.extend([(x, 0.0), (x, n), (x + bar, n), (x + bar, 0.0)]);
            top = top.max(n);
        } else {
            pts.push((h.edges[0], 0.0));
            for (k, &n) in h.counts.iter().enumerate() {
                pts.push((h.edges[k], n as f64));
                pts.push((h.edges[k + 1], n as f64));
                top = top.max(n as f64);
            }
            pts.push((h.edges[h.edges.len() - 1], 0.0));
        }
        c.series.push(Series::new(cs.controller.clone(), pts));
    }
    if let Some(l) = limit_mrad {
        // From the origin along the axis, then up at the limit: the axis starts at
        // zero, so a controller bunched at one value shows apart from the edge.
        c.series.push(Series::new(
            format!("spec {} mrad", num(l)),
            vec![(0.0, 0.0), (l, 0.0), (l, top.max(1.0))],
        ));
    }
    c
}
