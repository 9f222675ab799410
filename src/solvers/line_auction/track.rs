//! One layout edge's positions in arc order, the input of a line.

use super::*;

/// One layout edge's positions in arc order: where they are along the edge
/// (`arcs`, from `start` in direction `dir`), which positions they are, and
/// their coordinates. A position where edges meet is on each of them.
#[derive(Clone, Debug)]
pub(crate) struct Track {
    pub(crate) start: Point,
    pub(crate) dir: (f64, f64),
    pub(crate) arcs: Vec<f64>,
    pub(crate) position: Vec<usize>,
    pub(crate) points: Vec<Point>,
}

impl Track {
    /// A point's (arc, height) in this track's frame.
    pub(crate) fn frame(&self, u: Point) -> (f64, f64) {
        let (ox, oy) = (u.x - self.start.x, u.y - self.start.y);
        (
            ox * self.dir.0 + oy * self.dir.1,
            (ox * self.dir.1 - oy * self.dir.0).abs(),
        )
    }
}

/// The tracks of every layout edge holding positions, and for each position
/// its (track, index) places (one, or several where edges meet).
pub(crate) fn tracks(instance: &Instance<'_>) -> (Vec<Track>, Vec<Vec<(usize, usize)>>) {
    let n = instance.positions.len();
    let mut leaves = vec![Vec::new(); n];
    let all_points: Vec<Point> = instance.positions.iter().map(|p| p.point).collect();
    // One track per layout edge of every region (on the paper's layout, L1
    // and L2), holding the positions generated on it.
    let mut on_edge: std::collections::HashMap<(usize, usize), Vec<usize>> =
        std::collections::HashMap::new();
    for (i, p) in instance.positions.iter().enumerate() {
        for o in &p.origins {
            let list = on_edge.entry((o.region, o.edge)).or_default();
            if list.last() != Some(&i) {
                list.push(i);
            }
        }
    }
    let mut tracks: Vec<Track> = Vec::new();
    for (region, site) in instance.terrain.sites.iter().enumerate() {
        for (edge, e) in site.layout.edges.iter().enumerate() {
            let Some(members) = on_edge.get(&(region, edge)) else {
                continue;
            };
            let length = e.length();
            let (s, t) = (e.from, e.to);
            let dir = if length > 0.0 {
                ((t.x - s.x) / length, (t.y - s.y) / length)
            } else {
                (1.0, 0.0)
            };
            let mut entries: Vec<(f64, usize)> = members
                .iter()
                .map(|&i| {
                    let p = all_points[i];
                    let (ox, oy) = (p.x - s.x, p.y - s.y);
                    (ox * dir.0 + oy * dir.1, i)
                })
                .collect();
            entries.sort_by(|a, b| a.0.total_cmp(&b.0));
            let track = Track {
                start: s,
                dir,
                arcs: entries.iter().map(|e| e.0).collect(),
                position: entries.iter().map(|e| e.1).collect(),
                points: entries.iter().map(|e| all_points[e.1]).collect(),
            };
            let l = tracks.len();
            for (leaf, &p) in track.position.iter().enumerate() {
                leaves[p].push((l, leaf));
            }
            tracks.push(track);
        }
    }
    (tracks, leaves)
}
