//! The replay buffer (`docs/original/algorithms.md` §3.2): a FIFO ring of `(features,
//! parameters, objective)` rows,
//! sampled uniformly with replacement.

use opof_sdk::rand::Rng;
use std::ops::Range;

/// A ring buffer of fixed-width rows of `f32`.
#[derive(Clone, Debug, PartialEq)]
pub struct Replay {
    /// Values per row: features, then parameters, then the objective.
    width: usize,
    capacity: usize,
    rows: Vec<f32>,
    /// Rows written in all (the next row goes to `written % capacity`).
    written: u64,
    /// The sum and the sum of squares of the held rows' objectives.
    objective_sums: (f64, f64),
}

impl Replay {
    /// An empty buffer of `capacity` rows of `features + parameters + 1` values.
    pub fn new(features: usize, parameters: usize, capacity: usize) -> Self {
        Replay {
            width: features + parameters + 1,
            capacity,
            rows: Vec::new(),
            written: 0,
            objective_sums: (0.0, 0.0),
        }
    }

    /// Rows held.
    pub fn len(&self) -> usize {
        self.rows.len() / self.width
    }

    /// Whether no row is held.
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    /// Appends a row, evicting the oldest when full.
    pub fn push(&mut self, features: &[f32], parameters: &[f32], objective: f32) {
        debug_assert_eq!(features.len() + parameters.len() + 1, self.width);
        let slot = (self.written % self.capacity as u64) as usize;
        let row = features
            .iter()
            .chain(parameters)
            .copied()
            .chain(std::iter::once(objective));
        let y = f64::from(objective);
        self.objective_sums.0 += y;
        self.objective_sums.1 += y * y;
        if self.len() < self.capacity {
            self.rows.extend(row);
        } else {
            let old = f64::from(self.rows[(slot + 1) * self.width - 1]);
            self.objective_sums.0 -= old;
            self.objective_sums.1 -= old * old;
            for (dst, v) in self.rows[slot * self.width..(slot + 1) * self.width]
                .iter_mut()
                .zip(row)
            {
                *dst = v;
            }
        }
        self.written += 1;
    }

    /// The column range of a whole row.
    pub fn all_columns(&self) -> Range<usize> {
        0..self.width
    }

    /// `batch` rows drawn uniformly with replacement, each cut to `columns` (ranges
    /// within a row, in the order given), concatenated. Only those values are copied,
    /// so a step that encodes a few items of a large set reads only them.
    pub fn sample<R: Rng>(&self, batch: usize, columns: &[Range<usize>], rng: &mut R) -> Vec<f32> {
        let n = self.len();
        let width: usize = columns.iter().map(|c| c.len()).sum();
        let mut out = Vec::with_capacity(batch * width);
        for _ in 0..batch {
            let row = &self.rows[rng.gen_range(0..n) * self.width..][..self.width];
            for c in columns {
                out.extend_from_slice(&row[c.clone()]);
            }
        }
        out
    }

    /// The mean and the standard deviation of the held rows' objectives (`(NaN, NaN)`
    /// when empty).
    pub fn objective_stats(&self) -> (f64, f64) {
        let n = self.len() as f64;
        let mean = self.objective_sums.0 / n;
        let var = (self.objective_sums.1 / n - mean * mean).max(0.0);
        (mean, var.sqrt())
    }

    /// The features of `count` rows drawn uniformly with replacement by `rng`.
    pub fn sample_features<R: Rng>(&self, count: usize, features: usize, rng: &mut R) -> Vec<f32> {
        let columns = 0..features;
        self.sample(count, std::slice::from_ref(&columns), rng)
    }

    /// The last `n` rows written (fewer when fewer are held), newest first.
    fn recent_rows(&self, n: usize) -> impl Iterator<Item = &[f32]> {
        let len = self.len();
        let newest = (self.written as usize + len.max(1) - 1) % len.max(1);
        (0..n.min(len)).map(move |k| {
            let row = (newest + len - k) % len;
            &self.rows[row * self.width..(row + 1) * self.width]
        })
    }

    /// The mean objective of the last `n` rows written.
    pub fn recent_mean(&self, n: usize) -> f64 {
        let take = n.min(self.len());
        if take == 0 {
            return f64::NAN;
        }
        self.recent_rows(n)
            .map(|row| f64::from(row[self.width - 1]))
            .sum::<f64>()
            / take as f64
    }

    /// `columns` of the last `n` rows written, newest first, concatenated.
    pub fn recent_columns(&self, n: usize, columns: Range<usize>) -> Vec<f32> {
        self.recent_rows(n)
            .flat_map(|row| row[columns.clone()].iter().copied())
            .collect()
    }

    /// The raw state, for checkpoints.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(8 + self.rows.len() * 4);
        out.extend_from_slice(&self.written.to_le_bytes());
        for v in &self.rows {
            out.extend_from_slice(&v.to_le_bytes());
        }
        out
    }

    /// Restores a state written by [`to_bytes`](Self::to_bytes) into a buffer of the
    /// same shape; `None` if the bytes do not fit it.
    pub fn load_bytes(&mut self, bytes: &[u8]) -> Option<()> {
        let written = u64::from_le_bytes(bytes.get(..8)?.try_into().ok()?);
        let rows: Vec<f32> = bytes[8..]
            .chunks_exact(4)
            .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
            .collect();
        if !(bytes.len() - 8).is_multiple_of(4)
            || !rows.len().is_multiple_of(self.width)
            || rows.len() / self.width > self.capacity
        {
            return None;
        }
        self.objective_sums = (rows.chunks_exact(self.width))
            .map(|row| f64::from(row[self.width - 1]))
            .fold((0.0, 0.0), |(s, q), y| (s + y, q + y * y));
        self.rows = rows;
        self.written = written;
        Some(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use opof_sdk::rand::{rngs::SmallRng, SeedableRng};

    #[test]
    fn evicts_the_oldest_and_round_trips() {
        let mut r = Replay::new(1, 1, 3);
        for i in 0..5 {
            r.push(&[i as f32], &[0.0], i as f32);
        }
        assert_eq!(r.len(), 3);
        let rows: Vec<f32> = r
            .sample(200, &[r.all_columns()], &mut SmallRng::seed_from_u64(0))
            .chunks(3)
            .map(|c| c[0])
            .collect();
        assert!(rows.iter().all(|&v| (2.0..=4.0).contains(&v)));
        // Cut to the objective then the feature: the same rows, those columns.
        let cut = r.sample(200, &[2..3, 0..1], &mut SmallRng::seed_from_u64(0));
        assert_eq!(cut.len(), 400);
        assert!(cut.chunks(2).zip(&rows).all(|(c, &f)| c == [f, f]));
        assert_eq!(r.recent_mean(2), 3.5);
        // Newest first, across the ring's seam, and no more than are held.
        assert_eq!(r.recent_columns(2, 0..1), [4.0, 3.0]);
        assert_eq!(r.recent_columns(9, 0..1), [4.0, 3.0, 2.0]);
        // The statistics follow the held rows (2, 3 and 4) through the evictions.
        let (mean, std) = r.objective_stats();
        assert!((mean - 3.0).abs() < 1e-12 && (std - (2.0f64 / 3.0).sqrt()).abs() < 1e-12);
        let mut back = Replay::new(1, 1, 3);
        back.load_bytes(&r.to_bytes()).unwrap();
        let (a, b) = (back.objective_stats(), r.objective_stats());
        assert!((a.0 - b.0).abs() < 1e-12 && (a.1 - b.1).abs() < 1e-9);
        assert_eq!(back.to_bytes(), r.to_bytes());
        assert!(Replay::new(2, 1, 3).load_bytes(&r.to_bytes()).is_none());
    }
}
