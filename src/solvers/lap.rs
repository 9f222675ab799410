//! Exact rectangular linear assignment between two planar point sets with
//! Euclidean costs: a shortest-augmenting-path solver (the Jonker–Volgenant
//! family, as in Crouse's and SciPy's `linear_sum_assignment`) on `f64`.
//!
//! Rows (every one must be matched) and columns (at most one row each; there
//! may be more columns than rows) are points; the cost of a pair is their
//! distance. The solver keeps dual prices `u` (rows) and `v` (columns) with
//! reduced costs `c(r, c) − u[r] − v[c] ≥ 0` on every pair, tight on the
//! matching, and `v ≤ 0` with `v = 0` on unmatched columns: exactly the
//! optimality certificate of the rectangular problem, which [`duality_check`]
//! re-checks over every pair independently.
//!
//! A row reduction starts it (each row priced at its nearest column, and
//! matched to it when that column is free); every other row is matched by
//! one Dijkstra search over reduced costs, `O(n·m)` each in the worst case.

use crate::geometry::Point;
use rayon::prelude::*;

/// An optimal assignment and the dual prices that prove it.
#[derive(Clone, Debug, PartialEq)]
pub struct LapSolution {
    /// The column matched to each row.
    pub column_of_row: Vec<usize>,
    /// Row prices.
    pub u: Vec<f64>,
    /// Column prices (`≤ 0`, and `0` on unmatched columns).
    pub v: Vec<f64>,
    /// Sum of the matched costs.
    pub total: f64,
}

/// Why no assignment exists.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum LapError {
    /// Fewer columns than rows.
    #[error("{rows} rows cannot be matched to {columns} columns")]
    TooFewColumns {
        /// Rows.
        rows: usize,
        /// Columns.
        columns: usize,
    },
    /// With pairs above `max_cost` excluded, some row has no augmenting path.
    #[error("no complete assignment uses only pairs of cost at most {max_cost}")]
    Infeasible {
        /// The cost cap.
        max_cost: f64,
    },
}

/// The cost of a pair: Euclidean distance.
#[inline]
pub fn cost(a: Point, b: Point) -> f64 {
    a.distance(b)
}

/// Cost matrices larger than this many entries are not stored; costs are
/// then recomputed on the fly.
const MATRIX_LIMIT: usize = 1 << 26;

/// Solves the rectangular assignment of `rows` to `columns` with Euclidean
/// costs, excluding pairs that cost more than `max_cost`
/// (`f64::INFINITY` for none).
///
/// Returns the optimal matching with its dual prices. Complexity: `O(n·m)`
/// for the reduction, then `O(n·m)` per augmenting search for the `n` or
/// fewer rows left; `O(n²·m)` in the worst case. The cost matrix is stored
/// (8·n·m bytes) up to 2²⁶ entries.
///
/// # Errors
/// [`LapError::TooFewColumns`] when there are fewer columns than rows;
/// [`LapError::Infeasible`] when the cost cap leaves no complete matching.
///
/// # Panics
/// On a non-finite coordinate: costs must be finite, or the search could
/// loop on NaN.
///
/// # Examples
/// ```
/// use cofre::geometry::Point;
/// use cofre::solvers::lap::assign;
/// let rows = [Point::new(0.0, 0.0), Point::new(10.0, 0.0)];
/// let cols = [Point::new(9.0, 1.0), Point::new(1.0, 1.0), Point::new(50.0, 50.0)];
/// let s = assign(&rows, &cols, f64::INFINITY).unwrap();
/// assert_eq!(s.column_of_row, vec![1, 0]);
/// assert!((s.total - 2.0 * 2f64.sqrt()).abs() < 1e-12);
/// ```
pub fn assign(rows: &[Point], columns: &[Point], max_cost: f64) -> Result<LapSolution, LapError> {
    assign_by(rows, columns, max_cost, cost)
}

/// [`assign`] with another pair cost, such as the squared distance of
/// CAPT; `total` sums that cost.
///
/// # Errors
/// As [`assign`].
///
/// # Panics
/// As [`assign`], and when `pair_cost` returns NaN.
pub fn assign_by(
    rows: &[Point],
    columns: &[Point],
    max_cost: f64,
    pair_cost: impl Fn(Point, Point) -> f64 + Sync,
) -> Result<LapSolution, LapError> {
    let cost = |a: Point, b: Point| {
        let c = pair_cost(a, b);
        assert!(!c.is_nan(), "NaN pair cost");
        c
    };
    for p in rows.iter().chain(columns) {
        assert!(p.x.is_finite() && p.y.is_finite(), "non-finite point {p:?}");
    }
    let (n, m) = (rows.len(), columns.len());
    if m < n {
        return Err(LapError::TooFewColumns {
            rows: n,
            columns: m,
        });
    }
    let capped = |w: f64| if w <= max_cost { w } else { f64::INFINITY };
    let matrix: Option<Vec<f64>> = (n * m <= MATRIX_LIMIT).then(|| {
        let mut c = vec![0.0; n * m];
        c.par_chunks_mut(m.max(1)).enumerate().for_each(|(r, row)| {
            for (x, &q) in row.iter_mut().zip(columns) {
                *x = capped(cost(rows[r], q));
            }
        });
        c
    });
    let c = |r: usize, j: usize| match &matrix {
        Some(mat) => mat[r * m + j],
        None => capped(cost(rows[r], columns[j])),
    };
    let (column_of_row, u, v) =
        shortest_augmenting_paths(n, m, c).ok_or(LapError::Infeasible { max_cost })?;
    let total = column_of_row
        .iter()
        .enumerate()
        .map(|(r, &j)| cost(rows[r], columns[j]))
        .sum();
    Ok(LapSolution {
        column_of_row,
        u,
        v,
        total,
    })
}

/// The least-cost assignment of every row `0..n` to a distinct column
/// `0..m` under `cost(row, column)` (infinite: not allowed): the column of
/// each row.
///
/// Complexity as [`assign`] (`O(n²·m)` worst case), memory `O(n + m)`
/// beyond the cost function.
///
/// # Errors
/// [`LapError::TooFewColumns`] for `m < n`; [`LapError::Infeasible`] when
/// no complete assignment has finite cost.
///
/// # Examples
/// ```
/// use cofre::solvers::lap::assign_costs;
/// let c = [[4.0, 1.0], [2.0, 3.0]];
/// assert_eq!(assign_costs(2, 2, |r, j| c[r][j]).unwrap(), vec![1, 0]);
/// ```
pub fn assign_costs(
    n: usize,
    m: usize,
    cost: impl Fn(usize, usize) -> f64,
) -> Result<Vec<usize>, LapError> {
    if m < n {
        return Err(LapError::TooFewColumns {
            rows: n,
            columns: m,
        });
    }
    shortest_augmenting_paths(n, m, |r, j| {
        let c = cost(r, j);
        assert!(!c.is_nan(), "NaN pair cost");
        c
    })
    .map(|(column_of_row, _, _)| column_of_row)
    .ok_or(LapError::Infeasible {
        max_cost: f64::INFINITY,
    })
}

type Duals = (Vec<usize>, Vec<f64>, Vec<f64>);

/// The shortest-augmenting-path core over any cost function (infinite
/// costs exclude a pair). Returns the column of each row and the duals, or
/// `None` when no complete matching exists.
fn shortest_augmenting_paths(
    n: usize,
    m: usize,
    cost: impl Fn(usize, usize) -> f64,
) -> Option<Duals> {
    const FREE: usize = usize::MAX;
    let mut u = vec![0.0; n];
    let mut v = vec![0.0; m];
    let mut col4row = vec![FREE; n];
    let mut row4col = vec![FREE; m];
    // Row reduction: price each row at its cheapest column; take it if free.
    let mut free_rows = Vec::new();
    for r in 0..n {
        let (mut best, mut at) = (f64::INFINITY, FREE);
        for j in 0..m {
            let w = cost(r, j);
            if w < best {
                best = w;
                at = j;
            }
        }
        if at == FREE {
            return None;
        }
        u[r] = best;
        if row4col[at] == FREE {
            row4col[at] = r;
            col4row[r] = at;
        } else {
            free_rows.push(r);
        }
    }
    let mut sp = vec![f64::INFINITY; m];
    let mut path = vec![FREE; m];
    let mut sc = vec![false; m];
    let mut sr = vec![false; n];
    let mut remaining: Vec<usize> = Vec::with_capacity(m);
    let mut settled_rows: Vec<usize> = Vec::new();
    let mut settled_cols: Vec<usize> = Vec::new();
    for cur in free_rows {
        sp.iter_mut().for_each(|x| *x = f64::INFINITY);
        remaining.clear();
        remaining.extend(0..m);
        let (mut i, mut min_val, mut sink) = (cur, 0.0f64, FREE);
        while sink == FREE {
            sr[i] = true;
            settled_rows.push(i);
            let mut lowest = f64::INFINITY;
            let mut index = FREE;
            for (it, &j) in remaining.iter().enumerate() {
                let r = min_val + cost(i, j) - u[i] - v[j];
                if r < sp[j] {
                    path[j] = i;
                    sp[j] = r;
                }
                if sp[j] < lowest || (sp[j] == lowest && row4col[j] == FREE) {
                    lowest = sp[j];
                    index = it;
                }
            }
            if !lowest.is_finite() {
                return None;
            }
            min_val = lowest;
            let j = remaining.swap_remove(index);
            sc[j] = true;
            settled_cols.push(j);
            if row4col[j] == FREE {
                sink = j;
            } else {
                i = row4col[j];
            }
        }
        u[cur] += min_val;
        for &r in &settled_rows {
            if r != cur {
                u[r] += min_val - sp[col4row[r]];
            }
            sr[r] = false;
        }
        for &j in &settled_cols {
            v[j] -= min_val - sp[j];
            sc[j] = false;
        }
        settled_rows.clear();
        settled_cols.clear();
        let mut j = sink;
        loop {
            let r = path[j];
            row4col[j] = r;
            let prev = std::mem::replace(&mut col4row[r], j);
            if r == cur {
                break;
            }
            j = prev;
        }
    }
    Some((col4row, u, v))
}

/// What checking a solution against every pair found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DualityCheck {
    /// The most negative reduced cost over all pairs, as a non-negative number.
    pub worst_reduced_cost: f64,
    /// How far an unmatched column's price lies below the largest price
    /// (they must all be the largest).
    pub worst_price: f64,
    /// The largest reduced cost on a matched pair (should be 0).
    pub worst_slack: f64,
    /// The dual objective `Σu + Σv`; equals the total at optimum.
    pub dual_objective: f64,
    /// The matched total.
    pub total: f64,
}

impl DualityCheck {
    /// True when every violation is within `tolerance` times the largest cost
    /// scale, so that the total is optimal to that relative precision.
    pub fn proves_optimal(&self, tolerance: f64) -> bool {
        let scale = self.total.abs().max(1.0);
        self.worst_reduced_cost <= tolerance * scale
            && self.worst_price <= tolerance * scale
            && self.worst_slack <= tolerance * scale
            && (self.dual_objective - self.total).abs() <= tolerance * scale
    }
}

/// Checks `solution` against every row–column pair: the proof that it is
/// optimal for the dense problem, independent of how it was found.
///
/// Costs `O(n·m)` distance evaluations, in parallel over rows.
///
/// # Panics
/// When `solution` does not match every row to a distinct column.
pub fn duality_check(rows: &[Point], columns: &[Point], solution: &LapSolution) -> DualityCheck {
    let mut row_of_column = vec![usize::MAX; columns.len()];
    for (r, &c) in solution.column_of_row.iter().enumerate() {
        assert_eq!(row_of_column[c], usize::MAX, "column {c} used twice");
        row_of_column[c] = r;
    }
    let v = &solution.v;
    let worst_reduced_cost = rows
        .par_iter()
        .enumerate()
        .map(|(r, &p)| {
            let ur = solution.u[r];
            columns
                .iter()
                .zip(v)
                .map(|(&q, &vc)| ur + vc - cost(p, q))
                .fold(0.0f64, f64::max)
        })
        .reduce(|| 0.0, f64::max);
    // Unmatched columns must all sit at the largest column price (0 in the
    // usual normalisation); with none unmatched, prices are free.
    let top = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let unmatched = columns.len() - rows.len();
    let worst_price = v
        .iter()
        .enumerate()
        .filter(|&(c, _)| row_of_column[c] == usize::MAX)
        .map(|(_, &vc)| top - vc)
        .fold(0.0, f64::max);
    let worst_slack = solution
        .column_of_row
        .iter()
        .enumerate()
        .map(|(r, &c)| (cost(rows[r], columns[c]) - solution.u[r] - v[c]).abs())
        .fold(0.0, f64::max);
    let total: f64 = solution
        .column_of_row
        .iter()
        .enumerate()
        .map(|(r, &c)| cost(rows[r], columns[c]))
        .sum();
    DualityCheck {
        worst_reduced_cost,
        worst_price,
        worst_slack,
        dual_objective: solution.u.iter().sum::<f64>() + v.iter().sum::<f64>()
            - if unmatched > 0 {
                unmatched as f64 * top
            } else {
                0.0
            },
        total,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_rng::splitmix;

    fn points(state: &mut u64, n: usize) -> Vec<Point> {
        (0..n)
            .map(|_| Point::new(splitmix(state) * 100.0, splitmix(state) * 100.0))
            .collect()
    }

    /// The least total over every injective map of rows into columns.
    fn brute_force(rows: &[Point], cols: &[Point]) -> f64 {
        fn go(r: usize, rows: &[Point], cols: &[Point], used: &mut Vec<bool>) -> f64 {
            if r == rows.len() {
                return 0.0;
            }
            let mut best = f64::INFINITY;
            for c in 0..cols.len() {
                if !used[c] {
                    used[c] = true;
                    best = best.min(cost(rows[r], cols[c]) + go(r + 1, rows, cols, used));
                    used[c] = false;
                }
            }
            best
        }
        go(0, rows, cols, &mut vec![false; cols.len()])
    }

    #[test]
    fn equals_brute_force_on_small_instances() {
        let mut state = 3;
        for trial in 0..200 {
            let n = 1 + trial % 7;
            let m = n + (trial / 7) % 3;
            let rows = points(&mut state, n);
            let cols = points(&mut state, m);
            let s = assign(&rows, &cols, f64::INFINITY).unwrap();
            let best = brute_force(&rows, &cols);
            assert!(
                (s.total - best).abs() <= 1e-9 * best.max(1.0),
                "trial {trial}: {} vs {best}",
                s.total
            );
        }
    }

    #[test]
    fn duals_certify_optimality_over_every_pair() {
        let mut state = 11;
        for (n, m) in [(1, 1), (5, 5), (30, 30), (30, 47), (200, 200), (150, 400)] {
            let rows = points(&mut state, n);
            let cols = points(&mut state, m);
            let s = assign(&rows, &cols, f64::INFINITY).unwrap();
            let cert = duality_check(&rows, &cols, &s);
            assert!(cert.proves_optimal(1e-9), "{n}×{m}: {cert:?}");
        }
    }

    #[test]
    fn a_broken_solution_fails_the_certificate() {
        let mut state = 2;
        let rows = points(&mut state, 20);
        let cols = points(&mut state, 20);
        let mut s = assign(&rows, &cols, f64::INFINITY).unwrap();
        s.column_of_row.swap(0, 1);
        assert!(!duality_check(&rows, &cols, &s).proves_optimal(1e-9));
    }

    #[test]
    fn a_cost_cap_restricts_pairs() {
        let rows = [Point::new(0.0, 0.0), Point::new(10.0, 0.0)];
        let cols = [Point::new(1.0, 0.0), Point::new(2.0, 0.0)];
        // Uncapped: row 0 takes column 0 (1) and row 1 column 1 (8).
        assert_eq!(
            assign(&rows, &cols, f64::INFINITY).unwrap().column_of_row,
            vec![0, 1]
        );
        assert_eq!(assign(&rows, &cols, 8.0).unwrap().column_of_row, vec![0, 1]);
        assert_eq!(
            assign(&rows, &cols, 7.9),
            Err(LapError::Infeasible { max_cost: 7.9 })
        );
    }

    #[test]
    fn too_few_columns() {
        let p = [Point::new(0.0, 0.0)];
        assert_eq!(
            assign(&p, &[], f64::INFINITY),
            Err(LapError::TooFewColumns {
                rows: 1,
                columns: 0
            })
        );
    }
}
