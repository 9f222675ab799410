//! Line charts as standalone SVG: axes (linear or logarithmic), ticks,
//! one coloured line with markers per series, a legend.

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
    /// Logarithmic x axis.
    pub log_x: bool,
    /// Logarithmic y axis.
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
        let keep = |x: f64, y: f64| {
            x.is_finite() && y.is_finite() && (!self.log_x || x > 0.0) && (!self.log_y || y > 0.0)
        };
        let all: Vec<(f64, f64)> = self
            .series
            .iter()
            .flat_map(|s| s.points.iter().copied())
            .filter(|&(x, y)| keep(x, y))
            .collect();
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
        let (x0, x1) = bounds(all.iter().map(|p| p.0).collect(), self.log_x, false);
        let mut ys: Vec<f64> = all.iter().map(|p| p.1).collect();
        if let Some((_, y)) = &self.reference
            && y.is_finite()
            && (!self.log_y || *y > 0.0)
        {
            ys.push(*y);
        }
        let (y0, y1) = bounds(ys, self.log_y, true);
        let map = |v: f64, lo: f64, hi: f64, log: bool| {
            if log {
                (v.ln() - lo.ln()) / (hi.ln() - lo.ln())
            } else {
                (v - lo) / (hi - lo)
            }
        };
        let (pw, ph) = (W - LEFT - RIGHT, H - TOP - BOTTOM);
        let px = |x: f64| LEFT + map(x, x0, x1, self.log_x) * pw;
        let py = |y: f64| TOP + ph - map(y, y0, y1, self.log_y) * ph;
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
        for t in ticks(x0, x1, self.log_x) {
            let x = px(t);
            let _ = writeln!(
                out,
                r##"<line x1="{x:.1}" y1="{TOP}" x2="{x:.1}" y2="{:.1}" stroke="#e6e6e6"/><text x="{x:.1}" y="{:.1}" font-size="12" text-anchor="middle">{}</text>"##,
                TOP + ph,
                TOP + ph + 18.0,
                label(t)
            );
        }
        for t in ticks(y0, y1, self.log_y) {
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
        if let Some((text, y)) = &self.reference
            && y.is_finite()
            && (!self.log_y || *y > 0.0)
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
        for (i, s) in self.series.iter().enumerate() {
            let colour = COLOURS[i % COLOURS.len()];
            let mut pts: Vec<(f64, f64)> = s
                .points
                .iter()
                .copied()
                .filter(|&(x, y)| keep(x, y))
                .collect();
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            let path: Vec<String> = pts
                .iter()
                .map(|&(x, y)| format!("{:.1},{:.1}", px(x), py(y)))
                .collect();
            let _ = writeln!(
                out,
                r#"<g class="series" data-name="{}"><polyline points="{}" fill="none" stroke="{colour}" stroke-width="2"/>"#,
                escape(&s.name),
                path.join(" ")
            );
            for &(x, y) in &pts {
                let _ = write!(
                    out,
                    r#"<circle cx="{:.1}" cy="{:.1}" r="3.5" fill="{colour}"/>"#,
                    px(x),
                    py(y)
                );
            }
            out.push_str("</g>\n");
            let ly = TOP + 10.0 + i as f64 * 22.0;
            let lx = LEFT + pw + 18.0;
            let _ = writeln!(
                out,
                r#"<line x1="{lx}" y1="{ly}" x2="{:.1}" y2="{ly}" stroke="{colour}" stroke-width="3"/><text x="{:.1}" y="{:.1}" font-size="13">{}</text>"#,
                lx + 22.0,
                lx + 30.0,
                ly + 4.5,
                escape(&s.name)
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
        let svg = c.to_svg();
        assert_eq!(svg.matches("<circle").count(), 1);
        assert!(svg.contains("stroke-dasharray") && svg.contains("limit"));
        assert!(!svg.contains("NaN"));
    }
}
