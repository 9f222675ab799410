//! # cofre — collision-free UAV reinforced barriers
//!
//! cofre plans how a fleet of UAVs flies from where it is to the positions
//! of a *reinforced barrier* over one or several regions of interest — a
//! tree of sensing disks inside each region reaching every corner, so that
//! intruders crossing top-down, side to side or turning are all detected —
//! without colliding and with the least flying. It starts from Kim,
//! Ben-Othman and Bellavista, "On Construction of Collision-free UAV
//! Reinforced Barrier" (the MUCofRE problem), and its future work: regions
//! of any shape, several at once, shorter layouts, different sensing ranges
//! and speeds, altitude, and the least time to form.
//!
//! ## Module map
//! Data flows one way, top to bottom; no module reaches back up.
//!
//! | module | what it holds | paper |
//! |---|---|---|
//! | [`geometry`] | points, segments, exact predicates ([`geometry::exact`]), polygons ([`geometry::polygon`]); inside the crate, point and segment grids, the closest pair, the seeded draw | — |
//! | [`geometry::frame`] | longitude/latitude ↔ metres: a WGS 84 east-north-up frame, with its error bound | — |
//! | [`validation`] | the first-error-or-all-errors `Validation` trait | — |
//! | [`barrier::region`] | regions: simple polygons, the paper's rectangle with corners `S1 T1 S2 T2` | §III, Fig. 2(c) |
//! | [`barrier::layout`] | layouts: the paper's diagonals, MST, Steiner tree, perimeter; their faces (the zones); why a tree reaching every corner is a reinforced barrier | §V-B, Fig. 4(b); §VI |
//! | [`barrier::potential_positions`] | Algorithm 1 along every layout edge, with merging of too-close positions | §V-A, Alg. 1 |
//! | `barrier::zones` | the paper's zone rule, the reference the faces are checked against (tests only) | §V-B, Fig. 4(b) |
//! | [`barrier::coverage`] | which stretches of a layout the disks leave open | — |
//! | [`barrier::certificate`] | the exact penetration certificate over any simple polygon, with a witness path | §III, Fig. 2 |
//! | [`barrier::failures`] | which UAVs (and pairs) the barrier cannot lose | — |
//! | [`barrier::intruders`] | random intruders of types I1, I2, I3 and random polylines | §III, Fig. 2 |
//! | [`solvers`] | the solvers by name ([`solvers::Solver`]), [`solvers::Timing`], their input and output | §IV-C |
//! | [`solvers::greedy_point_movement`](mod@solvers::greedy_point_movement) | the paper's zone-based greedy, zones = layout faces | §V-C, Alg. 2 |
//! | [`solvers::optimal`](mod@solvers::optimal) | the exact MUCofRE optimum over every region, never crossing (why: its module docs) | §IV-C |
//! | [`solvers::lap`] | dense shortest-augmenting-path assignment, and the every-pair certificate | — |
//! | [`solvers::line_auction`] | fleet-scale assignment: auction with best-position queries along the layout's edges | — |
//! | [`solvers::bottleneck`](mod@solvers::bottleneck) | min-max movement, then min total | §VI |
//! | [`solvers::ilp`](mod@solvers::ilp) | the paper's ILP, exact, pure-Rust MILP (small instances) | §IV-D |
//! | [`solvers::capt`](mod@solvers::capt) | CAPT: least total squared distance, flown synchronized | — |
//! | [`solvers::line_bottleneck`] | the time to form at fleet scale, without listing the pairs | §VI |
//! | [`solvers::mixed_ranges`] | mixed sensing ranges: positions and assignment chosen together, by range class, and exactly (ILP) on small instances | §VI |
//! | [`barrier::sensor`] | a downward sensor cone: its ground footprint and best altitude | §VI |
//! | [`flight`] | UAVs in time: motion, exact separation, departure delays, crossings | §IV-B |
//! | [`flight::profile`] | legs flown rest to rest: the trapezoidal time law (accelerating motion, exact separation in [`flight::motion`]) | — |
//! | [`plan::scenario`] | the input file ([`plan::scenario::ScenarioFile`]), its defaults, bounds and validation, and the validated [`Scenario`] that owns its regions and layouts | §IV-A |
//! | [`plan::scenario::geojson`] | scenarios drawn on a map: GeoJSON in, and back | — |
//! | [`plan::scenario::field`] | scenarios naming GIS files: Shapefile, KML, a fleet CSV | — |
//! | [`plan`] | the plan file `cofre-plan/1`; [`plan::report`] the verification report | — |
//! | [`plan::verify`] | the independent check of a plan against its scenario (`cofre verify`) | — |
//! | [`plan::pipeline`] | solve → build → verify → deconflict → record (`cofre plan`) | — |
//! | [`plan::repair`] | bringing the barrier back after failures, from a verified base plan | — |
//! | [`plan::generate`] | seeded random scenarios, reproducible forever | — |
//! | [`plan::input`] | reading untrusted files | — |
//! | [`output`] | pictures ([`output::svg`], in the style of Fig. 4(c)) | Fig. 4(c) |
//! | [`output::export`] | flight files: GeoJSON, QGroundControl `.plan`, `QGC WPL 110`, Skybrush zipped CSV | — |
//! | [`output::viewer`] | the interactive page that plays a plan in time (`cofre view`) | — |
//! | [`experiment`] | `cofre experiment`: sweeps, `results.csv`, `summary.md`, the charts | — |
//!
//! The command-line program (`src/bin/cofre`) parses arguments into a
//! typed configuration (`args.rs`), runs one module per command over these
//! modules (`commands/`), writes its files all or nothing (`io.rs`: staged
//! files, the interrupt clean-up), and maps the outcome to an exit code.
//! With `default-features = false` the library leaves the command line's
//! dependencies out (clap, ctrlc, indicatif, anyhow, tempfile, rustix,
//! toml, good_lp, zip).
//!
//! ## Example
//! Load a scenario, plan it, verify the plan and certify its formation:
//! ```
//! use cofre::{Planner, Scenario, barrier::certificate::certify_all, verify};
//! let scenario = Scenario::load("data/demo-scenario.json".as_ref())?;
//! let plan = Planner::new(&scenario).plan()?.plan;
//! assert!(verify(&scenario, &plan, &[]).passed);
//! let (_, disks) = scenario.formation(&plan);
//! assert!(certify_all(scenario.terrain(), &disks.centres, disks.radii())?.iter().all(|c| c.certified));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![deny(missing_docs)]

pub mod barrier;
pub mod experiment;
pub mod flight;
pub mod geometry;
pub mod output;
pub mod plan;
pub mod solvers;
#[cfg(test)]
mod test_rng;
mod union_find;
pub mod validation;

pub use barrier::layout::{Layout, LayoutKind};
pub use barrier::region::Region;
pub use barrier::{Site, Terrain};
pub use plan::pipeline::{Planned, Planner};
pub use plan::scenario::{Scenario, Uav};
pub use plan::verify::verify;
pub use plan::{Plan, PlanFileError};
pub use solvers::{Solver, Timing};
