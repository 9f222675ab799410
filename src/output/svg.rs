//! Pictures of a plan, after the paper's Fig. 4(c): region, zones, diagonals,
//! positions, starts, trajectories, sensing disks, and what went wrong.

use crate::geometry::Point;
use crate::plan::Plan;
use crate::plan::scenario::Scenario;
use std::collections::{HashMap, HashSet};
use std::fmt::Write;

const MAP: f64 = 720.0;
const MARGIN: f64 = 40.0;
const PANEL: f64 = 330.0;
const ZONE_FILLS: [&str; 4] = ["#fde2e4", "#e3f1e8", "#e1e8fb", "#fff3cc"];
const START: &str = "#1f5fa8";
const FILLED: &str = "#1a7f37";
const TRAJECTORY: &str = "#3b3b3b";
const PROBLEM: &str = "#d1242f";
const IDLE: &str = "#8c8c8c";
const DISK: &str = "#2f81f7";

struct Frame {
    scale: f64,
    height: f64,
}

impl Frame {
    fn x(&self, x: f64) -> f64 {
        MARGIN + x * self.scale
    }
    fn y(&self, y: f64) -> f64 {
        MARGIN + (self.height - y) * self.scale
    }
    fn p(&self, p: Point) -> (f64, f64) {
        (self.x(p.x), self.y(p.y))
    }
}

/// Escapes text for SVG and XML content.
/// Escapes text for SVG and XML content: markup characters become
/// entities, and characters XML 1.0 forbids (control characters other
/// than tab and newline) become `?`, so that any text, however hostile,
/// keeps the document well formed.
pub(crate) fn escape(s: &str) -> String {
    s.chars()
        .map(|c| match c {
            '&' => "&amp;".to_string(),
            '<' => "&lt;".to_string(),
            '>' => "&gt;".to_string(),
            '"' => "&quot;".to_string(),
            '\t' | '\n' => c.to_string(),
            c if c.is_control() || c == '\u{fffe}' || c == '\u{ffff}' => "?".to_string(),
            c => c.to_string(),
        })
        .collect()
}

/// Draws `plan` (for the UAVs of `scenario`) as a standalone SVG document.
///
/// Labels are drawn when there are at most 60 positions; larger fleets get
/// the symbols alone, so the picture stays readable.
///
/// # Examples
/// ```
/// # use cofre::{plan::Plan, solvers::Solver, plan::generate::*, output::svg::render};
/// let s = generate(&GenerateParams { width: 500.0, height: 500.0, sensing_range: 120.0,
///     uavs: None, seed: 1, safety_distance: 3.0, speed: 10.0 }).unwrap();
/// let positions = s.positions();
/// let starts = s.starts();
/// let instance = cofre::solvers::Instance { region: s.region, starts: &starts, positions: &positions };
/// let plan = Plan::new(&s, &positions, "greedy", &Solver::Greedy.solve(&instance).unwrap(), cofre::solvers::Timing::SameSpeed);
/// assert!(render(&s, &plan).starts_with("<svg"));
/// ```
pub fn render(scenario: &Scenario, plan: &Plan) -> String {
    let region = plan.region;
    let scale = MAP / region.width.max(region.height);
    let f = Frame {
        scale,
        height: region.height,
    };
    let (w, h) = (region.width * scale, region.height * scale);
    let total_w = MARGIN * 2.0 + w + PANEL;
    let total_h = (MARGIN * 2.0 + h).max(560.0);
    let labels = plan.positions.len() <= 60;
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{total_w:.0}" height="{total_h:.0}" viewBox="0 0 {total_w:.0} {total_h:.0}" font-family="Helvetica, Arial, sans-serif">"#
    );
    let _ = writeln!(
        out,
        r#"<defs><marker id="arrow" viewBox="0 0 10 10" refX="9" refY="5" markerWidth="7" markerHeight="7" orient="auto-start-reverse"><path d="M0,0 L10,5 L0,10 z" fill="{TRAJECTORY}"/></marker></defs>"#
    );
    let _ = writeln!(out, r#"<rect width="100%" height="100%" fill="white"/>"#);

    // Zones: triangles around the centre, numbered as in Fig. 4(b).
    let c = region.centre();
    let corners = [
        (region.s1(), region.t2()),
        (region.s1(), region.s2()),
        (region.s2(), region.t1()),
        (region.t1(), region.t2()),
    ];
    for (i, (a, b)) in corners.iter().enumerate() {
        let pts = [*a, *b, c].map(|p| f.p(p));
        let _ = writeln!(
            out,
            r#"<polygon points="{:.1},{:.1} {:.1},{:.1} {:.1},{:.1}" fill="{}"/>"#,
            pts[0].0, pts[0].1, pts[1].0, pts[1].1, pts[2].0, pts[2].1, ZONE_FILLS[i]
        );
        let centroid = f.p(Point::new((a.x + b.x + c.x) / 3.0, (a.y + b.y + c.y) / 3.0));
        let _ = writeln!(
            out,
            r##"<text x="{:.1}" y="{:.1}" font-size="15" fill="#9a9a9a" text-anchor="middle" font-weight="bold">Zone {}</text>"##,
            centroid.0,
            centroid.1,
            i + 1
        );
    }

    // Sensing disks at filled positions.
    let filled: HashSet<&str> = plan.moves.iter().map(|m| m.position.as_str()).collect();
    let r = plan.sensing_range * scale;
    let _ = writeln!(
        out,
        r#"<clipPath id="region"><rect x="{MARGIN}" y="{MARGIN}" width="{w:.1}" height="{h:.1}"/></clipPath><g clip-path="url(#region)">"#
    );
    for p in plan
        .positions
        .iter()
        .filter(|p| filled.contains(p.id.as_str()))
    {
        let _ = writeln!(
            out,
            r#"<circle cx="{:.1}" cy="{:.1}" r="{r:.1}" fill="{DISK}" fill-opacity="0.07" stroke="{DISK}" stroke-opacity="0.35" stroke-width="1"/>"#,
            f.x(p.x),
            f.y(p.y)
        );
    }

    out.push_str("</g>\n");

    // Region outline and diagonals.
    let _ = writeln!(
        out,
        r#"<rect x="{MARGIN}" y="{MARGIN}" width="{w:.1}" height="{h:.1}" fill="none" stroke="black" stroke-width="1.5"/>"#
    );
    for (a, b, name) in [
        (region.s1(), region.t1(), "L1"),
        (region.s2(), region.t2(), "L2"),
    ] {
        let (pa, pb) = (f.p(a), f.p(b));
        let _ = writeln!(
            out,
            r##"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="#777" stroke-width="1" stroke-dasharray="6 4"/>"##,
            pa.0, pa.1, pb.0, pb.1
        );
        let m = f.p(a.lerp(b, 0.1));
        let _ = writeln!(
            out,
            r##"<text x="{:.1}" y="{:.1}" font-size="13" fill="#555" font-style="italic">{name}</text>"##,
            m.0 + 8.0,
            m.1 + 4.0
        );
    }
    for (p, name, dx, dy) in [
        (region.s1(), "S1", -22.0, -6.0),
        (region.t1(), "T1", 8.0, 18.0),
        (region.s2(), "S2", -22.0, 16.0),
        (region.t2(), "T2", 8.0, 18.0),
    ] {
        let q = f.p(p);
        let _ = writeln!(
            out,
            r#"<text x="{:.1}" y="{:.1}" font-size="13" font-weight="bold">{name}</text>"#,
            q.0 + dx,
            q.1 + dy
        );
    }

    // Trajectories.
    for m in &plan.moves {
        if m.distance > 0.0 {
            let (a, b) = (f.p(m.from), f.p(m.to));
            let _ = writeln!(
                out,
                r#"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="{TRAJECTORY}" stroke-width="1.3" marker-end="url(#arrow)"/>"#,
                a.0, a.1, b.0, b.1
            );
        }
    }

    // Positions: filled ones solid, unfilled ones as red crossed squares.
    for p in &plan.positions {
        let (x, y) = (f.x(p.x), f.y(p.y));
        if filled.contains(p.id.as_str()) {
            let _ = writeln!(
                out,
                r#"<rect x="{:.1}" y="{:.1}" width="8" height="8" fill="{FILLED}"/>"#,
                x - 4.0,
                y - 4.0
            );
        } else {
            let _ = writeln!(
                out,
                r#"<rect x="{:.1}" y="{:.1}" width="14" height="14" fill="white" stroke="{PROBLEM}" stroke-width="2.5"/><path d="M{:.1},{:.1} l14,14 M{:.1},{:.1} l-14,14" stroke="{PROBLEM}" stroke-width="2"/>"#,
                x - 7.0,
                y - 7.0,
                x - 7.0,
                y - 7.0,
                x + 7.0,
                y - 7.0
            );
        }
        if labels {
            let _ = writeln!(
                out,
                r#"<text x="{:.1}" y="{:.1}" font-size="11" fill="{FILLED}">{}</text>"#,
                x + 7.0,
                y - 6.0,
                escape(&p.id)
            );
        }
    }

    // UAV starts: served ones blue, unassigned red rings, idle grey.
    let unassigned: HashSet<&str> = plan.unassigned.iter().map(String::as_str).collect();
    let idle: HashSet<&str> = plan.idle.iter().map(String::as_str).collect();
    let starts: HashMap<&str, Point> = scenario
        .uavs
        .iter()
        .map(|u| (u.id.as_str(), u.start()))
        .collect();
    for uav in &scenario.uavs {
        let (x, y) = f.p(starts[uav.id.as_str()]);
        let id = uav.id.as_str();
        if unassigned.contains(id) {
            let _ = writeln!(
                out,
                r#"<circle cx="{x:.1}" cy="{y:.1}" r="8" fill="none" stroke="{PROBLEM}" stroke-width="2.5"/><circle cx="{x:.1}" cy="{y:.1}" r="3.5" fill="{PROBLEM}"/>"#
            );
        } else if idle.contains(id) {
            let _ = writeln!(
                out,
                r#"<circle cx="{x:.1}" cy="{y:.1}" r="4" fill="{IDLE}"/>"#
            );
        } else {
            let _ = writeln!(
                out,
                r#"<circle cx="{x:.1}" cy="{y:.1}" r="4" fill="{START}"/>"#
            );
        }
        if labels {
            let colour = if unassigned.contains(id) {
                PROBLEM
            } else {
                START
            };
            let _ = writeln!(
                out,
                r#"<text x="{:.1}" y="{:.1}" font-size="11" fill="{colour}">{}</text>"#,
                x - 6.0,
                y + 16.0,
                escape(id)
            );
        }
    }

    // Legend and summary.
    let px = MARGIN * 2.0 + w + 20.0;
    let mut y = MARGIN + 4.0;
    let _ = writeln!(
        out,
        r#"<text x="{px:.1}" y="{:.1}" font-size="16" font-weight="bold">cofre — {}</text>"#,
        y,
        escape(&plan.solver)
    );
    y += 28.0;
    let legend = [
        "UAV start".to_string(),
        "trajectory".to_string(),
        "filled position".to_string(),
        format!("sensing disk (r = {} m)", plan.sensing_range),
        format!("unfilled position ({})", plan.unfilled.len()),
        format!("unassigned UAV ({})", plan.unassigned.len()),
        format!("idle UAV ({})", plan.idle.len()),
    ];
    for (i, text) in legend.iter().enumerate() {
        let cx = px + 10.0;
        let symbol = match i {
            0 => format!(r#"<circle cx="{cx:.1}" cy="{y:.1}" r="4" fill="{START}"/>"#),
            1 => format!(
                r#"<line x1="{px:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="{TRAJECTORY}" stroke-width="1.3" marker-end="url(#arrow)"/>"#,
                px + 20.0
            ),
            2 => format!(
                r#"<rect x="{:.1}" y="{:.1}" width="8" height="8" fill="{FILLED}"/>"#,
                cx - 4.0,
                y - 4.0
            ),
            3 => format!(
                r#"<circle cx="{cx:.1}" cy="{y:.1}" r="9" fill="{DISK}" fill-opacity="0.07" stroke="{DISK}" stroke-opacity="0.35"/>"#
            ),
            4 => format!(
                r#"<rect x="{:.1}" y="{:.1}" width="12" height="12" fill="white" stroke="{PROBLEM}" stroke-width="2.5"/>"#,
                cx - 6.0,
                y - 6.0
            ),
            5 => format!(
                r#"<circle cx="{cx:.1}" cy="{y:.1}" r="7" fill="none" stroke="{PROBLEM}" stroke-width="2.5"/>"#
            ),
            _ => format!(r#"<circle cx="{cx:.1}" cy="{y:.1}" r="4" fill="{IDLE}"/>"#),
        };
        let _ = writeln!(
            out,
            r#"{symbol}<text x="{:.1}" y="{:.1}" font-size="13">{}</text>"#,
            px + 28.0,
            y + 4.5,
            escape(text)
        );
        y += 24.0;
    }
    y += 16.0;
    let s = &plan.summary;
    let rows = [
        format!(
            "UAVs: {}   positions: {}",
            scenario.uavs.len(),
            plan.positions.len()
        ),
        format!("total distance: {:.1} m", s.total_distance),
        format!("max distance: {:.1} m", s.max_distance),
        format!("makespan: {:.1} s at {} m/s", s.makespan, plan.speed),
        format!("crossings: {}   touching: {}", s.crossings, s.touching),
        format!(
            "min separation: {} (safety {} m)",
            s.min_separation
                .map_or("not checked".to_string(), |d| format!("{d:.2} m")),
            plan.safety_distance
        ),
        format!(
            "delayed departures: {}   timing: {}",
            s.delayed, plan.timing
        ),
        format!("safe in time: {}", if s.safe { "yes" } else { "NO" }),
        format!(
            "diagonals covered: {}   certified: {}",
            if s.barrier_covered { "yes" } else { "NO" },
            if s.certified { "yes" } else { "NO" }
        ),
        if s.complete {
            "positions: all filled".to_string()
        } else {
            format!("positions: {} EMPTY", plan.unfilled.len())
        },
    ];
    for (i, row) in rows.iter().enumerate() {
        let alarm = (i == rows.len() - 1 && !s.complete)
            || (i == rows.len() - 2 && !(s.barrier_covered && s.certified))
            || (i == rows.len() - 3 && !s.safe);
        let colour = if alarm { PROBLEM } else { "black" };
        let _ = writeln!(
            out,
            r#"<text x="{px:.1}" y="{y:.1}" font-size="13" fill="{colour}">{}</text>"#,
            escape(row)
        );
        y += 20.0;
    }
    out.push_str("</svg>\n");
    out
}

/// A line of a picture's side panel, and whether it reports a problem
/// (drawn in red).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Caption {
    /// The text.
    pub text: String,
    /// How it is drawn.
    pub severity: Severity,
}

/// How much a caption line matters.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Severity {
    /// Information: black.
    Plain,
    /// Something went wrong: red.
    Alarm,
}

impl Caption {
    /// A plain line.
    pub fn plain(text: impl Into<String>) -> Caption {
        Caption {
            text: text.into(),
            severity: Severity::Plain,
        }
    }

    /// A line reporting a problem.
    pub fn alarm(text: impl Into<String>) -> Caption {
        Caption {
            text: text.into(),
            severity: Severity::Alarm,
        }
    }
}

/// How a path is drawn on a barrier picture.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PathStyle {
    /// A certificate's witness: thick red.
    Witness,
    /// An intruder nobody saw: red.
    Undetected,
    /// An intruder that was seen: thin grey.
    Detected,
}

/// Draws a formation's sensing disks over the region, with paths on top:
/// the picture of `cofre certify --svg` and `cofre intrude --svg`.
/// `lines` are printed in the side panel under `title`.
///
/// # Examples
/// ```
/// use cofre::{geometry::Point, barrier::region::Region};
/// use cofre::output::svg::{render_barrier, Caption, PathStyle};
/// let svg = render_barrier(&Region::new(100.0, 100.0), &[Point::new(50.0, 50.0)], 30.0,
///     &[(vec![[0.0, 10.0], [100.0, 10.0]], PathStyle::Witness)], "a hole",
///     &[Caption::plain("1 disk"), Caption::alarm("NOT certified")]);
/// assert!(svg.contains("<polyline"));
/// ```
pub fn render_barrier(
    region: &crate::barrier::region::Region,
    disks: &[Point],
    r: f64,
    paths: &[(Vec<[f64; 2]>, PathStyle)],
    title: &str,
    lines: &[Caption],
) -> String {
    let scale = MAP / region.width.max(region.height);
    let f = Frame {
        scale,
        height: region.height,
    };
    let (w, h) = (region.width * scale, region.height * scale);
    let total_w = MARGIN * 2.0 + w + PANEL;
    let total_h = (MARGIN * 2.0 + h).max(400.0);
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{total_w:.0}" height="{total_h:.0}" viewBox="0 0 {total_w:.0} {total_h:.0}" font-family="Helvetica, Arial, sans-serif">"#
    );
    let _ = writeln!(out, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(
        out,
        r#"<clipPath id="region"><rect x="{MARGIN}" y="{MARGIN}" width="{w:.1}" height="{h:.1}"/></clipPath><g clip-path="url(#region)">"#
    );
    for c in disks {
        let _ = writeln!(
            out,
            r#"<circle cx="{:.1}" cy="{:.1}" r="{:.1}" fill="{DISK}" fill-opacity="0.18" stroke="{DISK}" stroke-opacity="0.6" stroke-width="1"/>"#,
            f.x(c.x),
            f.y(c.y),
            r * scale
        );
    }
    out.push_str("</g>\n");
    let _ = writeln!(
        out,
        r#"<rect x="{MARGIN}" y="{MARGIN}" width="{w:.1}" height="{h:.1}" fill="none" stroke="black" stroke-width="1.5"/>"#
    );
    // Centre dots, smaller for crowds and left out for thousands.
    let dot = match disks.len() {
        0..=300 => 3.0,
        301..=3000 => 1.0,
        _ => 0.0,
    };
    for c in disks.iter().filter(|_| dot > 0.0) {
        let _ = writeln!(
            out,
            r#"<circle cx="{:.1}" cy="{:.1}" r="{dot}" fill="{FILLED}"/>"#,
            f.x(c.x),
            f.y(c.y)
        );
    }
    // Grey first, so that red paths stay on top.
    let mut ordered: Vec<&(Vec<[f64; 2]>, PathStyle)> = paths.iter().collect();
    ordered.sort_by_key(|(_, s)| *s != PathStyle::Detected);
    for (path, style) in ordered {
        let (colour, width, opacity) = match style {
            PathStyle::Witness => (PROBLEM, 3.5, 1.0),
            PathStyle::Undetected => (PROBLEM, 1.8, 0.9),
            PathStyle::Detected => (IDLE, 0.8, 0.5),
        };
        let points: Vec<String> = path
            .iter()
            .map(|p| format!("{:.1},{:.1}", f.x(p[0]), f.y(p[1])))
            .collect();
        let _ = writeln!(
            out,
            r#"<polyline points="{}" fill="none" stroke="{colour}" stroke-width="{width}" stroke-opacity="{opacity}" stroke-linejoin="round"/>"#,
            points.join(" ")
        );
        if *style == PathStyle::Witness
            && let (Some(a), Some(b)) = (path.first(), path.last())
        {
            for p in [a, b] {
                let _ = writeln!(
                    out,
                    r#"<circle cx="{:.1}" cy="{:.1}" r="6" fill="{PROBLEM}"/>"#,
                    f.x(p[0]),
                    f.y(p[1])
                );
            }
        }
    }
    let px = MARGIN * 2.0 + w + 20.0;
    let mut y = MARGIN + 4.0;
    let _ = writeln!(
        out,
        r#"<text x="{px:.1}" y="{y:.1}" font-size="16" font-weight="bold">{}</text>"#,
        escape(title)
    );
    y += 28.0;
    for line in lines {
        let colour = match line.severity {
            Severity::Alarm => PROBLEM,
            Severity::Plain => "black",
        };
        let _ = writeln!(
            out,
            r#"<text x="{px:.1}" y="{y:.1}" font-size="13" fill="{colour}">{}</text>"#,
            escape(&line.text)
        );
        y += 20.0;
    }
    out.push_str("</svg>\n");
    out
}
