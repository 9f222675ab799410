//! Benchmark instances shared by the benches: UAVs uniform in a 1000 m
//! square, onto the positions of both diagonals, `k = n`.

#![allow(dead_code)]

use cofre::barrier::potential_positions::PotentialPosition;
use cofre::geometry::Point;
use cofre::plan::generate::{GenerateParams, generate};
use cofre::plan::scenario::Scenario;
use cofre::solvers::Instance;

/// A square instance with about `n` positions and as many UAVs (seeded).
///
/// The range is chosen as `D / (n/2)`, so each diagonal gets `n/2` positions;
/// the safety distance is 0.05 m so that such dense lines stay valid.
pub fn square(n: usize, seed: u64) -> Square {
    let side = 1000.0_f64;
    let diagonal = side.hypot(side);
    let range = diagonal / (n / 2) as f64;
    // k = n exactly: one UAV per position (the centre merge may drop one).
    let terrain = cofre::barrier::Terrain::single(
        cofre::barrier::region::Region::new(side, side),
        cofre::barrier::layout::LayoutKind::Diagonals,
    )
    .expect("a square");
    let positions =
        cofre::barrier::potential_positions::potential_positions(&terrain, range, 0.05).len();
    let params = GenerateParams {
        width: side,
        height: side,
        sensing_range: range,
        uavs: Some(positions),
        seed,
        safety_distance: 0.05,
        speed: 10.0,
        ..Default::default()
    };
    let scenario = generate(&params).expect("benchmark instance");
    Square {
        positions: scenario.positions(),
        starts: scenario.starts(),
        field: scenario.terrain().clone(),
        scenario,
    }
}

/// A benchmark instance and what solvers read from it.
pub struct Square {
    /// The scenario.
    pub scenario: Scenario,
    /// Its potential positions.
    pub positions: Vec<PotentialPosition>,
    /// Its UAV starts.
    pub starts: Vec<Point>,
    /// Its regions and layouts.
    pub field: cofre::barrier::Terrain,
}

impl Square {
    /// The solver input.
    pub fn instance(&self) -> Instance<'_> {
        Instance {
            terrain: &self.field,
            starts: &self.starts,
            positions: &self.positions,
        }
    }
}
