//! # cofre — collision-free UAV reinforced barriers
//!
//! cofre plans how a fleet of UAVs flies from where it is to the positions
//! of a *reinforced barrier* over a rectangular region — both diagonals
//! covered, so that intruders crossing top-down, side to side or turning are
//! all detected — without colliding trajectories and with the least flying.
//! It starts from Kim, Ben-Othman and Bellavista, "On Construction of
//! Collision-free UAV Reinforced Barrier" (the MUCofRE problem).
//!
//! ## Module map
//! Read in this order:
//!
//! | module | what it holds | paper |
//! |---|---|---|
//! | [`geometry`] | points, segments, exact orientation and segment-intersection predicates | — |
//! | [`region`] | the rectangle, corners `S1 T1 S2 T2`, barrier lines `L1 L2` | §III, Fig. 2(c) |
//! | [`potential_positions`] | Algorithm 1, with merging of too-close positions | §V-A, Alg. 1 |
//! | [`zones`] | the four zones and which positions each may use | §V-B, Fig. 4(b) |
//! | [`scenario`] | the input file, its defaults and its validation | §IV-A |
//! | [`validation`] | the first-error-or-all-errors `Validation` trait | — |
//! | [`solvers`] | the solvers by name ([`solvers::Solver`]), their input and output | §IV-C |
//! | [`solvers::greedy_point_movement`](mod@solvers::greedy_point_movement) | the paper's zone-based greedy | §V-C, Alg. 2 |
//! | [`solvers::optimal`](mod@solvers::optimal) | the exact MUCofRE optimum, never crossing (why: its module docs) | §IV-C |
//! | [`solvers::lap`] | dense shortest-augmenting-path assignment, and the every-pair certificate | — |
//! | [`solvers::line_auction`] | fleet-scale assignment: auction with best-position queries on the lines | — |
//! | [`solvers::bottleneck`](mod@solvers::bottleneck) | min-max movement, then min total | §VI |
//! | [`solvers::ilp`](mod@solvers::ilp) | the paper's ILP, exact, pure-Rust MILP (small instances) | §IV-D |
//! | [`solvers::capt`](mod@solvers::capt) | CAPT: least total squared distance, flown synchronized | — |
//! | [`motion`] | UAVs in time: wait, fly straight, hover; exact closest approach of two | — |
//! | [`separation`] | the fleet's least distance at any instant, and every pair too close | — |
//! | [`verify`] | the independent check of a plan against its scenario (`cofre verify`) | — |
//! | [`schedule`] | repairing timing by delaying departures | — |
//! | [`certificate`] | the exact penetration certificate: can any path cross unseen? with a witness path | §III, Fig. 2 |
//! | [`exact`] | exact dyadic arithmetic and signs of sums with square roots, for the certificate | — |
//! | [`failures`] | which UAVs (and pairs) the barrier cannot lose | — |
//! | [`repair`] | bringing the barrier back after failures, from the standing formation | — |
//! | [`intruders`] | random intruders of types I1, I2, I3 and random polylines, detected or not | §III, Fig. 2 |
//! | [`segment_grid`] | a grid that proposes segment pairs that may meet | — |
//! | [`crossings`] | counting crossing and touching trajectory pairs | §IV-B |
//! | [`plan`] | the output file `cofre-plan/1` and its summary | — |
//! | [`experiment`] | `cofre experiment`: sweeps, `results.csv`, `summary.md`, the charts ([`experiment::config`], [`experiment::csv`], [`experiment::summary`], [`experiment::plot`]) | — |
//! | [`generate`] | seeded random scenarios, reproducible forever | — |
//! | [`svg`] | pictures in the style of Fig. 4(c), and barrier pictures with witness and intruder paths | Fig. 4(c) |
//! | [`io`] | atomic file writes | — |
//!
//! The command-line program (`src/bin/cofre`) parses arguments into a
//! validated configuration and calls these modules.
//!
//! ## Example
//! ```
//! use cofre::{plan::Plan, barrier::region::Region, plan::scenario::{Scenario, Uav}, solvers::{Instance, Solver}};
//! let scenario = Scenario {
//!     region: Region::new(100.0, 100.0), sensing_range: 80.0,
//!     safety_distance: 3.0, speed: 10.0,
//!     uavs: [(50.0, 90.0), (10.0, 50.0), (50.0, 10.0), (90.0, 50.0)].iter().enumerate()
//!         .map(|(i, &(x, y))| Uav { id: format!("u{}", i + 1), x, y }).collect(),
//! };
//! let positions = scenario.positions();
//! let starts = scenario.starts();
//! let instance = Instance { region: scenario.region, starts: &starts, positions: &positions };
//! let assignment = Solver::Greedy.solve(&instance).unwrap();
//! let plan = Plan::new(&scenario, &positions, "greedy", &assignment, cofre::solvers::Timing::SameSpeed);
//! assert!(plan.summary.complete);
//! assert_eq!(plan.summary.crossings, 0);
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
pub mod validation;
