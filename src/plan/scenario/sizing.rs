//! A scenario's layouts before anyone flies (`cofre layout`): each
//! region's layout and positions, and how many positions a fleet must fill
//! under each layout kind, to size the fleet.

use super::{Invalidity, Scenario};
use crate::barrier::layout::LayoutKind;
use strum::VariantArray;

/// One region's layout, as `cofre layout --json` lists it.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct RegionLayout {
    /// The region's id.
    pub id: String,
    /// Its layout kind.
    pub layout: LayoutKind,
    /// The layout's edges, `[[x, y], [x, y]]` each.
    pub edges: Vec<[[f64; 2]; 2]>,
    /// Their total length, metres.
    pub length: f64,
    /// The length of the corners' minimum spanning tree, metres.
    pub mst_length: f64,
    /// Whether the layout is proven shortest of its kind.
    pub exact: bool,
    /// The potential positions on it.
    pub positions: usize,
}

/// The positions a fleet must fill with one layout kind in every region.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Count {
    /// This many positions.
    Positions(usize),
    /// The layout can be built, but gives more positions than the limit.
    OverLimit,
    /// The layout cannot be built in some region.
    CannotBuild,
}

/// What [`sizing`] finds.
#[derive(Clone, Debug, PartialEq)]
pub struct Sizing {
    /// Every region's layout.
    pub regions: Vec<RegionLayout>,
    /// The positions to fill with the scenario's layouts.
    pub positions: usize,
    /// With each layout kind in every region, in [`LayoutKind::VARIANTS`]
    /// order.
    pub by_layout: Vec<(LayoutKind, Count)>,
    /// The fleet's size.
    pub uavs: usize,
}

impl Sizing {
    /// As `cofre layout --json` prints it: `regions`, `positions`,
    /// `positions_by_layout` (`null` where a layout gives no count) and
    /// `uavs`.
    pub fn to_json(&self) -> serde_json::Value {
        let counts: serde_json::Map<String, serde_json::Value> = self
            .by_layout
            .iter()
            .map(|&(kind, n)| {
                let n = match n {
                    Count::Positions(n) => Some(n),
                    Count::OverLimit | Count::CannotBuild => None,
                };
                (kind.to_string(), serde_json::json!(n))
            })
            .collect();
        serde_json::json!({
            "regions": self.regions,
            "positions": self.positions,
            "positions_by_layout": counts,
            "uavs": self.uavs,
        })
    }
}

/// The layouts and position counts of `scenario` (validated as
/// [`Scenario::for_layout`] allows: any fleet). Each layout kind is tried
/// in every region by validating the scenario again with it, without its
/// fleet.
///
/// # Examples
/// ```
/// use cofre::plan::scenario::{Scenario, sizing::{Count, sizing}};
/// let s = Scenario::load("data/demo-scenario.json".as_ref()).unwrap();
/// let z = sizing(&s);
/// assert_eq!(z.regions.len(), 1);
/// assert!(z.by_layout.iter().any(|(_, n)| *n == Count::Positions(z.positions)));
/// ```
pub fn sizing(scenario: &Scenario) -> Sizing {
    let terrain = scenario.terrain();
    let positions = scenario.positions();
    let regions = terrain
        .sites
        .iter()
        .enumerate()
        .map(|(k, site)| RegionLayout {
            id: site.region.id.clone(),
            layout: site.layout.kind,
            edges: site
                .layout
                .edges
                .iter()
                .map(|e| [[e.from.x, e.from.y], [e.to.x, e.to.y]])
                .collect(),
            length: site.layout.quality.length,
            mst_length: site.layout.mst_length(&site.region),
            exact: site.layout.quality.exact,
            positions: positions.iter().filter(|p| p.region() == k).count(),
        })
        .collect();
    let by_layout = LayoutKind::VARIANTS
        .iter()
        .map(|&kind| {
            let mut file = scenario.file().clone().with_layout(kind);
            file.uavs.clear();
            let count = match Scenario::for_layout(file) {
                Ok(s) => Count::Positions(s.positions().len()),
                Err(
                    Invalidity::TooManyPositions { .. }
                    | Invalidity::UavTooManyPositions { .. }
                    | Invalidity::ClassPositions { .. },
                ) => Count::OverLimit,
                Err(_) => Count::CannotBuild,
            };
            (kind, count)
        })
        .collect();
    Sizing {
        regions,
        positions: positions.len(),
        by_layout,
        uavs: scenario.uavs().len(),
    }
}
