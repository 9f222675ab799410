//! A disjoint-set forest (union-find) with path halving: the one the
//! certificate, the Steiner tree's contraction and the bottleneck's
//! "next unvisited" lists share.

/// An index type the forest stores (`u32` halves the memory of long
/// lists).
pub(crate) trait Slot: Copy {
    fn of(i: usize) -> Self;
    fn get(self) -> usize;
}

impl Slot for usize {
    fn of(i: usize) -> Self {
        i
    }
    fn get(self) -> usize {
        self
    }
}

impl Slot for u32 {
    fn of(i: usize) -> Self {
        i as u32
    }
    fn get(self) -> usize {
        self as usize
    }
}

/// Sets over `0..n`, each named by its root.
#[derive(Clone, Debug)]
pub(crate) struct UnionFind<T: Slot = usize> {
    parent: Vec<T>,
}

impl<T: Slot> UnionFind<T> {
    /// `n` singletons.
    pub fn new(n: usize) -> Self {
        UnionFind {
            parent: (0..n).map(T::of).collect(),
        }
    }

    /// Every element its own set again.
    pub fn reset(&mut self) {
        for (i, p) in self.parent.iter_mut().enumerate() {
            *p = T::of(i);
        }
    }

    /// The root of `i`'s set (halving the path on the way).
    pub fn find(&mut self, mut i: usize) -> usize {
        while self.parent[i].get() != i {
            let up = self.parent[self.parent[i].get()];
            self.parent[i] = up;
            i = up.get();
        }
        i
    }

    /// Joins the sets of `a` and `b`; the smaller root names the union.
    pub fn union(&mut self, a: usize, b: usize) {
        let (a, b) = (self.find(a), self.find(b));
        if a != b {
            self.parent[a.max(b)] = T::of(a.min(b));
        }
    }

    /// Hangs root `root` under `to` (whatever `to`'s root): the
    /// "next unvisited" use, where `to` is always the next element.
    pub fn link(&mut self, root: usize, to: usize) {
        self.parent[root] = T::of(to);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unions_name_the_smaller_root_and_links_skip() {
        let mut u: UnionFind = UnionFind::new(6);
        u.union(4, 2);
        u.union(2, 5);
        assert_eq!((u.find(4), u.find(5), u.find(3)), (2, 2, 3));
        // Next unvisited: visiting 1 and 2 makes 1's next 3.
        let mut next: UnionFind<u32> = UnionFind::new(5);
        next.link(1, 2);
        next.link(2, 3);
        assert_eq!((next.find(1), next.find(0)), (3, 0));
        next.reset();
        assert_eq!(next.find(1), 1);
    }
}
