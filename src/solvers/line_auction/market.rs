//! The market: UAVs, objects, prices and the bids of one ε-phase.

use super::*;

pub(super) struct Market<'a> {
    /// The UAVs' starts, in the market's order of UAVs (see [`uav_order`]).
    pub(super) starts: Vec<Point>,
    /// Per UAV of the market, its index in the instance.
    pub(super) original: Vec<u32>,
    /// The UAVs in the instance's order, as the market numbers them: the
    /// order in which each phase lets them bid first.
    pub(super) first_bids: Vec<usize>,
    pub(super) points: Vec<Point>,
    pub(super) lines: Vec<Line>,
    /// Where the lines are, to skip those far from a UAV (many regions).
    pub(super) index: LineIndex,
    /// (line, leaf) of each position, one or more (where edges meet):
    /// those of position `p` are `places[place_start[p]..place_start[p +
    /// 1]]` (one array, read in position order, rather than a list apart
    /// per position: a bid's raise reads them).
    pub(super) place_start: Vec<u32>,
    pub(super) places: Vec<(u32, u32)>,
    pub(super) price: Vec<f64>,
    pub(super) owner: Vec<usize>,
    pub(super) held: Vec<usize>,
    /// Idle objects by (price, index): each once, at its price.
    pub(super) idle: BTreeSet<(Total, u32)>,
    pub(super) bids: usize,
    /// Per UAV (by its index in the instance) and line, the index range
    /// `[lo, hi)` of the positions it may take (all, without a
    /// restriction).
    pub(super) within: Option<&'a [Vec<(u32, u32)>]>,
}

impl Market<'_> {
    pub(super) fn n(&self) -> usize {
        self.points.len()
    }

    pub(super) fn set_price(&mut self, object: usize, p: f64) {
        // Prices start at 0 and only rise ([`may_beat`] relies on it).
        debug_assert!(p >= self.price[object]);
        let old = std::mem::replace(&mut self.price[object], p);
        if object < self.n() {
            let (from, to) = (self.place_start[object], self.place_start[object + 1]);
            for &(line, leaf) in &self.places[from as usize..to as usize] {
                let (line, leaf) = (line as usize, leaf as usize);
                let l = &mut self.lines[line];
                let least = l.nodes[1].min[0];
                l.set(leaf, p);
                if l.nodes[1].min[0] != least {
                    self.index.set(line, l.nodes[1].min[0]);
                }
            }
        } else {
            let removed = self.idle.remove(&(Total(old), object as u32));
            debug_assert!(removed, "idle object {object} at its price");
            self.idle.insert((Total(p), object as u32));
        }
    }

    /// The `K` cheapest idle objects by (price, index), fewer if fewer
    /// exist.
    pub(super) fn cheapest_idle<const K: usize>(&self) -> Vec<(f64, u32)> {
        self.idle
            .iter()
            .take(K)
            .map(|&(Total(p), o)| (p, o))
            .collect()
    }

    /// The `K` cheapest objects (cost + price) for UAV `i`, cheapest first,
    /// exactly: a depth-first walk over every line's tree that skips each
    /// node that cannot beat the `K`-th cheapest found. `idle` holds the
    /// cheapest idle objects by price (any idle object left out costs at
    /// least the last of them); `stack` is scratch. Missing entries are
    /// `(FREE, limit)`: only objects of value below `limit` are sought.
    ///
    /// Among equal values the one met first in the walk comes first. The
    /// walk's order (the lines by their root bounds, the child of lower
    /// bound first) does not depend on `K`, only which nodes are skipped,
    /// so the first entry and the second value are the same for every `K`
    /// (and every `limit` above the second value).
    pub(super) fn best<const K: usize>(
        &self,
        i: usize,
        idle: &[(f64, u32)],
        stack: &mut Vec<(f64, u32, u32)>,
        limit: f64,
    ) -> [(usize, f64); K] {
        self.best_in(&self.index, i, idle, stack, limit)
    }

    /// [`Market::best`], with the lines looked up in `index`.
    pub(super) fn best_in<const K: usize>(
        &self,
        index: &LineIndex,
        i: usize,
        idle: &[(f64, u32)],
        stack: &mut Vec<(f64, u32, u32)>,
        limit: f64,
    ) -> [(usize, f64); K] {
        let u = self.starts[i];
        let mut top: [(usize, f64); K] = [(FREE, limit); K];
        let offer = |top: &mut [(usize, f64); K], object: usize, value: f64| {
            // (A merged position may be met again on its other line.)
            if value >= top[K - 1].1 || top.iter().any(|t| t.0 == object) {
                return;
            }
            // After every entry of at most this value: the first met wins.
            let mut at = K - 1;
            while at > 0 && value < top[at - 1].1 {
                top[at] = top[at - 1];
                at -= 1;
            }
            top[at] = (object, value);
        };
        for &(p, o) in idle {
            offer(&mut top, o as usize, p);
        }
        stack.clear();
        // The UAV's (arc, height) in a line's frame; the height less the
        // line's width (0 on a layout edge: the height itself), a lower
        // bound on its height above any of the line's positions.
        let frame = |line: &Line| {
            let (ox, oy) = (u.x - line.start.x, u.y - line.start.y);
            (
                ox * line.dir.0 + oy * line.dir.1,
                ((ox * line.dir.1 - oy * line.dir.0).abs() - line.width).max(0.0),
            )
        };
        let range = |l: usize| match self.within {
            Some(w) => {
                let w = &w[self.original[i] as usize];
                (w[l].0 as usize, w[l].1 as usize)
            }
            None => (0, self.lines[l].arcs.len()),
        };
        // Depth first, the line and the child of lower estimate first,
        // pruned by lower bounds against the K-th cheapest found so far.
        // (Lines that hold no value below the K-th found so far, after the
        // idle objects, cannot change the answer: the index skips them.)
        index.near(u, top[K - 1].1, |l| {
            let line = &self.lines[l];
            let (s, h) = frame(line);
            let (lo, hi) = range(l);
            if lo < hi {
                stack.push((line.bound(1, s, h).0, l as u32, 1));
            }
        });
        // By estimate, the lowest last; equal ones the highest line last.
        stack.sort_unstable_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
        for root in stack.iter_mut() {
            let line = &self.lines[root.1 as usize];
            let (s, h) = frame(line);
            root.0 = line.bound(1, s, h).1;
        }
        while let Some((key, line, node)) = stack.pop() {
            if key >= top[K - 1].1 {
                continue;
            }
            let l = &self.lines[line as usize];
            let node = node as usize;
            let (lo, hi) = range(line as usize);
            let (a, b) = l.span(node);
            if b < lo || a >= hi {
                continue;
            }
            if node >= l.size {
                let range = l.bucket_range(node - l.size);
                let range = range.start.max(lo)..range.end.min(hi);
                // Which positions may be below the limit, without a square
                // root (no branch), then the exact values of those, offered
                // in order.
                let (xs, ys) = (&l.xs[range.clone()], &l.ys[range.clone()]);
                let prices = &l.prices[range.clone()];
                let mut may = may_beat(u, xs, ys, prices, top[K - 1].1);
                while may != 0 {
                    let j = may.trailing_zeros() as usize;
                    may &= may - 1;
                    let value = cost(u, Point::new(xs[j], ys[j])) + prices[j];
                    if value < top[K - 1].1 {
                        offer(&mut top, l.position[range.start + j], value);
                    }
                }
            } else {
                let (s, h) = frame(l);
                let (b0, b1) = (l.bound(2 * node, s, h), l.bound(2 * node + 1, s, h));
                let (near, far) = if b0.0 <= b1.0 {
                    ((b0.1, 2 * node), (b1.1, 2 * node + 1))
                } else {
                    ((b1.1, 2 * node + 1), (b0.1, 2 * node))
                };
                for (b, child) in [far, near] {
                    if b < top[K - 1].1 {
                        stack.push((b, line, child as u32));
                    }
                }
            }
        }
        top
    }

    /// The current value (cost + price) of `object` for UAV `i`, computed
    /// as the walk of [`Market::best`] computes it.
    pub(super) fn value(&self, i: usize, object: usize) -> f64 {
        if object < self.n() {
            cost(self.starts[i], self.points[object]) + self.price[object]
        } else {
            self.price[object]
        }
    }

    /// UAV `i`'s cheapest object with its value and the second cheapest
    /// value, as [`Market::best`] finds them: from the UAV's [`Recall`] when
    /// that proves the answer, else by a walk that refills it, of the
    /// [`RECALL`] cheapest while the recall pays ([`Recall::on`]), else of
    /// the two cheapest.
    pub(super) fn bid_for(
        &mut self,
        i: usize,
        recall: &mut Recall,
        stack: &mut Vec<(f64, u32, u32)>,
    ) -> (usize, f64, f64) {
        let values = recall.values(i, |o| self.value(i, o));
        let answer = if recall.on || self.original[i].is_multiple_of(SAMPLE as u32) {
            recall.tries += 1;
            match recall.answer(i, &values) {
                Some(answer) => {
                    recall.hits += 1;
                    answer
                }
                None => self.walk::<RECALL>(i, recall, stack, &values),
            }
        } else {
            self.walk::<2>(i, recall, stack, &values)
        };
        if recall.check {
            // The answer of a plain walk over everything, as before recalls
            // and the line index; at one bid in eight, the idle objects as
            // a scan of every price finds them.
            let idle = self.cheapest_idle::<2>();
            if self.bids.is_multiple_of(8) {
                let mut scan: Vec<(f64, u32)> = Vec::with_capacity(3);
                for o in self.n()..self.price.len() {
                    let entry = (self.price[o], o as u32);
                    let at = scan.iter().position(|&(p, _)| entry.0 < p);
                    scan.insert(at.unwrap_or(scan.len()), entry);
                    scan.truncate(2);
                }
                assert_eq!(idle, scan, "idle objects");
            }
            let every = LineIndex::every(self.lines.len());
            let [(best, w1), (second, w2)] =
                self.best_in::<2>(&every, i, &idle, stack, f64::INFINITY);
            let w2 = if second == FREE { w1 } else { w2 };
            assert_eq!(answer, (best, w1, w2), "UAV {}", self.original[i]);
        }
        answer
    }

    /// A walk for the `K` cheapest objects of UAV `i`, that stores them in its
    /// recall; `values` are the recalled objects' values today, cheapest
    /// first. Returns as [`Market::bid_for`].
    ///
    /// The walk seeks only values below the `K`-th recalled one, `limit`:
    /// real objects of at most `limit` exist, `K` of them. Found two or more,
    /// they are the walk's answer. Found one, the second value is `limit`
    /// (the recalled objects other than it are all of value `limit`). Found
    /// none, the cheapest value ties, and the walk is made again without the
    /// limit, since only the walk's order tells which comes first.
    pub(super) fn walk<const K: usize>(
        &mut self,
        i: usize,
        recall: &mut Recall,
        stack: &mut Vec<(f64, u32, u32)>,
        values: &[(f64, usize); RECALL],
    ) -> (usize, f64, f64) {
        let idle = self.cheapest_idle::<K>();
        let mut limit = values[K - 1].0;
        let mut top = self.best::<K>(i, &idle, stack, limit);
        if top[0].0 == FREE && limit.is_finite() {
            recall.redone += 1;
            limit = f64::INFINITY;
            top = self.best::<K>(i, &idle, stack, limit);
        }
        // Every object left out of `top` is of value at least its last
        // entry's (`limit` where it is not full), and every idle object
        // left out of `idle` of at least its last price.
        let mut floor = top[K - 1].1;
        if idle.len() == K {
            floor = floor.min(idle[K - 1].0);
        }
        recall.store(i, &top, floor);
        let (best, w1) = top[0];
        let w2 = match top[1] {
            (FREE, _) if limit.is_finite() => {
                recall.at_limit += 1;
                limit
            }
            (FREE, _) => w1, // the only object
            (_, w2) => w2,
        };
        (best, w1, w2)
    }

    /// Bids until every UAV holds an object (Gauss–Seidel, one bid at a
    /// time, last evicted first; Jacobi rounds in parallel were tried and
    /// need several times the bids here).
    pub(super) fn phase(&mut self, epsilon: f64, recall: &mut Recall) {
        self.owner.iter_mut().for_each(|o| *o = FREE);
        self.held.iter_mut().for_each(|h| *h = FREE);
        let mut free: Vec<usize> = self.first_bids.iter().rev().copied().collect();
        let mut stack = Vec::new();
        while let Some(i) = free.pop() {
            if self.held[i] != FREE {
                continue;
            }
            self.bids += 1;
            let (best, w1, w2) = self.bid_for(i, recall, &mut stack);
            let raise = (w2 - w1).max(0.0) + epsilon;
            self.set_price(best, self.price[best] + raise);
            let evicted = std::mem::replace(&mut self.owner[best], i);
            self.held[i] = best;
            if evicted != FREE {
                self.held[evicted] = FREE;
                free.push(evicted);
            }
        }
    }
}
