//! Line charts as standalone SVG: axes (linear or logarithmic), ticks,
//! one coloured line with markers per series, a legend.
//!
//! Three rules keep a chart honest at a glance:
//! - an axis asked to be logarithmic is drawn so only when its values are
//!   all positive and span at least a decade (`max / min ≥ 10`); otherwise
//!   it is linear, so a zero stays visible and a narrow range is not
//!   stretched over one tick;
//! - each series has its own marker shape (circle, square, triangle,
//!   diamond, then hollow ones), and a series that agrees with an earlier
//!   one at every x both have (y within a relative 1e-9) is drawn dashed
//!   over it with hollow markers and named in a note ("ilp: same as
//!   optimal"), so neither hides the other;
//! - a chart whose every value is 0 draws no lines but says so, and one
//!   with no values at all says that.

use crate::output::svg::escape;
use std::fmt::Write;

/// One line of a chart.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// Legend text.
    pub name: String,
    /// Points, drawn in increasing x.
    pub points: Vec<(f64, f64)>,
}

/// A chart.
#[derive(Clone, Debug, PartialEq)]
pub struct Chart {
    /// Title above the plot.
    pub title: String,
    /// A smaller line under the title (what the points are).
    pub subtitle: String,
    /// x axis label.
    pub x_label: String,
    /// y axis label.
    pub y_label: String,
    /// Logarithmic x axis, where the values span a decade (see the module docs).
    pub log_x: bool,
    /// Logarithmic y axis, where the values span a decade (see the module docs).
    pub log_y: bool,
    /// The lines.
    pub series: Vec<Series>,
    /// A dashed horizontal line, with its label (e.g. the safety distance).
    pub reference: Option<(String, f64)>,
}

const COLOURS: [&str; 8] = [
    "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf",
];
const W: f64 = 760.0;
const H: f64 = 470.0;
const LEFT: f64 = 80.0;
const RIGHT: f64 = 220.0;
const TOP: f64 = 64.0;
const BOTTOM: f64 = 58.0;

/// A marker of shape `k` (circle, square, triangle, diamond; hollow from
/// the fifth on) at `(x, y)`.
fn marker(k: usize, x: f64, y: f64, colour: &str) -> String {
    let paint = if k < 4 {
        format!(r#"fill="{colour}""#)
    } else {
        format!(r#"fill="white" stroke="{colour}" stroke-width="1.5""#)
    };
    match k % 4 {
        0 => format!(r#"<circle cx="{x:.1}" cy="{y:.1}" r="3.8" {paint}/>"#),
        1 => format!(
            r#"<rect x="{:.1}" y="{:.1}" width="7" height="7" {paint}/>"#,
            x - 3.5,
            y - 3.5
        ),
        2 => format!(
            r#"<polygon points="{x:.1},{:.1} {:.1},{:.1} {:.1},{:.1}" {paint}/>"#,
            y - 4.8,
            x + 4.6,
            y + 3.4,
            x - 4.6,
            y + 3.4
        ),
        _ => format!(
            r#"<polygon points="{x:.1},{:.1} {:.1},{y:.1} {x:.1},{:.1} {:.1},{y:.1}" {paint}/>"#,
            y - 5.0,
            x + 5.0,
            y + 5.0,
            x - 5.0
        ),
    }
}

/// Whether two point lists agree at every x they share (y within a
/// relative 1e-9), sharing at least one: the later line would hide the
/// earlier there.
fn coincide(a: &[(f64, f64)], b: &[(f64, f64)]) -> bool {
    let mut shared = 0;
    for p in b {
        for q in a.iter().filter(|q| q.0 == p.0) {
            if (p.1 - q.1).abs() > 1e-9 * p.1.abs().max(q.1.abs()) {
                return false;
            }
            shared += 1;
        }
    }
    shared > 0
}

/// Round tick values covering `[lo, hi]`: 1-2-5 steps, or decades on a log axis.
fn ticks(lo: f64, hi: f64, log: bool) -> Vec<f64> {
    if log {
        let (a, b) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
        let within = |v: &f64| *v >= lo * 0.999 && *v <= hi * 1.001;
        let decades: Vec<f64> = (a..=b).map(|e| 10f64.powi(e)).filter(within).collect();
        if decades.len() >= 3 {
            return decades;
        }
        return (a..=b)
            .flat_map(|e| [1.0, 2.0, 5.0].map(|m| m * 10f64.powi(e)))
            .filter(within)
            .collect();
    }
    let span = (hi - lo).max(f64::MIN_POSITIVE);
    let raw = span / 6.0;
    let magnitude = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * magnitude)
        .find(|s| span / s <= 7.0)
        .unwrap_or(10.0 * magnitude);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

fn label(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 {
        "0".into()
    } else if !(1e-3..1e5).contains(&a) {
        format!("{v:.0e}")
    } else if a >= 100.0 || v.fract() == 0.0 {
        format!("{v:.0}")
    } else if a >= 1.0 {
        format!("{v:.1}")
    } else {
        let s = format!("{v:.4}");
        s.trim_end_matches('0').to_string()
    }
}

impl Chart {
    /// The chart as an SVG document. Points with non-finite coordinates,
    /// or non-positive ones on a log axis, are left out.
    ///
    /// # Examples
    /// ```
    /// use cofre::experiment::plot::{Chart, Series};
    /// let chart = Chart { title: "t".into(), subtitle: String::new(), x_label: "x".into(),
    ///     y_label: "y".into(), log_x: true, log_y: true,
    ///     series: vec![Series { name: "optimal".into(), points: vec![(10.0, 0.001), (100.0, 0.01)] }],
    ///     reference: None };
    /// let svg = chart.to_svg();
    /// assert!(svg.starts_with("<svg") && svg.contains("optimal"));
    /// ```
    pub fn to_svg(&self) -> String {
        let finite: Vec<(f64, f64)> = self
            .series
            .iter()
            .flat_map(|s| s.points.iter().copied())
            .filter(|(x, y)| x.is_finite() && y.is_finite())
            .collect();
        let reference = self.reference.as_ref().filter(|(_, y)| y.is_finite());
        // A log axis only where every value is positive and they span a decade.
        let spans_decades = |values: &mut dyn Iterator<Item = f64>| {
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            for v in values {
                lo = lo.min(v);
                hi = hi.max(v);
            }
            lo > 0.0 && hi >= 10.0 * lo
        };
        let log_x = self.log_x && spans_decades(&mut finite.iter().map(|p| p.0));
        let log_y = self.log_y
            && spans_decades(&mut finite.iter().map(|p| p.1).chain(reference.map(|r| r.1)));
        let all_zero = !finite.is_empty() && finite.iter().all(|p| p.1 == 0.0);
        let bounds = |values: Vec<f64>, log: bool, from_zero: bool| -> (f64, f64) {
            let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            if !lo.is_finite() {
                return if log { (1.0, 10.0) } else { (0.0, 1.0) };
            }
            if log {
                let (lo, hi) = (lo / 1.3, hi * 1.3);
                (lo, if hi > lo { hi } else { lo * 10.0 })
            } else {
                let lo = if from_zero { lo.min(0.0) } else { lo };
                let pad = ((hi - lo) * 0.06).max(if hi == lo { 1.0 } else { 0.0 });
                (if from_zero && lo >= 0.0 { lo } else { lo - pad }, hi + pad)
            }
        };
        let (x0, x1) = bounds(finite.iter().map(|p| p.0).collect(), log_x, false);
        let mut ys: Vec<f64> = finite.iter().map(|p| p.1).collect();
        ys.extend(reference.map(|r| r.1));
        let (y0, y1) = bounds(ys, log_y, true);
        let map = |v: f64, lo: f64, hi: f64, log: bool| {
            if log {
                (v.ln() - lo.ln()) / (hi.ln() - lo.ln())
            } else {
                (v - lo) / (hi - lo)
            }
        };
        let (pw, ph) = (W - LEFT - RIGHT, H - TOP - BOTTOM);
        let px = |x: f64| LEFT + map(x, x0, x1, log_x) * pw;
        let py = |y: f64| TOP + ph - map(y, y0, y1, log_y) * ph;
        let mut out = String::new();
        let _ = writeln!(
            out,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" viewBox="0 0 {W} {H}" font-family="Helvetica, Arial, sans-serif">"#
        );
        let _ = writeln!(out, r#"<rect width="100%" height="100%" fill="white"/>"#);
        let _ = writeln!(
            out,
            r#"<text x="{LEFT}" y="26" font-size="17" font-weight="bold">{}</text>"#,
            escape(&self.title)
        );
        let _ = writeln!(
            out,
            r##"<text x="{LEFT}" y="46" font-size="12" fill="#555">{}</text>"##,
            escape(&self.subtitle)
        );
        for t in ticks(x0, x1, log_x) {
            let x = px(t);
            let _ = writeln!(
                out,
                r##"<line x1="{x:.1}" y1="{TOP}" x2="{x:.1}" y2="{:.1}" stroke="#e6e6e6"/><text x="{x:.1}" y="{:.1}" font-size="12" text-anchor="middle">{}</text>"##,
                TOP + ph,
                TOP + ph + 18.0,
                label(t)
            );
        }
        for t in ticks(y0, y1, log_y) {
            let y = py(t);
            let _ = writeln!(
                out,
                r##"<line x1="{LEFT}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#e6e6e6"/><text x="{:.1}" y="{:.1}" font-size="12" text-anchor="end">{}</text>"##,
                LEFT + pw,
                LEFT - 6.0,
                y + 4.0,
                label(t)
            );
        }
        let _ = writeln!(
            out,
            r#"<rect x="{LEFT}" y="{TOP}" width="{pw}" height="{ph}" fill="none" stroke="black"/>"#
        );
        let _ = writeln!(
            out,
            r#"<text x="{:.1}" y="{:.1}" font-size="13" text-anchor="middle">{}</text>"#,
            LEFT + pw / 2.0,
            H - 14.0,
            escape(&self.x_label)
        );
        let _ = writeln!(
            out,
            r#"<text transform="translate(20 {:.1}) rotate(-90)" font-size="13" text-anchor="middle">{}</text>"#,
            TOP + ph / 2.0,
            escape(&self.y_label)
        );
        if let Some((text, y)) = reference
            && (!log_y || *y > 0.0)
        {
            let y = py(*y);
            let _ = writeln!(
                out,
                r##"<line x1="{LEFT}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#444" stroke-width="1.5" stroke-dasharray="7 4"/><text x="{:.1}" y="{:.1}" font-size="12" fill="#444" text-anchor="end">{}</text>"##,
                LEFT + pw,
                LEFT + pw - 6.0,
                y - 6.0,
                escape(text)
            );
        }
        if finite.is_empty() {
            let _ = writeln!(
                out,
                r##"<text class="no-values" x="{:.1}" y="{:.1}" font-size="15" fill="#444" text-anchor="middle">no values (no run gave this measure)</text>"##,
                LEFT + pw / 2.0,
                TOP + ph / 2.0
            );
        }
        if all_zero {
            let _ = writeln!(
                out,
                r##"<text class="all-zero" x="{:.1}" y="{:.1}" font-size="15" fill="#444" text-anchor="middle">every value is 0</text>"##,
                LEFT + pw / 2.0,
                TOP + ph / 2.0
            );
        }
        let kept: Vec<Vec<(f64, f64)>> = self
            .series
            .iter()
            .map(|s| {
                let mut pts: Vec<(f64, f64)> = s
                    .points
                    .iter()
                    .copied()
                    .filter(|&(x, y)| {
                        x.is_finite() && y.is_finite() && (!log_x || x > 0.0) && (!log_y || y > 0.0)
                    })
                    .collect();
                pts.sort_by(|a, b| a.0.total_cmp(&b.0));
                pts
            })
            .collect();
        let mut notes = Vec::new();
        let lx = LEFT + pw + 18.0;
        for (i, s) in self.series.iter().enumerate() {
            let colour = COLOURS[i % COLOURS.len()];
            let twin = (0..i)
                .find(|&j| coincide(&kept[j], &kept[i]))
                .filter(|_| !all_zero);
            // A twin's markers are hollow, so the line beneath shows through.
            let shape = if twin.is_some() { i % 4 + 4 } else { i };
            if let Some(j) = twin {
                notes.push((&self.series[i].name, &self.series[j].name));
            }
            if !all_zero {
                let path: Vec<String> = kept[i]
                    .iter()
                    .map(|&(x, y)| format!("{:.1},{:.1}", px(x), py(y)))
                    .collect();
                let dash = if twin.is_some() {
                    r#" stroke-dasharray="6 5""#
                } else {
                    ""
                };
                let _ = write!(
                    out,
                    r#"<g class="series" data-name="{}"><polyline points="{}" fill="none" stroke="{colour}" stroke-width="2"{dash}/>"#,
                    escape(&s.name),
                    path.join(" ")
                );
                for &(x, y) in &kept[i] {
                    out.push_str(&marker(shape, px(x), py(y), colour));
                }
                out.push_str("</g>\n");
            }
            let ly = TOP + 10.0 + i as f64 * 22.0;
            let _ = writeln!(
                out,
                r#"<line x1="{lx}" y1="{ly}" x2="{:.1}" y2="{ly}" stroke="{colour}" stroke-width="3"/>{}<text x="{:.1}" y="{:.1}" font-size="13">{}</text>"#,
                lx + 22.0,
                marker(shape, lx + 11.0, ly, colour),
                lx + 30.0,
                ly + 4.5,
                escape(&s.name)
            );
        }
        // Two short lines per note, to fit beside the plot.
        let top = TOP + 14.0 + self.series.len() as f64 * 22.0;
        for (k, (twin, of)) in notes.iter().enumerate() {
            let ly = top + k as f64 * 34.0;
            let _ = writeln!(
                out,
                r##"<text class="note" x="{lx}" y="{ly:.1}" font-size="12" fill="#444"><tspan>{}:</tspan><tspan x="{lx}" dy="15">same as {}</tspan></text>"##,
                escape(twin),
                escape(of)
            );
        }
        out.push_str("</svg>\n");
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_and_cover_the_range() {
        assert_eq!(ticks(0.0, 10.0, false), vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]);
        assert_eq!(ticks(0.003, 20.0, true), vec![0.01, 0.1, 1.0, 10.0]);
        let t = ticks(12.0, 380.0, true);
        assert_eq!(t, vec![20.0, 50.0, 100.0, 200.0]);
    }

    #[test]
    fn bad_points_are_left_out() {
        let c = Chart {
            title: "t".into(),
            subtitle: String::new(),
            x_label: "x".into(),
            y_label: "y".into(),
            log_x: false,
            log_y: true,
            series: vec![Series {
                name: "a".into(),
                points: vec![(1.0, 0.0), (2.0, f64::NAN), (3.0, 5.0)],
            }],
            reference: Some(("limit".into(), 2.0)),
        };
        // 5 and the reference 2 span no decade: the axis is linear, and the
        // zero is drawn.
        let svg = c.to_svg();
        assert_eq!(svg.matches("<circle").count(), 2 + 1);
        assert!(svg.contains("stroke-dasharray") && svg.contains("limit"));
        assert!(!svg.contains("NaN"));
    }

    fn chart(log_y: bool, series: Vec<(&str, Vec<(f64, f64)>)>) -> Chart {
        Chart {
            title: "t".into(),
            subtitle: String::new(),
            x_label: "x".into(),
            y_label: "y".into(),
            log_x: true,
            log_y,
            series: series
                .into_iter()
                .map(|(n, p)| Series {
                    name: n.into(),
                    points: p,
                })
                .collect(),
            reference: None,
        }
    }

    #[test]
    fn a_log_axis_only_where_the_values_span_a_decade() {
        let wide = chart(true, vec![("a", vec![(10.0, 0.5), (1000.0, 80.0)])]).to_svg();
        // Decade ticks on y: 1 and 10.
        assert!(wide.contains(">1</text>") && wide.contains(">10</text>"));
        let narrow = chart(true, vec![("a", vec![(10.0, 2.0), (1000.0, 9.0)])]).to_svg();
        // Linear from 0: a tick at 0 that a log axis cannot have.
        assert!(narrow.contains(">0</text>"), "{narrow}");
        assert!(!wide.contains(">0</text>"));
    }

    #[test]
    fn coinciding_series_are_both_drawn_and_named() {
        let same = vec![(10.0, 1.0), (100.0, 3.0)];
        let svg = chart(
            true,
            vec![
                ("optimal", same.clone()),
                ("greedy", vec![(10.0, 1.0), (100.0, 2.0)]),
                // Fewer points (the ILP refuses the larger sizes), the
                // shared ones equal.
                ("ilp", vec![(10.0, 1.0 * (1.0 + 1e-12))]),
            ],
        )
        .to_svg();
        assert!(
            svg.contains("<tspan>ilp:</tspan><tspan x=\"558\" dy=\"15\">same as optimal</tspan>"),
            "{svg}"
        );
        assert_eq!(svg.matches("same as").count(), 1);
        // Three marker shapes, the twin dashed.
        assert!(svg.contains("<circle") && svg.contains("<rect x=") && svg.contains("<polygon"));
        assert_eq!(svg.matches(r#"stroke-dasharray="6 5""#).count(), 1);
    }

    #[test]
    fn an_all_zero_chart_says_so_and_draws_no_line() {
        let svg = chart(false, vec![("a", vec![(10.0, 0.0), (100.0, 0.0)])]).to_svg();
        assert!(svg.contains("every value is 0"));
        assert!(!svg.contains("<polyline"));
        let none = chart(false, vec![("a", vec![(10.0, f64::NAN)])]).to_svg();
        assert!(none.contains("no values") && !none.contains("every value is 0"));
        let some = chart(false, vec![("a", vec![(10.0, 0.0), (100.0, 1.0)])]).to_svg();
        assert!(!some.contains("every value is 0") && some.contains("<polyline"));
    }
}
