//! Transit layers: lifting the moves that delays cannot make safe out of
//! the formation plane.
//!
//! A UAV on layer `k ≥ 1` climbs vertically over its start to `k ×
//! spacing` above the plane, flies its straight leg there and descends over
//! its position (see [`crate::flight::motion`]). With a spacing at least
//! the safety distance, a leg on a layer is safe from every UAV in the
//! plane — the idle ones and those hovering on their positions included,
//! which no delay can get out of the way — and from every leg on another
//! layer.
//!
//! # Which layer
//! Two legs on the *same* layer climb for the same time, so their relative
//! motion during the legs is the planar one: they conflict on a layer iff
//! their planar flights conflict. The layers are therefore a colouring of
//! the conflict graph of the lifted moves (vertices: the moves to lift;
//! edges: pairs whose planar flights come closer than the safety distance),
//! by DSatur (Brélaz: colour next the vertex with the most distinct colours
//! among its neighbours, ties by degree, then index), fewest layers first.
//! The largest clique found greedily in the same graph is a lower bound on
//! the layers any colouring needs, and is reported with the count. What the
//! layers do not settle — a climb past a leg flying over a start, a descent
//! as another passes over a position — is left to the departure delays
//! that run after ([`crate::flight::schedule`]), in 3-D.

use crate::flight::motion::{Trajectory, closest_approach};
use crate::flight::separation::near_pairs;

/// How layers are laid out.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LayerParams {
    /// Height between layers (and from the plane to the first), metres.
    pub spacing: f64,
    /// Climb and descent speed, m/s.
    pub vertical_speed: f64,
    /// The most layers to use.
    pub max_layers: usize,
    /// The safety distance, metres.
    pub safety: f64,
}

/// The layers chosen.
#[derive(Clone, Debug, PartialEq)]
pub struct Layering {
    /// Per mover, its layer (0: stays in the plane).
    pub layer: Vec<usize>,
    /// How many layers are used.
    pub used: usize,
    /// The largest clique of conflicting lifted moves found: no colouring
    /// of their conflict graph uses fewer layers.
    pub lower_bound: usize,
    /// Lifted moves that found no free layer within `max_layers` (left in
    /// the plane).
    pub unplaced: Vec<usize>,
}

impl LayerParams {
    /// `mover` on layer `k` (0: unchanged): the same departure, arriving
    /// later by the climb and the descent.
    ///
    /// # Examples
    /// ```
    /// use cofre::geometry::Point;
    /// use cofre::flight::{motion::Trajectory, layers::LayerParams};
    /// let p = LayerParams { spacing: 3.0, vertical_speed: 2.0, max_layers: 4, safety: 3.0 };
    /// let m = Trajectory::planar(Point::new(0.0, 0.0), Point::new(100.0, 0.0), 0.0, 10.0);
    /// let up = p.lifted(m, 2);
    /// assert_eq!((up.layer, up.climb, up.arrive), (6.0, 3.0, 16.0));
    /// ```
    pub fn lifted(&self, mover: Trajectory, k: usize) -> Trajectory {
        if k == 0 {
            return mover;
        }
        let layer = k as f64 * self.spacing;
        let climb = layer / self.vertical_speed;
        Trajectory {
            layer,
            climb,
            arrive: mover.arrive + 2.0 * climb,
            ..mover
        }
    }
}

/// Chooses layers for the movers in `lift` (indices into `movers`; the
/// others stay in the plane), as the module docs say.
///
/// Complexity: the broad phase of [`near_pairs`] over the lifted moves,
/// one exact closest approach per near pair, then DSatur in `O(V² + E)`.
///
/// # Examples
/// ```
/// use cofre::geometry::Point;
/// use cofre::flight::{motion::Trajectory, layers::{assign_layers, LayerParams}};
/// let p = LayerParams { spacing: 3.0, vertical_speed: 2.0, max_layers: 4, safety: 3.0 };
/// // Three flights through one point at one instant: a triangle, three layers.
/// let through = |a: f64| {
///     let (c, s) = (a.cos() * 50.0, a.sin() * 50.0);
///     Trajectory::planar(Point::new(50.0 - c, 50.0 - s), Point::new(50.0 + c, 50.0 + s), 0.0, 10.0)
/// };
/// let movers = [through(0.0), through(1.0), through(2.0)];
/// let l = assign_layers(&movers, &[0, 1, 2], &p);
/// assert_eq!((l.used, l.lower_bound), (3, 3));
/// ```
pub fn assign_layers(movers: &[Trajectory], lift: &[usize], params: &LayerParams) -> Layering {
    let subset: Vec<Trajectory> = lift.iter().map(|&k| movers[k]).collect();
    let near = near_pairs(&subset, params.safety, false);
    // The conflict graph of the lifted moves, on their planar flights.
    let mut adjacent: Vec<Vec<usize>> = vec![Vec::new(); lift.len()];
    for (i, list) in near.iter().enumerate() {
        for &j in list {
            let j = j as usize;
            if j > i && closest_approach(&subset[i], &subset[j]).distance < params.safety {
                adjacent[i].push(j);
                adjacent[j].push(i);
            }
        }
    }
    // DSatur.
    let m = lift.len();
    let mut colour = vec![0usize; m];
    let mut seen: Vec<std::collections::HashSet<usize>> = vec![Default::default(); m];
    let mut unplaced = Vec::new();
    let mut done = vec![false; m];
    for _ in 0..m {
        let v = (0..m)
            .filter(|&v| !done[v])
            .max_by(|&a, &b| {
                (seen[a].len(), adjacent[a].len(), std::cmp::Reverse(a)).cmp(&(
                    seen[b].len(),
                    adjacent[b].len(),
                    std::cmp::Reverse(b),
                ))
            })
            .expect("an uncoloured vertex");
        done[v] = true;
        match (1..=params.max_layers).find(|c| !seen[v].contains(c)) {
            Some(c) => {
                colour[v] = c;
                for &u in &adjacent[v] {
                    seen[u].insert(c);
                }
            }
            None => unplaced.push(lift[v]),
        }
    }
    let mut layer = vec![0usize; movers.len()];
    for (i, &k) in lift.iter().enumerate() {
        layer[k] = colour[i];
    }
    let used = colour.iter().copied().max().unwrap_or(0);
    Layering {
        layer,
        used,
        lower_bound: largest_clique(&adjacent).max(usize::from(m > 0)),
        unplaced,
    }
}

/// The largest clique a greedy search finds: from each vertex, add
/// neighbours by descending degree while they meet every member.
fn largest_clique(adjacent: &[Vec<usize>]) -> usize {
    let sets: Vec<std::collections::HashSet<usize>> = adjacent
        .iter()
        .map(|l| l.iter().copied().collect())
        .collect();
    let mut best = 0;
    for v in 0..adjacent.len() {
        if adjacent[v].len() < best {
            continue;
        }
        let mut candidates = adjacent[v].clone();
        candidates.sort_by_key(|&u| std::cmp::Reverse(adjacent[u].len()));
        let mut clique = vec![v];
        for u in candidates {
            if clique.iter().all(|&w| sets[u].contains(&w)) {
                clique.push(u);
            }
        }
        best = best.max(clique.len());
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Point;

    fn params(max_layers: usize) -> LayerParams {
        LayerParams {
            spacing: 3.0,
            vertical_speed: 2.0,
            max_layers,
            safety: 3.0,
        }
    }

    #[test]
    fn a_star_of_crossings_takes_as_many_layers_as_flights() {
        let star: Vec<Trajectory> = (0..5)
            .map(|k| {
                let a = k as f64 * std::f64::consts::PI / 5.0;
                let (c, s) = (a.cos() * 80.0, a.sin() * 80.0);
                Trajectory::planar(
                    Point::new(100.0 - c, 100.0 - s),
                    Point::new(100.0 + c, 100.0 + s),
                    0.0,
                    16.0,
                )
            })
            .collect();
        let l = assign_layers(&star, &[0, 1, 2, 3, 4], &params(8));
        assert_eq!((l.used, l.lower_bound), (5, 5));
        let mut layers = l.layer.clone();
        layers.sort_unstable();
        assert_eq!(layers, [1, 2, 3, 4, 5]);
        // With three layers allowed, two flights find none.
        let l = assign_layers(&star, &[0, 1, 2, 3, 4], &params(3));
        assert_eq!(l.unplaced.len(), 2);
    }

    #[test]
    fn lifted_legs_clear_the_plane_and_each_other() {
        // Two parallel flights 4 m apart, each passing 2 m from a UAV that
        // hovers between them: no delay helps, one layer does.
        let a = Trajectory::planar(Point::new(0.0, 0.0), Point::new(100.0, 0.0), 0.0, 10.0);
        let b = Trajectory::planar(Point::new(0.0, 4.0), Point::new(100.0, 4.0), 0.0, 10.0);
        let hover = Trajectory::stationary(Point::new(50.0, 2.0));
        let s = crate::flight::schedule::delay_departures(&[a, b], &[hover.from], 3.0, 10.0);
        assert_eq!(s.unresolved, [0, 1]);
        let p = params(4);
        let l = assign_layers(&[a, b], &[0, 1], &p);
        assert_eq!(
            (l.used, l.lower_bound, l.layer.as_slice()),
            (1, 1, &[1, 1][..])
        );
        let (la, lb) = (p.lifted(a, l.layer[0]), p.lifted(b, l.layer[1]));
        for (x, y) in [(&la, &hover), (&lb, &hover), (&la, &lb)] {
            assert!(closest_approach(x, y).distance >= 3.0 - 1e-9);
        }
        // A third flight crossing both at their height: another layer, and
        // its climb past the first layer left to the delays.
        let c = Trajectory::planar(Point::new(50.0, -50.0), Point::new(50.0, 60.0), 0.0, 11.0);
        let l = assign_layers(&[a, b, c], &[0, 1, 2], &p);
        assert_eq!(l.used, 2);
        let lifted: Vec<Trajectory> = (0..3).map(|k| p.lifted([a, b, c][k], l.layer[k])).collect();
        let s = crate::flight::schedule::delay_departures(&lifted, &[hover.from], 3.0, 10.0);
        assert!(s.unresolved.is_empty(), "{s:?}");
    }
}
