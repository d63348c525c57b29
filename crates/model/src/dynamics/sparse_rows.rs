//! The inverse mass matrix as sparse rows: its product with the force vector is the last step of
//! every right-hand-side evaluation (a = M^-1 F).
//!
//! M is diagonal but for each carrier's couplings with its planets (m_p r_c, docs/dynamics.md),
//! so M^-1 is diagonal but for one dense symmetric block per carrier: the rows are split into
//! one vectorised diagonal pass, blocks of up to 8 rows padded to a fixed size, larger blocks,
//! and general compressed rows for whatever else there is.

use super::buffers::{at, buf, byte, Buf, CAPACITY};
use nalgebra::DMatrix;

/// A sparse matrix by rows (the inverse mass matrix).
#[derive(Debug, Clone, PartialEq)]
pub struct SparseRows {
    /// The other rows, compressed: row number, then entries start[r]..start[r + 1].
    pub rows: Vec<usize>,
    pub start: Vec<usize>,
    pub index: Vec<usize>,
    pub value: Vec<f64>,
    /// Dense symmetric blocks (the carrier-planet couplings): indices, then values row by row.
    pub blocks: Vec<(Vec<usize>, Vec<f64>)>,
    /// Rows with a single diagonal entry (most of them: M is diagonal but for the carrier-planet
    /// couplings), laid out by row and 0 in every other row (an empty row is the prescribed
    /// drive), so that their product is one pass the compiler vectorises; the other rows are
    /// overwritten after it.
    diagonal: Buf,
    /// Number of rows.
    len: usize,
    /// The blocks of up to `SMALL` rows (a carrier with up to 7 planets), padded to fixed size.
    small: Vec<SmallBlock>,
}

/// Largest dense block handled without the compressed rows (carrier and 15 planets).
const MAX_BLOCK: usize = 16;

/// Size of the padded small blocks.
const SMALL: usize = 8;

/// A dense symmetric block of n <= SMALL rows padded with zeros to SMALL x SMALL, so that its
/// product is fixed-length column updates the compiler vectorises (about a third of the
/// instructions of the general block loop, callgrind).
#[derive(Debug, Clone, PartialEq)]
struct SmallBlock {
    n: usize,
    index: [u8; SMALL],
    /// Column j (= row j, the block is symmetric), zero past n.
    columns: [[f64; SMALL]; SMALL],
}

impl SparseRows {
    /// Keeps the entries of `m` that are not negligible against the row's largest one.
    pub fn from_dense(m: &DMatrix<f64>) -> Self {
        let mut s = SparseRows {
            rows: vec![],
            start: vec![0],
            index: vec![],
            value: vec![],
            blocks: vec![],
            diagonal: buf(),
            len: m.nrows(),
            small: vec![],
        };
        for r in 0..m.nrows() {
            let big = (0..m.ncols()).map(|c| m[(r, c)].abs()).fold(0.0, f64::max);
            let kept: Vec<(usize, f64)> = (0..m.ncols())
                .map(|c| (c, m[(r, c)]))
                .filter(|&(_, x)| x != 0.0 && x.abs() > 1e-14 * big)
                .collect();
            match kept.as_slice() {
                [] => {}
                [(c, x)] if *c == r => s.diagonal[r] = *x,
                _ => {
                    s.rows.push(r);
                    for (c, x) in kept {
                        s.index.push(c);
                        s.value.push(x);
                    }
                    s.start.push(s.index.len());
                }
            }
        }
        s.gather_blocks(m);
        let (small, large): (Vec<_>, Vec<_>) = std::mem::take(&mut s.blocks)
            .into_iter()
            .partition(|(index, _)| index.len() <= SMALL);
        s.blocks = large;
        s.small = small
            .into_iter()
            .map(|(index, values)| {
                let n = index.len();
                let mut b = SmallBlock {
                    n,
                    index: [byte(index[0]); SMALL],
                    columns: [[0.0; SMALL]; SMALL],
                };
                for (j, &c) in index.iter().enumerate() {
                    b.index[j] = byte(c);
                    for r in 0..n {
                        b.columns[j][r] = values[r * n + j];
                    }
                }
                b
            })
            .collect();
        s
    }

    /// Moves groups of rows whose columns are exactly the group's own rows (a dense symmetric
    /// block) out of the compressed rows: their product then needs no index per entry.
    fn gather_blocks(&mut self, m: &DMatrix<f64>) {
        let cols = |n: usize| self.index[self.start[n]..self.start[n + 1]].to_vec();
        let mut blocks = Vec::new();
        let mut done = vec![false; self.rows.len()];
        for n in 0..self.rows.len() {
            let set = cols(n);
            if done[n] || set.len() > MAX_BLOCK {
                continue;
            }
            let members: Vec<usize> = (0..self.rows.len()).filter(|&k| cols(k) == set).collect();
            let rows: Vec<usize> = members.iter().map(|&k| self.rows[k]).collect();
            if rows != set {
                continue;
            }
            let values = rows
                .iter()
                .flat_map(|&r| set.iter().map(move |&c| m[(r, c)]))
                .collect();
            members.iter().for_each(|&k| done[k] = true);
            blocks.push((set, values));
        }
        // Rebuild the compressed rows from what is left.
        let (mut rows, mut start, mut index, mut value) = (vec![], vec![0], vec![], vec![]);
        for n in (0..self.rows.len()).filter(|&n| !done[n]) {
            rows.push(self.rows[n]);
            index.extend_from_slice(&self.index[self.start[n]..self.start[n + 1]]);
            value.extend_from_slice(&self.value[self.start[n]..self.start[n + 1]]);
            start.push(index.len());
        }
        (self.rows, self.start, self.index, self.value) = (rows, start, index, value);
        self.blocks = blocks;
    }

    #[inline]
    pub fn mul(&self, x: &[f64; CAPACITY], y: &mut [f64; CAPACITY]) {
        // Diagonal rows (and 0 for the empty ones) in one pass over all rows.
        let n = self.len.min(CAPACITY);
        for ((yi, xi), di) in y[..n].iter_mut().zip(&x[..n]).zip(&self.diagonal[..n]) {
            *yi = di * xi;
        }
        for (n, &r) in self.rows.iter().enumerate() {
            let (lo, hi) = (self.start[n], self.start[n + 1]);
            y[at(r)] = self.index[lo..hi]
                .iter()
                .zip(&self.value[lo..hi])
                .map(|(&c, &v)| v * x[at(c)])
                .sum();
        }
        for b in &self.small {
            let mut acc = [0.0; SMALL];
            for (column, &c) in b.columns.iter().zip(&b.index).take(b.n) {
                let xc = x[usize::from(c)];
                for (a, v) in acc.iter_mut().zip(column) {
                    *a += v * xc;
                }
            }
            for (a, &r) in acc.iter().zip(&b.index).take(b.n) {
                y[usize::from(r)] = *a;
            }
        }
        for (index, values) in &self.blocks {
            let b = index.len();
            let mut local = [0.0; MAX_BLOCK];
            for (l, &c) in local.iter_mut().zip(index) {
                *l = x[at(c)];
            }
            for (row, &r) in values.chunks_exact(b).zip(index) {
                y[at(r)] = row.iter().zip(&local[..b]).map(|(v, l)| v * l).sum();
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A matrix with every kind of row `from_dense` sorts out: an empty row (the prescribed
    /// drive), diagonal rows (one with an entry negligible against its diagonal), a symmetric
    /// block of 4 rows (padded small block), one of 10 rows (general block), a row whose columns
    /// are not a block, and a row longer than any block (both compressed).
    fn matrix() -> DMatrix<f64> {
        let n = 40;
        let mut m = DMatrix::<f64>::zeros(n, n);
        for r in 1..n {
            m[(r, r)] = 1.0 + 0.37 * r as f64;
        }
        m[(2, 9)] = 1e-16 * m[(2, 2)];
        let symmetric_block = |m: &mut DMatrix<f64>, rows: &[usize]| {
            for (a, &r) in rows.iter().enumerate() {
                for (b, &c) in rows.iter().enumerate() {
                    if r != c {
                        m[(r, c)] = 0.1 / (1.0 + a as f64 + b as f64);
                    }
                }
            }
        };
        symmetric_block(&mut m, &[3, 10, 11, 12]);
        symmetric_block(&mut m, &(20..30).collect::<Vec<_>>());
        m[(5, 7)] = -0.25;
        for c in (0..n).step_by(2) {
            m[(35, c)] += 0.01 * (c as f64 - 20.0);
        }
        m
    }

    #[test]
    fn the_product_equals_the_dense_product() {
        let m = matrix();
        let s = SparseRows::from_dense(&m);
        // Every kind of row was exercised.
        assert_eq!(s.small.len(), 1, "one padded block");
        assert_eq!(s.small[0].n, 4);
        assert_eq!(s.blocks.len(), 1, "one general block");
        assert_eq!(s.blocks[0].0.len(), 10);
        assert_eq!(s.rows, vec![5, 35], "two compressed rows");
        assert_eq!(s.diagonal[0], 0.0);
        assert_eq!(
            s.diagonal[2],
            m[(2, 2)],
            "a negligible entry leaves a diagonal row"
        );
        let mut x = buf();
        for (i, xi) in x.iter_mut().take(m.ncols()).enumerate() {
            *xi = (0.7 * i as f64).sin() + 0.1;
        }
        let mut y = buf();
        y.fill(7.0);
        s.mul(&x, &mut y);
        let xd = nalgebra::DVector::from_column_slice(&x[..m.ncols()]);
        let yd = &m * &xd;
        for r in 0..m.nrows() {
            // Summation order differs from the dense product: rounding of the row's terms.
            let scale: f64 = (0..m.ncols()).map(|c| (m[(r, c)] * xd[c]).abs()).sum();
            assert!(
                (y[r] - yd[r]).abs() <= 1e-14 * scale.max(1e-300) + 1e-16 * m[(r, r)].abs(),
                "row {r}: sparse {} dense {}",
                y[r],
                yd[r]
            );
        }
        // The empty row is written as 0, not left as it was.
        assert_eq!(y[0], 0.0);
    }
}
