//! Failure tolerance (`cofre verify --failures K`): which UAVs of a formation
//! the barrier cannot lose.
//!
//! For `K = 1`, every UAV is removed in turn and the rest certified
//! ([`crate::barrier::certificate::is_certified`]); a UAV is *critical* when the
//! barrier no longer certifies without it. For `K = 2`, every pair of UAVs
//! neither of which is critical alone is tried too. With the paper's
//! spacing `r` each point of a diagonal lies in two disks except near the
//! starting corners `S1`, `S2`, so exactly the two corner UAVs are critical.
//!
//! Most losses cannot change the answer: the certificate depends only on
//! the components of the disks' overlap graph and where they touch the
//! boundary, so removing a disk that touches no side and is no articulation
//! point of the graph leaves it as it was. Only the others are certified
//! again (for pairs: the second disk of a pair is re-certified when it
//! touches a side or is an articulation point once the first is gone). A
//! test checks this pruning against certifying every set.

use crate::barrier::certificate::{CertificateError, is_certified, overlap_graph};
use crate::barrier::disks::Radii;
use crate::barrier::region::Region;
use crate::geometry::Point;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// The largest `K` supported (pairs; triples grow as `n³`).
pub const MAX_FAILURES: usize = 2;

/// The largest formation whose pairs (`K = 2`) are decided: the pairs grow
/// as `n²` (about 10 s at 2,000 UAVs on two cores, 47 s at 4,714);
/// larger formations are refused ([`FailureError::TooLarge`]). Single
/// losses (`K = 1`) have no limit.
pub const MAX_PAIR_UAVS: usize = 2_000;

/// What losing UAVs does to the barrier.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FailureReport {
    /// The `K` asked for.
    pub k: usize,
    /// Whether the whole formation certifies (nothing else is meaningful
    /// when it does not).
    pub intact: bool,
    /// UAVs in the formation.
    pub uavs: usize,
    /// Failure sets decided (every UAV, then every pair of non-critical
    /// ones), by a certificate or by the graph argument of the module docs.
    pub tested: usize,
    /// UAVs whose loss alone breaks the barrier, in formation order.
    pub critical: Vec<String>,
    /// Pairs whose joint loss breaks it though neither alone does (`K = 2`).
    pub critical_pairs: Vec<[String; 2]>,
}

/// Why a failure analysis cannot run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FailureError {
    /// `K` outside `1..=MAX_FAILURES`.
    #[error("{0} simultaneous failures: only 1 or 2 are supported")]
    Unsupported(usize),
    /// The certificate could not be computed.
    #[error(transparent)]
    Certificate(#[from] CertificateError),
    /// Pairs asked for a formation above [`MAX_PAIR_UAVS`].
    #[error(
        "{0} UAVs: pairs of failures are decided for at most {MAX_PAIR_UAVS} UAVs (their number grows as n²); single failures have no limit"
    )]
    TooLarge(usize),
}

/// Tests the barrier of the disks at the formation's places (member `i`
/// with radius `radii.of(i)`: one for all, or one each, [`Radii`]) against
/// every loss of up to `k` UAVs (see the module docs); disks are decided as
/// [`crate::barrier::certificate::certify`] decides them.
///
/// Complexity: `n` (and for `k = 2`, up to `n²/2`) certificates of
/// `O(n log n)` each, in parallel.
///
/// # Errors
/// [`FailureError`] for `k` outside `1..=2`, pairs of a formation above
/// [`MAX_PAIR_UAVS`], or bad input, and unless there is one radius per
/// member when there is one each.
///
/// # Examples
/// ```
/// use cofre::{barrier::failures::failure_tolerance, geometry::Point, barrier::region::Region};
/// // Two overlapping disks that each cover the square: neither is critical
/// // alone, but losing both opens it.
/// let region = Region::new(10.0, 10.0);
/// let f = vec![("a".to_string(), Point::new(5.0, 5.0)), ("b".to_string(), Point::new(5.0, 5.1))];
/// let report = failure_tolerance(&region, &f, 8.0, 2).unwrap();
/// assert!(report.intact && report.critical.is_empty());
/// assert_eq!(report.critical_pairs, vec![["a".to_string(), "b".to_string()]]);
/// // A wall of a big disk and a small one: the big one alone is not enough.
/// let region = Region::new(100.0, 20.0);
/// let f = vec![("big".to_string(), Point::new(30.0, 10.0)), ("small".to_string(), Point::new(85.0, 10.0))];
/// let report = failure_tolerance(&region, &f, &[40.0, 20.0], 1).unwrap();
/// assert!(report.intact);
/// assert_eq!(report.critical, vec!["big".to_string(), "small".to_string()]);
/// ```
pub fn failure_tolerance<'a>(
    region: &Region,
    formation: &[(String, Point)],
    radii: impl Into<Radii<'a>>,
    k: usize,
) -> Result<FailureReport, FailureError> {
    let radii = &radii.into().to_vec(formation.len())[..];
    if !(1..=MAX_FAILURES).contains(&k) {
        return Err(FailureError::Unsupported(k));
    }
    if k == 2 && formation.len() > MAX_PAIR_UAVS {
        return Err(FailureError::TooLarge(formation.len()));
    }
    let all: Vec<Point> = formation.iter().map(|f| f.1).collect();
    let intact = is_certified(region, &all, radii)?;
    let mut report = FailureReport {
        k,
        intact,
        uavs: formation.len(),
        tested: 0,
        critical: Vec::new(),
        critical_pairs: Vec::new(),
    };
    if !intact {
        return Ok(report);
    }
    let without = |lost: &[usize]| -> Result<bool, CertificateError> {
        let (rest, rest_radii): (Vec<Point>, Vec<f64>) = all
            .iter()
            .zip(radii)
            .enumerate()
            .filter(|(i, _)| !lost.contains(i))
            .map(|(_, (p, r))| (*p, *r))
            .unzip();
        is_certified(region, &rest, &rest_radii)
    };
    let graph = overlap_graph(region, &all, radii)?;
    let vertices = graph.touches_boundary.len();
    let mut adjacency = vec![Vec::new(); vertices];
    for &(a, b) in &graph.edges {
        adjacency[a].push(b);
        adjacency[b].push(a);
    }
    // Whether losing centre `i` (with vertex `removed` already gone) can
    // change the certificate.
    let matters = |i: usize, cut: &[bool]| {
        graph.vertex[i].is_some_and(|v| graph.touches_boundary[v] || cut[v])
    };
    let cut = articulation_points(&adjacency, None);
    let singles: Vec<bool> = (0..all.len())
        .into_par_iter()
        .map(|i| {
            if matters(i, &cut) {
                without(&[i])
            } else {
                Ok(true)
            }
        })
        .collect::<Result<_, _>>()?;
    report.tested = all.len();
    report.critical = (0..all.len())
        .filter(|&i| !singles[i])
        .map(|i| formation[i].0.clone())
        .collect();
    if k == 2 {
        let survivors: Vec<usize> = (0..all.len()).filter(|&i| singles[i]).collect();
        let broken: Vec<Vec<(usize, usize)>> = survivors
            .par_iter()
            .enumerate()
            .map(|(a, &i)| {
                let cut = articulation_points(&adjacency, graph.vertex[i]);
                let mut pairs = Vec::new();
                for &j in &survivors[a + 1..] {
                    if matters(j, &cut) && !without(&[i, j])? {
                        pairs.push((i, j));
                    }
                }
                Ok(pairs)
            })
            .collect::<Result<_, CertificateError>>()?;
        let n = survivors.len();
        report.tested += n * n.saturating_sub(1) / 2;
        report.critical_pairs = broken
            .into_iter()
            .flatten()
            .map(|(i, j)| [formation[i].0.clone(), formation[j].0.clone()])
            .collect();
    }
    Ok(report)
}

/// [`failure_tolerance`] over every region of `field`: a UAV (or pair) is
/// critical when its loss opens any region; the formation is intact when
/// every region certifies.
///
/// # Errors
/// As [`failure_tolerance`].
pub fn field_tolerance<'a>(
    terrain: &crate::barrier::Terrain,
    formation: &[(String, Point)],
    radii: impl Into<Radii<'a>>,
    k: usize,
) -> Result<FailureReport, FailureError> {
    let radii = radii.into();
    let mut merged: Option<FailureReport> = None;
    for site in &terrain.sites {
        let report = failure_tolerance(&site.region, formation, radii, k)?;
        merged = Some(match merged {
            None => report,
            Some(mut m) => {
                m.intact &= report.intact;
                m.tested += report.tested;
                for c in report.critical {
                    if !m.critical.contains(&c) {
                        m.critical.push(c);
                    }
                }
                for p in report.critical_pairs {
                    if !m.critical_pairs.contains(&p) {
                        m.critical_pairs.push(p);
                    }
                }
                m
            }
        });
    }
    Ok(merged.unwrap_or(FailureReport {
        k,
        intact: true,
        uavs: formation.len(),
        tested: 0,
        critical: Vec::new(),
        critical_pairs: Vec::new(),
    }))
}

/// Articulation points of an undirected graph, with vertex `removed`
/// deleted first (iterative Hopcroft–Tarjan, `O(V + E)`).
fn articulation_points(adjacency: &[Vec<usize>], removed: Option<usize>) -> Vec<bool> {
    let n = adjacency.len();
    let mut order = vec![usize::MAX; n];
    let mut low = vec![0; n];
    let mut cut = vec![false; n];
    let mut clock = 0;
    for root in 0..n {
        if order[root] != usize::MAX || Some(root) == removed {
            continue;
        }
        order[root] = clock;
        low[root] = clock;
        clock += 1;
        let mut root_children = 0;
        // (vertex, parent, next neighbour index)
        let mut stack = vec![(root, usize::MAX, 0usize)];
        while let Some(&mut (v, parent, ref mut next)) = stack.last_mut() {
            if let Some(&w) = adjacency[v].get(*next) {
                *next += 1;
                if Some(w) == removed || w == parent {
                    continue;
                }
                if order[w] == usize::MAX {
                    order[w] = clock;
                    low[w] = clock;
                    clock += 1;
                    if v == root {
                        root_children += 1;
                    }
                    stack.push((w, v, 0));
                } else {
                    low[v] = low[v].min(order[w]);
                }
            } else {
                stack.pop();
                if parent != usize::MAX {
                    low[parent] = low[parent].min(low[v]);
                    if parent != root && low[v] >= order[parent] {
                        cut[parent] = true;
                    }
                }
            }
        }
        cut[root] = root_children > 1;
    }
    cut
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::barrier::potential_positions::potential_positions;

    fn paper_formation(r: f64) -> (Region, Vec<(String, Point)>) {
        let region = Region::new(1000.0, 1000.0);
        let terrain = crate::barrier::Terrain::single(
            region.clone(),
            crate::barrier::layout::LayoutKind::Diagonals,
        )
        .unwrap();
        let f = potential_positions(&terrain, r, 3.0)
            .iter()
            .enumerate()
            .map(|(i, p)| (format!("u{}", i + 1), p.point))
            .collect();
        (region, f)
    }

    #[test]
    fn the_paper_formation_loses_only_its_corner_uavs() {
        let r = 180.0;
        let (region, f) = paper_formation(r);
        let report = failure_tolerance(&region, &f, r * (1.0 + 1e-9), 1).unwrap();
        assert!(report.intact);
        // The first position of each line sits r from its S corner.
        let corners: Vec<String> = f
            .iter()
            .filter(|(_, p)| {
                [Point::new(0.0, 1000.0), Point::new(0.0, 0.0)]
                    .iter()
                    .any(|s| (s.distance(*p) - r).abs() < 1e-6)
            })
            .map(|(id, _)| id.clone())
            .collect();
        assert_eq!(corners.len(), 2);
        assert_eq!(report.critical, corners);
    }

    #[test]
    fn pairs_of_neighbours_are_critical_together() {
        let r = 180.0;
        let (region, f) = paper_formation(r);
        let report = failure_tolerance(&region, &f, r * (1.0 + 1e-9), 2).unwrap();
        assert!(!report.critical_pairs.is_empty());
        assert_eq!(report.tested, f.len() + (f.len() - 2) * (f.len() - 3) / 2);
    }

    #[test]
    fn articulation_points_of_small_graphs() {
        // A path 0–1–2–3 and a triangle 4–5–6 hanging off 3.
        let edges = [(0, 1), (1, 2), (2, 3), (3, 4), (4, 5), (5, 6), (6, 4)];
        let mut adjacency = vec![Vec::new(); 7];
        for (a, b) in edges {
            adjacency[a].push(b);
            adjacency[b].push(a);
        }
        let cut = articulation_points(&adjacency, None);
        assert_eq!(cut, vec![false, true, true, true, true, false, false]);
        // Without 2, the rest splits into {0, 1} and {3, …}: 1 is no longer
        // a cut vertex, 3 and 4 still are.
        let cut = articulation_points(&adjacency, Some(2));
        assert_eq!(cut, vec![false, false, false, false, true, false, false]);
    }

    /// The pruning agrees with certifying every failure set.
    #[test]
    fn pruning_agrees_with_brute_force() {
        let mut state = 17;
        let region = Region::new(100.0, 100.0);
        let mut compared = 0;
        for _ in 0..100 {
            let n = 8 + (crate::test_rng::splitmix(&mut state) * 10.0) as usize;
            let r = 24.0 + 14.0 * crate::test_rng::splitmix(&mut state);
            let f: Vec<(String, Point)> = (0..n)
                .map(|i| {
                    let x = crate::test_rng::splitmix(&mut state) * 120.0 - 10.0;
                    let y = crate::test_rng::splitmix(&mut state) * 120.0 - 10.0;
                    (format!("u{i}"), Point::new(x, y))
                })
                .collect();
            let report = failure_tolerance(&region, &f, r, 2).unwrap();
            if !report.intact {
                continue;
            }
            compared += 1;
            let pts: Vec<Point> = f.iter().map(|p| p.1).collect();
            let without = |lost: &[usize]| {
                let rest: Vec<Point> = (0..n)
                    .filter(|i| !lost.contains(i))
                    .map(|i| pts[i])
                    .collect();
                crate::barrier::certificate::is_certified(&region, &rest, r).unwrap()
            };
            let alone: Vec<bool> = (0..n).map(|i| without(&[i])).collect();
            let critical: Vec<String> = (0..n)
                .filter(|&i| !alone[i])
                .map(|i| f[i].0.clone())
                .collect();
            assert_eq!(report.critical, critical);
            let mut pairs = Vec::new();
            for i in 0..n {
                for j in i + 1..n {
                    if alone[i] && alone[j] && !without(&[i, j]) {
                        pairs.push([f[i].0.clone(), f[j].0.clone()]);
                    }
                }
            }
            assert_eq!(report.critical_pairs, pairs);
        }
        assert!(compared >= 10, "only {compared} intact formations");
    }

    #[test]
    fn three_failures_are_refused() {
        let (region, f) = paper_formation(180.0);
        assert_eq!(
            failure_tolerance(&region, &f, 180.0, 3),
            Err(FailureError::Unsupported(3))
        );
    }

    #[test]
    fn pairs_of_a_large_formation_are_refused_and_singles_are_not() {
        let (region, _) = paper_formation(180.0);
        let f: Vec<(String, Point)> = (0..=MAX_PAIR_UAVS)
            .map(|i| (format!("u{i}"), Point::new(i as f64 * 500.0, 0.0)))
            .collect();
        assert_eq!(
            failure_tolerance(&region, &f, 180.0, 2),
            Err(FailureError::TooLarge(MAX_PAIR_UAVS + 1))
        );
        assert!(failure_tolerance(&region, &f, 180.0, 1).is_ok());
        assert!(failure_tolerance(&region, &f[..40], 180.0, 2).is_ok());
    }
}
