//! The barrier: the regions to guard, their layouts, where UAVs must stand
//! (Algorithm 1 along the layout), the zones, and the guarantees a
//! formation gives (coverage, the certificate, failures, intruders).

pub mod certificate;
pub mod coverage;
pub mod disks;
pub mod edge;
pub mod failures;
pub mod intruders;
pub mod layout;
pub mod potential_positions;
pub mod region;
pub mod sensor;
#[cfg(test)]
mod zones;

use crate::geometry::Point;
use crate::geometry::polygon::Polygon;
use layout::Layout;
use region::Region;

/// One region with its layout.
#[derive(Clone, Debug, PartialEq)]
pub struct Site {
    /// The region.
    pub region: Region,
    /// Its layout.
    pub layout: Layout,
}

/// Everything a barrier is built over: one or several regions (which do
/// not overlap), each with its layout, and where UAVs may start.
///
/// # Examples
/// ```
/// use cofre::barrier::{Terrain, layout::LayoutKind, region::Region};
/// use cofre::geometry::Point;
/// let terrain = Terrain::single(Region::new(1000.0, 1000.0), LayoutKind::Diagonals).unwrap();
/// assert_eq!(terrain.zone_of(Point::new(500.0, 900.0)), Some(0)); // the paper's zone 1
/// assert!(terrain.may_start_at(Point::new(0.0, 0.0)));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Terrain {
    /// The regions, in file order.
    pub sites: Vec<Site>,
    /// Where UAVs may start; `None`: in any region.
    pub area: Option<Polygon>,
    /// The first global zone index of each site.
    zone_offsets: Vec<usize>,
}

impl Terrain {
    /// A field of `sites` and an optional start `area`.
    pub fn new(sites: Vec<Site>, area: Option<Polygon>) -> Terrain {
        let mut zone_offsets = Vec::with_capacity(sites.len());
        let mut next = 0;
        for s in &sites {
            zone_offsets.push(next);
            next += s.layout.faces.len();
        }
        Terrain {
            sites,
            area,
            zone_offsets,
        }
    }

    /// One region with layout `kind`, starts anywhere in it.
    ///
    /// # Errors
    /// As [`Layout::build`].
    pub fn single(
        region: Region,
        kind: layout::LayoutKind,
    ) -> Result<Terrain, layout::LayoutError> {
        let layout = Layout::build(&region, kind)?;
        Ok(Terrain::new(vec![Site { region, layout }], None))
    }

    /// The global index of zone number `zone` (1-based) of site `site`.
    pub fn zone_index(&self, site: usize, zone: usize) -> usize {
        self.zone_offsets[site] + zone - 1
    }

    /// How many zones all sites have together.
    pub fn zone_count(&self) -> usize {
        self.sites.iter().map(|s| s.layout.faces.len()).sum()
    }

    /// The global zone holding `p`: the first site's lowest-numbered face
    /// containing it; `None` outside every region.
    pub fn zone_of(&self, p: Point) -> Option<usize> {
        self.sites
            .iter()
            .enumerate()
            .find_map(|(k, s)| s.layout.zone_of(p).map(|z| self.zone_index(k, z)))
    }

    /// True when a UAV may start at `p`: inside the area, or with no area
    /// inside some region.
    pub fn may_start_at(&self, p: Point) -> bool {
        match &self.area {
            Some(a) => a.contains(p),
            None => self.sites.iter().any(|s| s.region.contains(p)),
        }
    }

    /// The least and greatest coordinates of every region and the area.
    pub fn bounds(&self) -> (Point, Point) {
        let mut boxes: Vec<(Point, Point)> = self.sites.iter().map(|s| s.region.bounds()).collect();
        if let Some(a) = &self.area {
            boxes.push(a.bounds());
        }
        boxes.iter().skip(1).fold(boxes[0], |(lo, hi), (a, b)| {
            (
                Point::new(lo.x.min(a.x), lo.y.min(a.y)),
                Point::new(hi.x.max(b.x), hi.y.max(b.y)),
            )
        })
    }
}
