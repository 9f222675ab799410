//! Recall: each UAV's cheapest objects kept from its last walk, for
//! answers without a walk.

use super::*;

/// Objects a UAV's walk keeps in its [`Recall`].
pub(super) const RECALL: usize = 16;
/// One UAV in this many tries its recall in every phase, to tell whether
/// the recall pays.
pub(super) const SAMPLE: usize = 8;

/// Per UAV, the (at most [`RECALL`]) cheapest objects its last walk found
/// and a floor below which no other object's value was then.
///
/// Prices only rise, so that floor stays below every other object's value
/// for good. When the two cheapest of the recalled objects, at today's
/// prices, are both below the floor and differ, they are the two cheapest of
/// all, and the cheapest is the one the walk would return: no object ties
/// with it. Otherwise the UAV walks again, seeking only values below its
/// recalled ones ([`Market::walk`]).
///
/// A walk for [`RECALL`] objects costs more than one for two, and pays only
/// once prices settle (in the last phases, most bids are answered from the
/// recall; in the first, almost none): walks keep [`RECALL`] objects in a
/// phase after one in which at least a sixth of the tries (all bids, or
/// those of the sampled UAVs) were answered.
pub(super) struct Recall {
    pub(super) objects: Vec<[u32; RECALL]>,
    pub(super) floor: Vec<f64>,
    /// Tries and answers in this phase.
    pub(super) tries: usize,
    pub(super) hits: usize,
    /// Whether walks keep [`RECALL`] objects in this phase.
    pub(super) on: bool,
    /// Checks every answer against a plain walk (for tests).
    pub(super) check: bool,
    /// Over the auction: bids answered by the recall (summed at each
    /// phase's close), walks made again without the limit, and walks whose
    /// second value was the limit.
    pub(super) answered: usize,
    pub(super) redone: usize,
    pub(super) at_limit: usize,
}

impl Recall {
    pub(super) fn new(k: usize, check: bool) -> Recall {
        Recall {
            objects: vec![[u32::MAX; RECALL]; k],
            floor: vec![f64::NEG_INFINITY; k],
            tries: 0,
            hits: 0,
            on: false,
            check,
            answered: 0,
            redone: 0,
            at_limit: 0,
        }
    }

    /// The values today (`value`) of UAV `i`'s recalled objects, with the
    /// objects, cheapest first (a stable sort: the walk's order among equal
    /// values); `(∞, FREE)` past the last.
    pub(super) fn values(&self, i: usize, value: impl Fn(usize) -> f64) -> [(f64, usize); RECALL] {
        let mut values = [(f64::INFINITY, FREE); RECALL];
        for (v, &o) in values.iter_mut().zip(&self.objects[i]) {
            if o == u32::MAX {
                break;
            }
            *v = (value(o as usize), o as usize);
        }
        values.sort_by(|a, b| a.0.total_cmp(&b.0));
        values
    }

    /// The cheapest object, its value and the second cheapest value for UAV
    /// `i`, if its recalled objects' `values` today prove them.
    pub(super) fn answer(
        &self,
        i: usize,
        values: &[(f64, usize); RECALL],
    ) -> Option<(usize, f64, f64)> {
        let [(w1, best), (w2, _), ..] = *values;
        (w1 < w2 && w2 < self.floor[i]).then_some((best, w1, w2))
    }

    /// Decides whether walks keep [`RECALL`] objects in the next phase and
    /// starts its count.
    pub(super) fn close_phase(&mut self) {
        self.on = self.hits * 6 >= self.tries;
        self.answered += self.hits;
        (self.tries, self.hits) = (0, 0);
    }

    /// Keeps the objects of a walk's `top` (as many as fit) and its floor.
    pub(super) fn store<const K: usize>(&mut self, i: usize, top: &[(usize, f64); K], floor: f64) {
        let slots = &mut self.objects[i];
        slots.fill(u32::MAX);
        for (slot, &(o, _)) in slots.iter_mut().zip(top) {
            if o != FREE {
                *slot = o as u32;
            }
        }
        self.floor[i] = floor;
    }
}
