//! Fixed-width bit sets for positions and objects.
//!
//! Arrangements and interference sets are sets of small integers; the planners
//! test them millions of times, so they are plain `Copy` arrays of words with
//! branch-free set operations and no allocation.

use std::fmt;

/// A set of integers below `64 * W`, stored inline.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct BitSet<const W: usize>(pub [u64; W]);

/// A set of positions (starts, goals, buffers): up to 512.
pub type PosSet = BitSet<8>;
/// A set of objects: up to 256.
pub type ObjSet = BitSet<4>;

impl<const W: usize> Default for BitSet<W> {
    fn default() -> Self {
        Self::EMPTY
    }
}

impl<const W: usize> BitSet<W> {
    /// The empty set.
    pub const EMPTY: Self = BitSet([0; W]);
    /// How many elements the set can hold (`0..CAPACITY`).
    pub const CAPACITY: usize = 64 * W;

    /// The set `{0, 1, ..., n - 1}`.
    ///
    /// # Panics
    /// When `n > CAPACITY`.
    pub fn first_n(n: usize) -> Self {
        assert!(
            n <= Self::CAPACITY,
            "bit set of {} cannot hold {n}",
            Self::CAPACITY
        );
        let mut s = Self::EMPTY;
        for (w, word) in s.0.iter_mut().enumerate() {
            let lo = w * 64;
            if n >= lo + 64 {
                *word = u64::MAX;
            } else if n > lo {
                *word = (1u64 << (n - lo)) - 1;
            }
        }
        s
    }

    /// A set with one element.
    #[inline]
    pub fn single(i: usize) -> Self {
        let mut s = Self::EMPTY;
        s.insert(i);
        s
    }

    /// Adds `i`.
    #[inline]
    pub fn insert(&mut self, i: usize) {
        self.0[i >> 6] |= 1u64 << (i & 63);
    }

    /// Removes `i`.
    #[inline]
    pub fn remove(&mut self, i: usize) {
        self.0[i >> 6] &= !(1u64 << (i & 63));
    }

    /// Whether `i` is in the set.
    #[inline]
    pub fn contains(&self, i: usize) -> bool {
        i < Self::CAPACITY && self.0[i >> 6] >> (i & 63) & 1 == 1
    }

    /// The set with `i` added.
    #[inline]
    pub fn with(mut self, i: usize) -> Self {
        self.insert(i);
        self
    }

    /// The set with `i` removed.
    #[inline]
    pub fn without(mut self, i: usize) -> Self {
        self.remove(i);
        self
    }

    /// Whether the set is empty.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.0.iter().all(|&w| w == 0)
    }

    /// Number of elements.
    #[inline]
    pub fn len(&self) -> usize {
        self.0.iter().map(|w| w.count_ones() as usize).sum()
    }

    /// Whether the two sets share an element.
    #[inline]
    pub fn intersects(&self, other: &Self) -> bool {
        self.0.iter().zip(other.0.iter()).any(|(a, b)| a & b != 0)
    }

    /// Whether every element of `self` is in `other`.
    #[inline]
    pub fn is_subset(&self, other: &Self) -> bool {
        self.0.iter().zip(other.0.iter()).all(|(a, b)| a & !b == 0)
    }

    /// Union.
    #[inline]
    pub fn union(mut self, other: &Self) -> Self {
        for (a, b) in self.0.iter_mut().zip(other.0.iter()) {
            *a |= b;
        }
        self
    }

    /// Intersection.
    #[inline]
    pub fn intersection(mut self, other: &Self) -> Self {
        for (a, b) in self.0.iter_mut().zip(other.0.iter()) {
            *a &= b;
        }
        self
    }

    /// Elements of `self` not in `other`.
    #[inline]
    pub fn difference(mut self, other: &Self) -> Self {
        for (a, b) in self.0.iter_mut().zip(other.0.iter()) {
            *a &= !b;
        }
        self
    }

    /// Elements in exactly one of the two sets.
    #[inline]
    pub fn symmetric_difference(mut self, other: &Self) -> Self {
        for (a, b) in self.0.iter_mut().zip(other.0.iter()) {
            *a ^= b;
        }
        self
    }

    /// The elements in increasing order.
    pub fn iter(&self) -> impl Iterator<Item = usize> + '_ {
        self.0.iter().enumerate().flat_map(|(w, &word)| {
            let mut bits = word;
            std::iter::from_fn(move || {
                if bits == 0 {
                    None
                } else {
                    let t = bits.trailing_zeros() as usize;
                    bits &= bits - 1;
                    Some(w * 64 + t)
                }
            })
        })
    }

    /// The smallest element, if any.
    pub fn first(&self) -> Option<usize> {
        self.0
            .iter()
            .enumerate()
            .find(|(_, w)| **w != 0)
            .map(|(i, w)| i * 64 + w.trailing_zeros() as usize)
    }
}

impl<const W: usize> FromIterator<usize> for BitSet<W> {
    fn from_iter<T: IntoIterator<Item = usize>>(iter: T) -> Self {
        let mut s = Self::EMPTY;
        for i in iter {
            s.insert(i);
        }
        s
    }
}

impl<const W: usize> fmt::Debug for BitSet<W> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_set().entries(self.iter()).finish()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn set_operations_match_a_reference_set() {
        let a: PosSet = [1, 5, 64, 300, 511].into_iter().collect();
        let b: PosSet = [5, 6, 300].into_iter().collect();
        assert_eq!(a.len(), 5);
        assert!(a.intersects(&b));
        assert_eq!(a.intersection(&b).iter().collect::<Vec<_>>(), vec![5, 300]);
        assert_eq!(
            a.difference(&b).iter().collect::<Vec<_>>(),
            vec![1, 64, 511]
        );
        assert_eq!(
            a.symmetric_difference(&b).iter().collect::<Vec<_>>(),
            vec![1, 6, 64, 511]
        );
        assert!(b.without(6).is_subset(&a));
        assert!(!b.is_subset(&a));
        assert_eq!(a.first(), Some(1));
        assert_eq!(PosSet::EMPTY.first(), None);
        assert!(!a.contains(512));
    }

    #[test]
    fn first_n_fills_exactly_n_bits() {
        for n in [0, 1, 63, 64, 65, 128, 200, 256] {
            let s = ObjSet::first_n(n);
            assert_eq!(s.len(), n);
            assert_eq!(s.iter().last(), n.checked_sub(1));
        }
    }
}
