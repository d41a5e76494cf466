//! Per-corner values without allocation: two for the half car (`[l, r]`), four for the full car
//! (`[fl, fr, rl, rr]`), so that a step's `Info` and the metrics serve both cars. In both
//! orders the left corners are the even indices.
use std::ops::{Deref, DerefMut};

/// Up to `N` values, one per corner (or per chamber), read as a slice of the used ones.
#[derive(Clone, Copy, Debug)]
pub struct PerCorner<T, const N: usize = 4> {
    len: usize,
    values: [T; N],
}

impl<T: Copy + Default, const N: usize> PerCorner<T, N> {
    /// The values of `from` (at most `N`; more is a programming error).
    pub fn from_slice(from: &[T]) -> Self {
        assert!(
            from.len() <= N,
            "{} corner values, room for {N}",
            from.len()
        );
        let mut values = [T::default(); N];
        values[..from.len()].copy_from_slice(from);
        Self {
            len: from.len(),
            values,
        }
    }

    /// `len` default values.
    pub fn zeros(len: usize) -> Self {
        assert!(len <= N, "{len} corner values, room for {N}");
        Self {
            len,
            values: [T::default(); N],
        }
    }
}

impl<T: Copy + Default, const N: usize> Default for PerCorner<T, N> {
    fn default() -> Self {
        Self::zeros(0)
    }
}

impl<T, const N: usize> Deref for PerCorner<T, N> {
    type Target = [T];
    fn deref(&self) -> &[T] {
        &self.values[..self.len]
    }
}

impl<T, const N: usize> DerefMut for PerCorner<T, N> {
    fn deref_mut(&mut self) -> &mut [T] {
        &mut self.values[..self.len]
    }
}

impl<'a, T, const N: usize> IntoIterator for &'a PerCorner<T, N> {
    type Item = &'a T;
    type IntoIter = std::slice::Iter<'a, T>;
    fn into_iter(self) -> Self::IntoIter {
        self[..].iter()
    }
}

impl<T: PartialEq, const N: usize> PartialEq for PerCorner<T, N> {
    fn eq(&self, other: &Self) -> bool {
        self[..] == other[..]
    }
}

impl<T: PartialEq, const N: usize, const M: usize> PartialEq<[T; M]> for PerCorner<T, N> {
    fn eq(&self, other: &[T; M]) -> bool {
        self[..] == other[..]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_back_only_the_used_corners() {
        let mut c = PerCorner::<f64>::from_slice(&[1.0, 2.0]);
        assert_eq!(c.len(), 2);
        assert_eq!(c, [1.0, 2.0]);
        c[1] = 3.0;
        assert_eq!(c.iter().sum::<f64>(), 4.0);
        assert_ne!(c, PerCorner::from_slice(&[1.0, 3.0, 0.0]));
        assert!(PerCorner::<bool>::default().is_empty());
    }
}
