//! Pictures of a plan, after the paper's Fig. 4(c): regions, zones (each
//! layout's faces, tinted), layout edges, positions, starts, trajectories,
//! sensing disks, and what went wrong; and barrier pictures (disks with
//! witness or intruder paths).
//!
//! Readable at any fleet size: labels are drawn up to 60 positions, markers
//! and lines thin out as the fleet grows, and the side panel carries the
//! numbers.

use crate::barrier::Terrain;
use crate::barrier::layout::LayoutKind;
use crate::barrier::region::Region;
use crate::geometry::Point;
use crate::plan::Plan;
use crate::plan::scenario::{Scenario, Uav};
use std::collections::{HashMap, HashSet};
use std::fmt::Write;

const MAP: f64 = 720.0;
const MARGIN: f64 = 40.0;
const PANEL: f64 = 330.0;
const ZONE_FILLS: [&str; 6] = [
    "#fde2e4", "#e3f1e8", "#e1e8fb", "#fff3cc", "#efe3fb", "#dff5f5",
];
const START: &str = "#1f5fa8";
const FILLED: &str = "#1a7f37";
const TRAJECTORY: &str = "#3b3b3b";
const PROBLEM: &str = "#d1242f";
const IDLE: &str = "#8c8c8c";
const DISK: &str = "#2f81f7";

/// Maps metres to picture coordinates (y up in metres, down in SVG).
struct Frame {
    scale: f64,
    lo: Point,
    top: f64,
}

impl Frame {
    /// A frame holding the box `lo`–`hi` in a `MAP`-sized square.
    fn new(lo: Point, hi: Point) -> Frame {
        let extent = (hi.x - lo.x).max(hi.y - lo.y).max(f64::MIN_POSITIVE);
        Frame {
            scale: MAP / extent,
            lo,
            top: hi.y,
        }
    }
    fn x(&self, x: f64) -> f64 {
        MARGIN + (x - self.lo.x) * self.scale
    }
    fn y(&self, y: f64) -> f64 {
        MARGIN + (self.top - y) * self.scale
    }
    fn p(&self, p: Point) -> (f64, f64) {
        (self.x(p.x), self.y(p.y))
    }
    fn points(&self, ring: &[Point]) -> String {
        ring.iter()
            .map(|&p| {
                let (x, y) = self.p(p);
                format!("{x:.1},{y:.1}")
            })
            .collect::<Vec<_>>()
            .join(" ")
    }
}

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

/// The SVG header, background and arrow marker.
fn header(out: &mut String, total_w: f64, total_h: f64) {
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{total_w:.0}" height="{total_h:.0}" viewBox="0 0 {total_w:.0} {total_h:.0}" font-family="Helvetica, Arial, sans-serif">"#
    );
    let _ = writeln!(
        out,
        r#"<defs><marker id="arrow" viewBox="0 0 10 10" refX="9" refY="5" markerWidth="7" markerHeight="7" orient="auto-start-reverse"><path d="M0,0 L10,5 L0,10 z" fill="{TRAJECTORY}"/></marker></defs>"#
    );
    let _ = writeln!(out, r#"<rect width="100%" height="100%" fill="white"/>"#);
}

/// A clip path named `id` made of every region's polygon.
fn clip(out: &mut String, f: &Frame, regions: &[&Region], id: &str) {
    let _ = write!(out, r#"<clipPath id="{id}">"#);
    for r in regions {
        let _ = write!(out, r#"<polygon points="{}"/>"#, f.points(r.corners()));
    }
    let _ = writeln!(out, "</clipPath>");
}

/// Region outlines.
fn outlines(out: &mut String, f: &Frame, regions: &[&Region]) {
    for r in regions {
        let _ = writeln!(
            out,
            r#"<polygon points="{}" fill="none" stroke="black" stroke-width="1.5"/>"#,
            f.points(r.corners())
        );
    }
}

/// Draws `plan` (for the UAVs of `scenario`) as a standalone SVG document.
///
/// Labels are drawn when there are at most 60 positions; larger fleets get
/// the symbols alone, smaller with the fleet, so the picture stays
/// readable.
///
/// # Examples
/// ```
/// # use cofre::{plan::pipeline::Planner, solvers::{Solver, Timing}, plan::generate::*, output::svg::render};
/// let s = generate(&GenerateParams { width: 500.0, height: 500.0, sensing_range: 120.0,
///     uavs: None, seed: 1, safety_distance: 3.0, speed: 10.0, ..Default::default() }).unwrap();
/// let p = Planner::new(&s).solver(Solver::Greedy).timing(Timing::SameSpeed).plan().unwrap().plan;
/// assert!(render(&s, &p).starts_with("<svg"));
/// ```
pub fn render(scenario: &Scenario, plan: &Plan) -> String {
    render_fleet(scenario, scenario.uavs(), plan)
}

/// [`render`], with the UAVs of `fleet` where they stand instead of the
/// scenario's (a repair plan's survivors).
pub fn render_fleet(scenario: &Scenario, fleet: &[Uav], plan: &Plan) -> String {
    let terrain = scenario.terrain();
    let (mut lo, mut hi) = terrain.bounds();
    for u in fleet {
        lo = Point::new(lo.x.min(u.x), lo.y.min(u.y));
        hi = Point::new(hi.x.max(u.x), hi.y.max(u.y));
    }
    let f = Frame::new(lo, hi);
    let (w, h) = ((hi.x - lo.x) * f.scale, (hi.y - lo.y) * f.scale);
    let total_w = MARGIN * 2.0 + w + PANEL;
    let total_h = (MARGIN * 2.0 + h).max(560.0);
    let labels = plan.positions.len() <= 60;
    let crowd = plan.moves.len().max(fleet.len());
    // Marker sizes and line widths thin out for large fleets.
    let dot = match crowd {
        0..=100 => 4.0,
        101..=1000 => 2.0,
        1001..=5000 => 1.2,
        _ => 0.7,
    };
    let line = match crowd {
        0..=100 => 1.3,
        101..=1000 => 0.6,
        _ => 0.3,
    };
    let line_opacity = if crowd > 1000 { 0.4 } else { 1.0 };
    let regions: Vec<&Region> = terrain.sites.iter().map(|s| &s.region).collect();
    let mut out = String::new();
    header(&mut out, total_w, total_h);

    // Where UAVs may start, when that is not just the regions.
    area(&mut out, &f, terrain);
    zones(&mut out, &f, terrain, labels);

    // Sensing disks at filled positions, clipped to the regions.
    // Each disk with its UAV's own range (a mixed fleet's moves carry it).
    let range_at: HashMap<&str, f64> = plan
        .moves
        .iter()
        .map(|m| {
            (
                m.position.as_str(),
                m.sensing_range.unwrap_or(plan.sensing_range),
            )
        })
        .collect();
    clip(&mut out, &f, &regions, "regions");
    out.push_str(r#"<g clip-path="url(#regions)">"#);
    out.push('\n');
    let disk_opacity = if crowd > 1000 { 0.04 } else { 0.07 };
    for (p, range) in plan
        .positions
        .iter()
        .filter_map(|p| range_at.get(p.id.as_str()).map(|&r| (p, r)))
    {
        let r = range * f.scale;
        let _ = writeln!(
            out,
            r#"<circle cx="{:.1}" cy="{:.1}" r="{r:.1}" fill="{DISK}" fill-opacity="{disk_opacity}" stroke="{DISK}" stroke-opacity="0.35" stroke-width="{}"/>"#,
            f.x(p.x),
            f.y(p.y),
            if crowd > 1000 { 0.3 } else { 1.0 }
        );
    }
    out.push_str("</g>\n");
    outlines(&mut out, &f, &regions);
    layout_edges(&mut out, &f, terrain);

    // Trajectories.
    for m in &plan.moves {
        if m.distance > 0.0 {
            let (a, b) = (f.p(m.from), f.p(m.to));
            let arrow = if crowd <= 500 {
                r#" marker-end="url(#arrow)""#
            } else {
                ""
            };
            let _ = writeln!(
                out,
                r#"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="{TRAJECTORY}" stroke-width="{line}" stroke-opacity="{line_opacity}"{arrow}/>"#,
                a.0, a.1, b.0, b.1
            );
        }
    }

    // Positions: filled ones solid, unfilled ones as red crossed squares.
    let square = 2.0 * dot;
    for p in &plan.positions {
        let (x, y) = (f.x(p.x), f.y(p.y));
        if range_at.contains_key(p.id.as_str()) {
            let _ = writeln!(
                out,
                r#"<rect x="{:.1}" y="{:.1}" width="{square:.1}" height="{square:.1}" fill="{FILLED}"/>"#,
                x - dot,
                y - dot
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
    let starts: HashMap<&str, Point> = fleet.iter().map(|u| (u.id.as_str(), u.start())).collect();
    for uav in fleet {
        let (x, y) = f.p(starts[uav.id.as_str()]);
        let id = uav.id.as_str();
        if unassigned.contains(id) {
            let _ = writeln!(
                out,
                r#"<circle cx="{x:.1}" cy="{y:.1}" r="8" fill="none" stroke="{PROBLEM}" stroke-width="2.5"/><circle cx="{x:.1}" cy="{y:.1}" r="3.5" fill="{PROBLEM}"/>"#
            );
        } else {
            let colour = if idle.contains(id) { IDLE } else { START };
            let _ = writeln!(
                out,
                r#"<circle cx="{x:.1}" cy="{y:.1}" r="{dot}" fill="{colour}"/>"#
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
        escape(plan.solver.name())
    );
    y += 28.0;
    let legend = [
        "UAV start".to_string(),
        "trajectory".to_string(),
        "filled position".to_string(),
        match plan.spacing {
            // A mixed fleet: every range that serves.
            Some(_) => {
                let ranges: Vec<f64> = plan
                    .moves
                    .iter()
                    .map(|m| m.sensing_range.unwrap_or(plan.sensing_range))
                    .collect();
                format!(
                    "sensing disks (r = {} m)",
                    crate::plan::scenario::ranges_text(&ranges)
                )
            }
            None => format!("sensing disk (r = {} m)", plan.sensing_range),
        },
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
    let paper = terrain.sites.len() == 1
        && terrain.sites[0].layout.kind == LayoutKind::Diagonals
        && terrain.sites[0].region.is_rectangle();
    let covered_word = if paper {
        "diagonals covered"
    } else {
        "layout covered"
    };
    let mut rows: Vec<(String, bool)> = vec![
        (
            format!(
                "UAVs: {}   positions: {}",
                fleet.len(),
                plan.positions.len()
            ),
            false,
        ),
        (format!("total distance: {:.1} m", s.total_distance), false),
        (format!("max distance: {:.1} m", s.max_distance), false),
        (
            format!("makespan: {:.1} s at {} m/s", s.makespan, plan.speed),
            false,
        ),
        (
            format!("crossings: {}   touching: {}", s.crossings, s.touching),
            false,
        ),
        (
            format!(
                "min separation: {} (safety {} m)",
                s.min_separation
                    .map_or("not checked".to_string(), |d| format!("{d:.2} m")),
                plan.safety_distance
            ),
            false,
        ),
        (
            format!(
                "delayed departures: {}   timing: {}",
                s.delayed, plan.timing
            ),
            false,
        ),
        (
            format!("safe in time: {}", if s.safe { "yes" } else { "NO" }),
            !s.safe,
        ),
        (
            format!(
                "{covered_word}: {}   certified: {}",
                if s.barrier_covered { "yes" } else { "NO" },
                if s.certified { "yes" } else { "NO" }
            ),
            !(s.barrier_covered && s.certified),
        ),
        (
            if s.complete {
                "positions: all filled".to_string()
            } else {
                format!("positions: {} EMPTY", plan.unfilled.len())
            },
            !s.complete,
        ),
    ];
    if let Some(spacing) = plan.spacing {
        let others: Vec<String> = plan
            .edge_spacings
            .iter()
            .map(|e| {
                let edge = if paper {
                    format!("L{}", e.edge)
                } else {
                    format!("{} edge {}", e.region, e.edge)
                };
                format!("{edge} {} m", crate::geometry::Num(e.spacing))
            })
            .collect();
        rows.push((
            if others.is_empty() {
                format!(
                    "positions {} m apart; serving:",
                    crate::geometry::Num(spacing)
                )
            } else {
                format!(
                    "positions {} m apart ({}); serving:",
                    crate::geometry::Num(spacing),
                    others.join(", ")
                )
            },
            false,
        ));
        for c in &s.ranges {
            rows.push((
                format!(
                    "  {} of {} UAVs of range {} m",
                    c.serving,
                    c.uavs,
                    crate::geometry::Num(c.range)
                ),
                false,
            ));
        }
    }
    if !paper {
        for site in &terrain.sites {
            rows.push((
                format!(
                    "region {}: {} layout, {:.0} m",
                    site.region.id, site.layout.kind, site.layout.quality.length
                ),
                false,
            ));
        }
    }
    for (row, alarm) in rows {
        let colour = if alarm { PROBLEM } else { "black" };
        let _ = writeln!(
            out,
            r#"<text x="{px:.1}" y="{y:.1}" font-size="13" fill="{colour}">{}</text>"#,
            escape(&row)
        );
        y += 20.0;
    }
    out.push_str("</svg>\n");
    out
}

/// Draws the regions of `field` with their layouts (faces tinted as
/// zones, edges dashed) and the potential positions: the picture of
/// `cofre layout --svg`.
///
/// # Examples
/// ```
/// use cofre::barrier::{Terrain, layout::LayoutKind, region::Region};
/// use cofre::barrier::potential_positions::potential_positions;
/// let terrain = Terrain::single(Region::new(800.0, 400.0), LayoutKind::Steiner).unwrap();
/// let svg = cofre::output::svg::render_layout(&terrain, &potential_positions(&terrain, 50.0, 3.0));
/// assert!(svg.contains("steiner"));
/// ```
pub fn render_layout(
    terrain: &Terrain,
    positions: &[crate::barrier::potential_positions::PotentialPosition],
) -> String {
    let (lo, hi) = terrain.bounds();
    let f = Frame::new(lo, hi);
    let (w, h) = ((hi.x - lo.x) * f.scale, (hi.y - lo.y) * f.scale);
    let total_w = MARGIN * 2.0 + w + PANEL;
    let total_h = (MARGIN * 2.0 + h).max(400.0);
    let regions: Vec<&Region> = terrain.sites.iter().map(|s| &s.region).collect();
    let mut out = String::new();
    header(&mut out, total_w, total_h);
    area(&mut out, &f, terrain);
    zones(&mut out, &f, terrain, positions.len() <= 60);
    outlines(&mut out, &f, &regions);
    layout_edges(&mut out, &f, terrain);
    let dot = match positions.len() {
        0..=200 => 3.5,
        201..=2000 => 1.5,
        _ => 0.8,
    };
    for p in positions {
        let _ = writeln!(
            out,
            r#"<circle cx="{:.1}" cy="{:.1}" r="{dot}" fill="{FILLED}"/>"#,
            f.x(p.point.x),
            f.y(p.point.y)
        );
    }
    let px = MARGIN * 2.0 + w + 20.0;
    let mut y = MARGIN + 4.0;
    let _ = writeln!(
        out,
        r#"<text x="{px:.1}" y="{y:.1}" font-size="16" font-weight="bold">cofre layout</text>"#
    );
    y += 28.0;
    for (k, site) in terrain.sites.iter().enumerate() {
        let q = &site.layout.quality;
        let count = positions.iter().filter(|p| p.region() == k).count();
        for line in [
            format!("{}: {}", site.region.id, site.layout.kind),
            format!(
                "  {} edges, {:.1} m ({:.1}% of the MST)",
                site.layout.edges.len(),
                q.length,
                100.0 * q.length / site.layout.mst_length(&site.region)
            ),
            format!("  {count} positions, {} zones", site.layout.faces.len()),
        ] {
            let _ = writeln!(
                out,
                r#"<text x="{px:.1}" y="{y:.1}" font-size="13">{}</text>"#,
                escape(&line)
            );
            y += 20.0;
        }
    }
    out.push_str("</svg>\n");
    out
}

/// Where UAVs may start, when that is not just the regions: light grey,
/// dashed.
fn area(out: &mut String, f: &Frame, terrain: &Terrain) {
    if let Some(area) = &terrain.area {
        let _ = writeln!(
            out,
            r##"<polygon points="{}" fill="#f6f6f6" stroke="#aaaaaa" stroke-width="1" stroke-dasharray="4 3"/>"##,
            f.points(area.corners())
        );
    }
}

/// Each layout's faces, tinted, numbered when there is room.
fn zones(out: &mut String, f: &Frame, terrain: &Terrain, labels: bool) {
    for site in &terrain.sites {
        for face in &site.layout.faces {
            let fill = ZONE_FILLS[(face.zone - 1) % ZONE_FILLS.len()];
            let _ = writeln!(
                out,
                r#"<polygon points="{}" fill="{fill}"/>"#,
                f.points(&face.outline)
            );
            if labels && face.outline.len() >= 3 {
                let n = face.outline.len() as f64;
                let (sx, sy) = face
                    .outline
                    .iter()
                    .fold((0.0, 0.0), |(x, y), p| (x + p.x, y + p.y));
                let c = f.p(Point::new(sx / n, sy / n));
                let _ = writeln!(
                    out,
                    r##"<text x="{:.1}" y="{:.1}" font-size="15" fill="#9a9a9a" text-anchor="middle" font-weight="bold">Zone {}</text>"##,
                    c.0, c.1, face.zone
                );
            }
        }
    }
}

/// The layout edges, dashed; on the paper's layout labelled `L1`, `L2`
/// with the corners `S1 T1 S2 T2`.
fn layout_edges(out: &mut String, f: &Frame, terrain: &Terrain) {
    for site in &terrain.sites {
        let paper = site.layout.kind == LayoutKind::Diagonals && site.region.is_rectangle();
        for (k, e) in site.layout.edges.iter().enumerate() {
            let (pa, pb) = (f.p(e.from), f.p(e.to));
            let _ = writeln!(
                out,
                r##"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="#777" stroke-width="1" stroke-dasharray="6 4"/>"##,
                pa.0, pa.1, pb.0, pb.1
            );
            if paper {
                let m = f.p(e.from.lerp(e.to, 0.1));
                let _ = writeln!(
                    out,
                    r##"<text x="{:.1}" y="{:.1}" font-size="13" fill="#555" font-style="italic">L{}</text>"##,
                    m.0 + 8.0,
                    m.1 + 4.0,
                    k + 1
                );
            }
        }
        if let (true, Some([s2, t1, t2, s1])) = (
            site.layout.kind == LayoutKind::Diagonals,
            site.region.rectangle_corners(),
        ) {
            for (p, name, dx, dy) in [
                (s1, "S1", -22.0, -6.0),
                (t1, "T1", 8.0, 18.0),
                (s2, "S2", -22.0, 16.0),
                (t2, "T2", 8.0, 18.0),
            ] {
                let q = f.p(p);
                let _ = writeln!(
                    out,
                    r#"<text x="{:.1}" y="{:.1}" font-size="13" font-weight="bold">{name}</text>"#,
                    q.0 + dx,
                    q.1 + dy
                );
            }
        } else if terrain.sites.len() > 1 {
            let (lo, hi) = site.region.bounds();
            let q = f.p(Point::new((lo.x + hi.x) / 2.0, hi.y));
            let _ = writeln!(
                out,
                r#"<text x="{:.1}" y="{:.1}" font-size="13" font-weight="bold" text-anchor="middle">{}</text>"#,
                q.0,
                q.1 - 6.0,
                escape(&site.region.id)
            );
        }
    }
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

/// Draws a formation's sensing disks (disk `i` of radius `radii[i]`) over
/// the regions, with paths on top: the picture of `cofre certify --svg`
/// and `cofre intrude --svg`.
/// `lines` are printed in the side panel under `title`.
///
/// # Examples
/// ```
/// use cofre::{geometry::Point, barrier::region::Region};
/// use cofre::output::svg::{render_barrier, Caption, PathStyle};
/// let svg = render_barrier(&[Region::new(100.0, 100.0)], &[Point::new(50.0, 50.0)], &[30.0],
///     &[(vec![[0.0, 10.0], [100.0, 10.0]], PathStyle::Witness)], "a hole",
///     &[Caption::plain("1 disk"), Caption::alarm("NOT certified")]);
/// assert!(svg.contains("<polyline"));
/// ```
pub fn render_barrier(
    regions: &[Region],
    disks: &[Point],
    radii: &[f64],
    paths: &[(Vec<[f64; 2]>, PathStyle)],
    title: &str,
    lines: &[Caption],
) -> String {
    let mut boxes = regions.iter().map(Region::bounds);
    let first = boxes
        .next()
        .unwrap_or((Point::new(0.0, 0.0), Point::new(1.0, 1.0)));
    let (lo, hi) = boxes.fold(first, |(lo, hi), (a, b)| {
        (
            Point::new(lo.x.min(a.x), lo.y.min(a.y)),
            Point::new(hi.x.max(b.x), hi.y.max(b.y)),
        )
    });
    let f = Frame::new(lo, hi);
    let (w, h) = ((hi.x - lo.x) * f.scale, (hi.y - lo.y) * f.scale);
    let total_w = MARGIN * 2.0 + w + PANEL;
    let total_h = (MARGIN * 2.0 + h).max(400.0);
    let refs: Vec<&Region> = regions.iter().collect();
    let mut out = String::new();
    header(&mut out, total_w, total_h);
    clip(&mut out, &f, &refs, "region");
    out.push_str(r#"<g clip-path="url(#region)">"#);
    out.push('\n');
    for (c, r) in disks.iter().zip(radii) {
        let _ = writeln!(
            out,
            r#"<circle cx="{:.1}" cy="{:.1}" r="{:.1}" fill="{DISK}" fill-opacity="0.18" stroke="{DISK}" stroke-opacity="0.6" stroke-width="1"/>"#,
            f.x(c.x),
            f.y(c.y),
            r * f.scale
        );
    }
    out.push_str("</g>\n");
    outlines(&mut out, &f, &refs);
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
