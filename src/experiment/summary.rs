//! `summary.md` and the charts: rows grouped into cells (an instance's
//! parameters without its seed), means and spreads over the seeds.

use super::plot::{Chart, Series};
use super::{Job, Outcome, Row, Sweep};
use crate::solvers::Solver;
use crate::solvers::Timing;
use std::fmt::Write;

/// Mean, sample standard deviation, least, greatest and median.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stats {
    /// How many values.
    pub n: usize,
    /// Their mean.
    pub mean: f64,
    /// Sample standard deviation (0 for one value).
    pub sd: f64,
    /// The least.
    pub min: f64,
    /// The greatest.
    pub max: f64,
    /// The median.
    pub median: f64,
}

impl Stats {
    /// Statistics of `values`; `None` when there are none.
    ///
    /// # Examples
    /// ```
    /// let s = cofre::experiment::summary::Stats::of(&[1.0, 2.0, 6.0]).unwrap();
    /// assert_eq!((s.mean, s.median, s.min, s.max), (3.0, 2.0, 1.0, 6.0));
    /// ```
    pub fn of(values: &[f64]) -> Option<Stats> {
        if values.is_empty() {
            return None;
        }
        let n = values.len();
        let mean = values.iter().sum::<f64>() / n as f64;
        let var = if n > 1 {
            values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64
        } else {
            0.0
        };
        let mut sorted = values.to_vec();
        sorted.sort_by(f64::total_cmp);
        let median = if n % 2 == 1 {
            sorted[n / 2]
        } else {
            (sorted[n / 2 - 1] + sorted[n / 2]) / 2.0
        };
        Some(Stats {
            n,
            mean,
            sd: var.sqrt(),
            min: sorted[0],
            max: sorted[n - 1],
            median,
        })
    }
}

/// One cell's solved instances: each with its measures, in seed order.
type Solved<'a> = [(&'a Job, &'a super::Measures)];

/// An instance's parameters without its seed.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Cell {
    shape: crate::plan::generate::Shape,
    layout: crate::barrier::layout::LayoutKind,
    width: f64,
    height: f64,
    range: f64,
    safety: f64,
    fleet: f64,
    positions: usize,
    uavs: usize,
    fast: f64,
    factor: f64,
    long: f64,
    long_factor: f64,
}

impl Cell {
    fn of(j: &Job) -> Cell {
        Cell {
            shape: j.shape,
            layout: j.layout,
            width: j.width,
            height: j.height,
            range: j.sensing_range,
            safety: j.safety_distance,
            fleet: j.fleet_factor,
            positions: j.positions,
            uavs: j.uavs,
            fast: j.fast_fraction,
            factor: j.fast_factor,
            long: j.long_fraction,
            long_factor: j.long_factor,
        }
    }

    fn columns(&self) -> String {
        // The paper's case reads as before; other shapes and layouts say so.
        let shape = if self.shape == crate::plan::generate::Shape::Rectangle
            && self.layout == crate::barrier::layout::LayoutKind::Diagonals
        {
            String::new()
        } else {
            format!(" {}, {}", self.shape.name(), self.layout)
        };
        // A mixed fleet says so too.
        let shape = if self.fast > 0.0 {
            format!("{shape}, {}% at {}×", 100.0 * self.fast, self.factor)
        } else {
            shape
        };
        let shape = if self.long > 0.0 {
            format!("{shape}, {}% see {}×", 100.0 * self.long, self.long_factor)
        } else {
            shape
        };
        format!(
            "| {} × {}{shape} | {} | {} | {} | {} | {} ",
            self.width, self.height, self.range, self.safety, self.positions, self.fleet, self.uavs
        )
    }
}

/// `k = n`, `k = 1.5n`.
fn fleet_label(f: f64) -> String {
    if f == 1.0 {
        "k = n".into()
    } else {
        format!("k = {f}n")
    }
}

const CELL_HEADER: &str = "| region (m) | r (m) | safety (m) | positions | k/n | UAVs ";
const CELL_RULE: &str = "|---|---:|---:|---:|---:|---:";

/// The cells in sweep order.
fn cells(rows: &[Row]) -> Vec<Cell> {
    let mut out: Vec<Cell> = Vec::new();
    for r in rows {
        let c = Cell::of(&r.job);
        if !out.contains(&c) {
            out.push(c);
        }
    }
    out
}

/// The solved measures of one cell, solver and timing (in seed order).
fn solved<'a>(
    rows: &'a [Row],
    cell: &Cell,
    solver: Solver,
    timing: Option<Timing>,
) -> Vec<(&'a Job, &'a super::Measures)> {
    // The main tables read the sweep's first deconfliction mode.
    let primary = rows.first().map(|r| r.deconflict);
    rows.iter()
        .filter(|r| {
            Cell::of(&r.job) == *cell
                && r.solver == solver
                && timing.is_none_or(|t| r.timing == t)
                && Some(r.deconflict) == primary
        })
        .filter_map(|r| match &r.outcome {
            Outcome::Solved(m) => Some((&r.job, m)),
            _ => None,
        })
        .collect()
}

/// The timing a solver's distances are read from (distances do not depend
/// on timing; the solver's own model or the sweep's first).
fn reference_timing(sweep: &Sweep, solver: Solver) -> Timing {
    solver.timing().unwrap_or(sweep.timings[0])
}

fn stat<'a>(
    items: impl Iterator<Item = &'a super::Measures>,
    f: fn(&super::Measures) -> f64,
) -> Option<Stats> {
    Stats::of(&items.map(f).collect::<Vec<_>>())
}

/// A pivot table: one row per cell, one column per solver.
fn pivot(
    out: &mut String,
    sweep: &Sweep,
    rows: &[Row],
    timing: Option<Timing>,
    show: &dyn Fn(&Solved) -> String,
) {
    let _ = write!(out, "{CELL_HEADER}");
    for s in &sweep.solvers {
        let _ = write!(out, "| {} ", s.name());
    }
    let _ = writeln!(
        out,
        "|\n{CELL_RULE}{}|",
        "|---:".repeat(sweep.solvers.len())
    );
    for c in cells(rows) {
        out.push_str(&c.columns());
        for &s in &sweep.solvers {
            // A solver's own timing model first, then the asked one.
            let t = s.timing().or(timing).unwrap_or(reference_timing(sweep, s));
            let got = solved(rows, &c, s, Some(t));
            let text = if got.is_empty() {
                "—".to_string()
            } else {
                show(&got)
            };
            let _ = write!(out, "| {text} ");
        }
        out.push_str("|\n");
    }
    out.push('\n');
}

/// `summary.md`: the sweep, then tables of distances, the greedy against
/// the optimum, longest moves, solve times and collision safety per timing
/// model. `command` is the command line that regenerates it.
pub fn markdown(sweep: &Sweep, rows: &[Row], command: &str) -> String {
    let mut out = String::new();
    let list = |v: &[f64]| v.iter().map(f64::to_string).collect::<Vec<_>>().join(", ");
    let _ = writeln!(out, "# cofre experiment\n");
    let _ = writeln!(
        out,
        "Regenerate with `{command}` (same numbers on every run; solve times vary).\n"
    );
    let _ = writeln!(
        out,
        "- sides {} m, aspect ratios {}, sensing ranges {} m, fleet factors (k/n) {}, safety distances {} m, speed {} m/s",
        list(&sweep.sides),
        list(&sweep.aspect_ratios),
        list(&sweep.sensing_ranges),
        list(&sweep.fleet_factors),
        list(&sweep.safety_distances),
        sweep.speed
    );
    if sweep.fast_fractions.iter().any(|&f| f > 0.0) {
        let _ = writeln!(
            out,
            "- fleet mixes: fractions {} of the fleet fly {}× faster ({} m/s)",
            list(&sweep.fast_fractions),
            sweep.fast_factor,
            sweep.speed * sweep.fast_factor
        );
    }
    if sweep.long_fractions.iter().any(|&f| f > 0.0) {
        let _ = writeln!(
            out,
            "- range mixes: fractions {} of the fleet see {}× the sensing range",
            list(&sweep.long_fractions),
            sweep.long_factor
        );
    }
    let _ = writeln!(
        out,
        "- solvers {}; timing models {}; seeds {}–{} ({} per cell)",
        sweep
            .solvers
            .iter()
            .map(|s| s.name())
            .collect::<Vec<_>>()
            .join(", "),
        sweep
            .timings
            .iter()
            .map(|t| t.name())
            .collect::<Vec<_>>()
            .join(", "),
        sweep.first_seed,
        sweep.first_seed + sweep.seeds - 1,
        sweep.seeds
    );
    let default_shape = sweep.shapes == [crate::plan::generate::Shape::Rectangle]
        && sweep.layouts == [crate::barrier::layout::LayoutKind::Diagonals];
    if !default_shape {
        let _ = writeln!(
            out,
            "- shapes {}; layouts {}",
            sweep
                .shapes
                .iter()
                .map(|s| s.name())
                .collect::<Vec<_>>()
                .join(", "),
            sweep
                .layouts
                .iter()
                .map(|l| l.name())
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    let count = |f: fn(&Outcome) -> bool| rows.iter().filter(|r| f(&r.outcome)).count();
    let _ = writeln!(
        out,
        "- {} rows: {} solved, {} refused as too large (ILP), {} infeasible (ILP), {} errors\n",
        rows.len(),
        count(|o| matches!(o, Outcome::Solved(_))),
        count(|o| matches!(o, Outcome::TooLarge)),
        count(|o| matches!(o, Outcome::Infeasible)),
        count(|o| matches!(o, Outcome::Error(_)))
    );

    if sweep.layouts.len() > 1 || sweep.shapes.len() > 1 {
        layouts(&mut out, sweep, rows);
    }
    let skipped = super::skipped(sweep);
    if !skipped.is_empty() {
        let list: Vec<String> = skipped
            .iter()
            .map(|(s, l)| format!("{} with {l}", s.name()))
            .collect();
        let _ = writeln!(
            out,
            "Left out (the layout cannot be built on the shape): {}.\n",
            list.join(", ")
        );
    }

    let _ = writeln!(out, "## Total distance (m): mean ± sd over seeds\n");
    pivot(&mut out, sweep, rows, None, &|got| {
        let s = stat(got.iter().map(|g| g.1), |m| m.total_distance).expect("nonempty");
        format!("{:.1} ± {:.1}", s.mean, s.sd)
    });

    if sweep.solvers.contains(&Solver::Greedy) && sweep.solvers.contains(&Solver::Optimal) {
        let _ = writeln!(out, "## Greedy-Point-Movement against the optimum\n");
        let _ = writeln!(
            out,
            "Ratio of total distances on the same instance (below 1 when the greedy leaves positions empty: it flies less and builds less), then over the instances where the greedy filled every position; *complete*: every position filled; *certified*: no path crosses unseen.\n"
        );
        let _ = writeln!(
            out,
            "{CELL_HEADER}| greedy / optimal: mean (min–max) | on complete plans: mean (count) | complete | certified | unfilled positions: mean (max) | unassigned UAVs: mean |\n{CELL_RULE}|---:|---:|---:|---:|---:|---:|"
        );
        for c in cells(rows) {
            let g = solved(
                rows,
                &c,
                Solver::Greedy,
                Some(reference_timing(sweep, Solver::Greedy)),
            );
            let o = solved(
                rows,
                &c,
                Solver::Optimal,
                Some(reference_timing(sweep, Solver::Optimal)),
            );
            let pairs: Vec<(bool, f64)> = g
                .iter()
                .filter_map(|(j, m)| {
                    o.iter()
                        .find(|(k, _)| k.seed == j.seed)
                        .map(|(_, best)| (m.complete, m.total_distance / best.total_distance))
                })
                .collect();
            let ratios: Vec<f64> = pairs.iter().map(|p| p.1).collect();
            let complete: Vec<f64> = pairs.iter().filter(|p| p.0).map(|p| p.1).collect();
            let on_complete = match Stats::of(&complete) {
                Some(c) => format!("{:.3} ({})", c.mean, c.n),
                None => "— (0)".to_string(),
            };
            let (Some(r), Some(u)) = (
                Stats::of(&ratios),
                stat(g.iter().map(|x| x.1), |m| m.unfilled as f64),
            ) else {
                continue;
            };
            let share = |f: fn(&super::Measures) -> bool| {
                100.0 * g.iter().filter(|x| f(x.1)).count() as f64 / g.len() as f64
            };
            let unassigned =
                stat(g.iter().map(|x| x.1), |m| m.unassigned as f64).expect("nonempty");
            let _ = writeln!(
                out,
                "{}| {:.3} ({:.3}–{:.3}) | {on_complete} | {:.0}% | {:.0}% | {:.2} ({}) | {:.2} |",
                c.columns(),
                r.mean,
                r.min,
                r.max,
                share(|m| m.complete),
                share(|m| m.certified),
                u.mean,
                u.max,
                unassigned.mean
            );
        }
        out.push('\n');
    }

    let _ = writeln!(out, "## Longest move (m): mean\n");
    pivot(&mut out, sweep, rows, None, &|got| {
        format!(
            "{:.1}",
            stat(got.iter().map(|g| g.1), |m| m.max_distance)
                .expect("nonempty")
                .mean
        )
    });

    let _ = writeln!(out, "## Time to form (s): mean\n");
    let _ = writeln!(
        out,
        "The last arrival, when the barrier stands (after deconfliction). `bottleneck` minimises it, each UAV at its own speed; `optimal` minimises the total distance.\n"
    );
    pivot(&mut out, sweep, rows, None, &|got| {
        format!(
            "{:.1}",
            stat(got.iter().map(|g| g.1), |m| m.makespan)
                .expect("nonempty")
                .mean
        )
    });

    if sweep.long_fractions.iter().any(|&f| f > 0.0) {
        let _ = writeln!(out, "## Mixed ranges: UAVs flying, positions saved\n");
        let _ = writeln!(
            out,
            "Mean UAVs standing on a position; in brackets the share of the cell's positions at its one range `r` that the barrier no longer needs (positions spaced by a longer range: [`cofre::solvers::mixed_ranges`]), and the share of plans whose positions the long-range UAVs hold alone.\n"
        );
        pivot(&mut out, sweep, rows, None, &|got| {
            let serving = stat(got.iter().map(|g| g.1), |m| m.serving as f64).expect("nonempty");
            let n = got.len() as f64;
            let saved = got
                .iter()
                .map(|g| 1.0 - (g.1.serving + g.1.unfilled) as f64 / g.0.positions as f64)
                .sum::<f64>()
                / n;
            let long = got
                .iter()
                .filter(|g| g.1.spacing > g.0.sensing_range)
                .count();
            format!(
                "{:.1} ({:.0}% saved, {:.0}% long)",
                serving.mean,
                100.0 * saved,
                100.0 * long as f64 / n
            )
        });
    }

    let _ = writeln!(out, "## Solve time (ms): median (max)\n");
    let _ = writeln!(
        out,
        "The solver alone, instances running in parallel on all cores.\n"
    );
    pivot(&mut out, sweep, rows, None, &|got| {
        let s = stat(got.iter().map(|g| g.1), |m| m.solve_seconds * 1e3).expect("nonempty");
        format!("{:.2} ({:.2})", s.median, s.max)
    });

    for &t in &sweep.timings {
        let _ = writeln!(out, "## Collision safety, {} timing\n", t.name());
        let _ = writeln!(
            out,
            "Safe plans (no two UAVs ever closer than the safety distance, after the sweep's first deconfliction mode); mean delayed UAVs; least separation over the seeds (m).\n"
        );
        pivot(&mut out, sweep, rows, Some(t), &|got| {
            let safe = 100.0 * got.iter().filter(|g| g.1.safe).count() as f64 / got.len() as f64;
            let delayed = stat(got.iter().map(|g| g.1), |m| m.delayed as f64).expect("nonempty");
            let sep = stat(got.iter().map(|g| g.1), |m| m.min_separation).expect("nonempty");
            format!("{safe:.0}%, {:.1}, {:.2}", delayed.mean, sep.min)
        });
    }
    deconfliction(&mut out, sweep, rows);
    out
}

/// Per deconfliction mode, solver and timing model, over every instance:
/// how many plans stay unsafe, and what safety costs against the solver's
/// own plan (extra distance, extra makespan, layers).
fn deconfliction(out: &mut String, sweep: &Sweep, rows: &[Row]) {
    let _ = writeln!(
        out,
        "## Deconfliction ({})

Over every instance: plans, unsafe plans, and the cost of safety against the solver's own assignment under its timing model alone — mean extra distance (m, reassignment only), mean and largest extra makespan (s: delays, climbs, descents), mean and largest transit layers.
",
        sweep
            .deconflicts
            .iter()
            .map(|d| d.name())
            .collect::<Vec<_>>()
            .join(", ")
    );
    let _ = writeln!(
        out,
        "| deconflict | solver | timing | plans | unsafe | extra distance | extra makespan (max) | layers (max) |\n|---|---|---|---:|---:|---:|---:|---:|"
    );
    for &mode in &sweep.deconflicts {
        for (solver, timing) in super::runs(sweep) {
            let got: Vec<&super::Measures> = rows
                .iter()
                .filter(|r| r.deconflict == mode && r.solver == solver && r.timing == timing)
                .filter_map(|r| match &r.outcome {
                    Outcome::Solved(m) => Some(m),
                    _ => None,
                })
                .collect();
            if got.is_empty() {
                continue;
            }
            let n = got.len() as f64;
            let mean =
                |f: &dyn Fn(&super::Measures) -> f64| got.iter().map(|m| f(m)).sum::<f64>() / n;
            let max =
                |f: &dyn Fn(&super::Measures) -> f64| got.iter().map(|m| f(m)).fold(0.0, f64::max);
            let _ = writeln!(
                out,
                "| {} | {} | {} | {} | {} | {:.1} | {:.1} ({:.1}) | {:.2} ({:.0}) |",
                mode.name(),
                solver.name(),
                timing.name(),
                got.len(),
                got.iter().filter(|m| !m.safe).count(),
                mean(&|m| m.extra_distance),
                mean(&|m| m.extra_makespan),
                max(&|m| m.extra_makespan),
                mean(&|m| m.layers as f64),
                max(&|m| m.layers as f64),
            );
        }
    }
    out.push('\n');
}

/// The layout comparison: per shape, box, range and fleet factor, the
/// positions each layout needs (UAVs at `k = n`) and the optimum's mean
/// total distance, with the savings of `steiner` against `diagonals`.
fn layouts(out: &mut String, sweep: &Sweep, rows: &[Row]) {
    use crate::barrier::layout::LayoutKind;
    let _ = writeln!(
        out,
        "## Layouts: UAVs needed and total distance\n\nPositions per layout (the UAVs a `k = n` fleet needs) and the `optimal` plan's mean total distance (m); the last columns: `steiner` against `diagonals`, less is better.\n"
    );
    let _ = write!(out, "| shape | region (m) | r (m) | k/n ");
    for l in &sweep.layouts {
        let _ = write!(out, "| {l}: positions | {l}: distance ");
    }
    let compare = sweep.layouts.contains(&LayoutKind::Steiner)
        && sweep.layouts.contains(&LayoutKind::Diagonals);
    if compare {
        let _ = write!(
            out,
            "| steiner/diagonals positions | steiner/diagonals distance "
        );
    }
    let _ = writeln!(
        out,
        "|\n|---|---|---:|---:{}{}|",
        "|---:|---:".repeat(sweep.layouts.len()),
        if compare { "|---:|---:" } else { "" }
    );
    let all = cells(rows);
    let mut seen: Vec<(crate::plan::generate::Shape, f64, f64, f64, f64, f64)> = Vec::new();
    for c in &all {
        let key = (c.shape, c.width, c.height, c.range, c.safety, c.fleet);
        if seen.contains(&key) {
            continue;
        }
        seen.push(key);
        let _ = write!(
            out,
            "| {} | {} × {} | {} | {} ",
            c.shape.name(),
            c.width,
            c.height,
            c.range,
            c.fleet
        );
        let mut per: Vec<Option<(usize, f64)>> = Vec::new();
        for &l in &sweep.layouts {
            let cell = all.iter().find(|d| {
                (d.shape, d.width, d.height, d.range, d.safety, d.fleet) == key && d.layout == l
            });
            let got = cell.map(|d| {
                let o = solved(
                    rows,
                    d,
                    Solver::Optimal,
                    Some(reference_timing(sweep, Solver::Optimal)),
                );
                (
                    d.positions,
                    stat(o.iter().map(|g| g.1), |m| m.total_distance).map(|s| s.mean),
                )
            });
            match got {
                Some((n, Some(dist))) => {
                    let _ = write!(out, "| {n} | {dist:.1} ");
                    per.push(Some((n, dist)));
                }
                Some((n, None)) => {
                    let _ = write!(out, "| {n} | — ");
                    per.push(None);
                }
                None => {
                    let _ = write!(out, "| — | — ");
                    per.push(None);
                }
            }
        }
        if compare {
            let at = |k: LayoutKind| {
                sweep
                    .layouts
                    .iter()
                    .position(|&l| l == k)
                    .and_then(|i| per[i])
            };
            match (at(LayoutKind::Steiner), at(LayoutKind::Diagonals)) {
                (Some((ns, ds)), Some((nd, dd))) => {
                    let _ = write!(
                        out,
                        "| {:+.1}% | {:+.1}% ",
                        100.0 * (ns as f64 / nd as f64 - 1.0),
                        100.0 * (ds / dd - 1.0)
                    );
                }
                _ => {
                    let _ = write!(out, "| — | — ");
                }
            }
        }
        out.push_str("|\n");
    }
    out.push('\n');
}

/// The charts, with their file names: total distance, greedy unfilled
/// fraction, solve time (log-log), least separation and delays per timing
/// model — all against fleet size. Curves over fleet size use the first
/// side, aspect ratio and safety distance of the sweep (and, except for the
/// unfilled fraction, the first fleet factor).
pub fn charts(sweep: &Sweep, rows: &[Row]) -> Vec<(&'static str, Chart)> {
    let base = |c: &Cell, fleet: Option<f64>| {
        c.shape == sweep.shapes[0]
            && c.layout == sweep.layouts[0]
            && c.width == sweep.sides[0]
            && c.height == sweep.sides[0] * sweep.aspect_ratios[0]
            && c.safety == sweep.safety_distances[0]
            && fleet.is_none_or(|f| c.fleet == f)
    };
    let all = cells(rows);
    let first_fleet = sweep.fleet_factors[0];
    let series_for =
        |solver: Solver, timing: Timing, fleet: f64, f: &dyn Fn(&Solved) -> Option<f64>| {
            all.iter()
                .filter(|c| base(c, Some(fleet)))
                .filter_map(|c| {
                    let got = solved(rows, c, solver, Some(timing));
                    if got.is_empty() {
                        return None;
                    }
                    f(&got).map(|y| (c.uavs as f64, y))
                })
                .collect::<Vec<_>>()
        };
    let mean = |f: fn(&super::Measures) -> f64| {
        move |got: &Solved| stat(got.iter().map(|g| g.1), f).map(|s| s.mean)
    };
    let where_ = format!(
        "{} × {} m region, safety {} m, {}; mean over {} seeds",
        sweep.sides[0],
        sweep.sides[0] * sweep.aspect_ratios[0],
        sweep.safety_distances[0],
        fleet_label(first_fleet),
        sweep.seeds
    );
    let mut out = Vec::new();
    let by_solver = |f: &dyn Fn(&Solved) -> Option<f64>| -> Vec<Series> {
        sweep
            .solvers
            .iter()
            .map(|&s| Series {
                name: s.name().to_string(),
                points: series_for(s, reference_timing(sweep, s), first_fleet, f),
            })
            .collect()
    };
    out.push((
        "total-distance.svg",
        Chart {
            title: "Total distance flown against fleet size".into(),
            subtitle: if sweep.solvers.contains(&Solver::Greedy) {
                format!("{where_} (the greedy flies less by leaving positions empty)")
            } else {
                where_.clone()
            },
            x_label: "UAVs".into(),
            y_label: "total distance (m)".into(),
            log_x: true,
            log_y: true,
            series: by_solver(&mean(|m| m.total_distance)),
            reference: None,
        },
    ));
    if sweep.solvers.contains(&Solver::Greedy) {
        out.push((
            "greedy-unfilled.svg",
            Chart {
                title: "Greedy-Point-Movement: positions left empty".into(),
                subtitle: where_.replace(&format!("{}; ", fleet_label(first_fleet)), ""),
                x_label: "UAVs".into(),
                y_label: "unfilled positions (% of positions)".into(),
                log_x: true,
                log_y: false,
                series: sweep
                    .fleet_factors
                    .iter()
                    .map(|&f| Series {
                        name: fleet_label(f),
                        points: series_for(
                            Solver::Greedy,
                            reference_timing(sweep, Solver::Greedy),
                            f,
                            &|got| {
                                stat(got.iter().map(|g| g.1), |m| m.unfilled as f64)
                                    .map(|s| 100.0 * s.mean / got[0].0.positions as f64)
                            },
                        ),
                    })
                    .collect(),
                reference: None,
            },
        ));
    }
    out.push((
        "solve-time.svg",
        Chart {
            title: "Solve time against fleet size".into(),
            subtitle: where_.replace("mean over", "median over"),
            x_label: "UAVs".into(),
            y_label: "solve time (ms)".into(),
            log_x: true,
            log_y: true,
            series: by_solver(&|got| {
                stat(got.iter().map(|g| g.1), |m| m.solve_seconds * 1e3).map(|s| s.median)
            }),
            reference: None,
        },
    ));
    let per_timing = |f: &dyn Fn(&Solved) -> Option<f64>| -> Vec<Series> {
        super::runs(sweep)
            .into_iter()
            .filter(|(s, _)| *s != Solver::Ilp)
            .map(|(s, t)| Series {
                name: format!("{}, {}", s.name(), t.name()),
                points: series_for(s, t, first_fleet, f),
            })
            .collect()
    };
    out.push((
        "min-separation.svg",
        Chart {
            title: "Least separation between two UAVs, per timing model".into(),
            subtitle: where_.replace("mean over", "least over"),
            x_label: "UAVs".into(),
            y_label: "least separation (m)".into(),
            log_x: true,
            log_y: true,
            series: per_timing(&|got| {
                stat(got.iter().map(|g| g.1), |m| m.min_separation).map(|s| s.min)
            }),
            reference: Some((
                format!("safety distance {} m", sweep.safety_distances[0]),
                sweep.safety_distances[0],
            )),
        },
    ));
    out.push((
        "delays.svg",
        Chart {
            title: "Delayed departures, per timing model".into(),
            subtitle: where_,
            x_label: "UAVs".into(),
            y_label: "UAVs delayed (mean)".into(),
            log_x: true,
            log_y: false,
            series: per_timing(&mean(|m| m.delayed as f64)),
            reference: None,
        },
    ));
    out
}
