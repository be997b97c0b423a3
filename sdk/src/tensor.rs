//! `Tensor`: a row-major `f32` array with a shape, the unit of data at the boundary.

use serde::{Deserialize, Serialize};

use crate::{bail, Result};

/// A dense, row-major `f32` array.
///
/// Parameters and problem features are tensors. The invariant
/// `data.len() == shape.iter().product()` holds for every tensor built with
/// [`Tensor::new`]; the fields are public so that plugins can read them without ceremony.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Tensor {
    /// The extent of each dimension.
    pub shape: Vec<usize>,
    /// The values, row-major.
    pub data: Vec<f32>,
}

impl Tensor {
    /// Creates a tensor, checking that `data` has as many values as `shape` implies.
    pub fn new(shape: Vec<usize>, data: Vec<f32>) -> Result<Self> {
        let Some(expected) = shape.iter().try_fold(1usize, |n, &d| n.checked_mul(d)) else {
            bail!("a tensor of shape {shape:?} is too large to exist");
        };
        if expected != data.len() {
            bail!(
                "a tensor of shape {shape:?} needs {expected} values, got {}",
                data.len()
            );
        }
        Ok(Tensor { shape, data })
    }

    /// A tensor of zeros.
    pub fn zeros(shape: Vec<usize>) -> Self {
        let len = shape.iter().product();
        Tensor {
            shape,
            data: vec![0.0; len],
        }
    }

    /// A one-dimensional tensor holding `data`.
    pub fn vector(data: Vec<f32>) -> Self {
        Tensor {
            shape: vec![data.len()],
            data,
        }
    }

    /// The number of values.
    pub fn len(&self) -> usize {
        self.data.len()
    }

    /// Whether the tensor holds no value.
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }

    /// Row `r` of a tensor read as a matrix whose rows have the last dimension's length.
    ///
    /// Panics if `r` is out of range.
    pub fn row(&self, r: usize) -> &[f32] {
        let width = self.shape.last().copied().unwrap_or(1).max(1);
        &self.data[r * width..(r + 1) * width]
    }

    /// The rows of the tensor, each of the last dimension's length.
    pub fn rows(&self) -> std::slice::ChunksExact<'_, f32> {
        let width = self.shape.last().copied().unwrap_or(1).max(1);
        self.data.chunks_exact(width)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn new_checks_the_number_of_values() {
        assert!(Tensor::new(vec![2, 3], vec![0.0; 6]).is_ok());
        let err = Tensor::new(vec![2, 3], vec![0.0; 5]).unwrap_err();
        assert_eq!(
            err.message(),
            "a tensor of shape [2, 3] needs 6 values, got 5"
        );
    }

    #[test]
    fn rows_follow_the_last_dimension() {
        let t = Tensor::new(vec![2, 2], vec![1.0, 2.0, 3.0, 4.0]).unwrap();
        assert_eq!(t.row(1), &[3.0, 4.0]);
        assert_eq!(t.rows().count(), 2);
    }
}
