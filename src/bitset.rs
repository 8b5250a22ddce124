//! Bit sets of positions, objects and moves, as wide as the instance needs.
//!
//! Arrangements and interference sets are sets of small integers; the planners
//! test them millions of times. A set holds its words inline up to
//! [`INLINE_WORDS`] words (256 elements) and on the heap beyond, so small
//! instances pay for one or two words and no instance size is capped.
//!
//! Sets are kept canonical (no trailing zero words), so equality, hashing and
//! ordering do not depend on how a set was built, and sets of different widths
//! combine as if the shorter one were padded with zeros.

use smallvec::SmallVec;
use std::fmt;

/// Words stored without a heap allocation: sets of up to 256 elements.
pub const INLINE_WORDS: usize = 4;

/// A set of integers.
#[derive(Clone, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct BitSet(SmallVec<[u64; INLINE_WORDS]>);

/// The elements whose bits are set in `bits`, word `w` of a set, in
/// increasing order.
fn word_elements(w: usize, mut bits: u64) -> impl Iterator<Item = usize> {
    std::iter::from_fn(move || {
        if bits == 0 {
            None
        } else {
            let t = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            Some(w * 64 + t)
        }
    })
}

/// A set of positions (starts, goals, buffers).
pub type PosSet = BitSet;
/// A set of objects.
pub type ObjSet = BitSet;

impl BitSet {
    /// The empty set.
    #[inline]
    pub fn new() -> Self {
        BitSet(SmallVec::new())
    }

    /// The set `{0, 1, ..., n - 1}`.
    pub fn first_n(n: usize) -> Self {
        let mut words: SmallVec<[u64; INLINE_WORDS]> = SmallVec::new();
        words.resize(n / 64, u64::MAX);
        if !n.is_multiple_of(64) {
            words.push((1u64 << (n % 64)) - 1);
        }
        BitSet(words)
    }

    /// A set with one element.
    #[inline]
    pub fn single(i: usize) -> Self {
        let mut s = Self::new();
        s.insert(i);
        s
    }

    #[inline]
    fn trim(&mut self) {
        while self.0.last() == Some(&0) {
            self.0.pop();
        }
    }

    /// Adds `i`.
    #[inline]
    pub fn insert(&mut self, i: usize) {
        let w = i >> 6;
        if w >= self.0.len() {
            self.0.resize(w + 1, 0);
        }
        self.0[w] |= 1u64 << (i & 63);
    }

    /// Removes `i`.
    #[inline]
    pub fn remove(&mut self, i: usize) {
        let w = i >> 6;
        if w < self.0.len() {
            self.0[w] &= !(1u64 << (i & 63));
            self.trim();
        }
    }

    /// Whether `i` is in the set.
    #[inline]
    pub fn contains(&self, i: usize) -> bool {
        self.0.get(i >> 6).is_some_and(|w| w >> (i & 63) & 1 == 1)
    }

    /// The set with `i` added.
    #[inline]
    pub fn with(&self, i: usize) -> Self {
        let mut s = self.clone();
        s.insert(i);
        s
    }

    /// The set with `i` removed.
    #[inline]
    pub fn without(&self, i: usize) -> Self {
        let mut s = self.clone();
        s.remove(i);
        s
    }

    /// Whether the set is empty.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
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
        self.0.len() <= other.0.len() && self.0.iter().zip(other.0.iter()).all(|(a, b)| a & !b == 0)
    }

    /// Adds every element of `other`.
    #[inline]
    pub fn union_with(&mut self, other: &Self) {
        if other.0.len() > self.0.len() {
            self.0.resize(other.0.len(), 0);
        }
        for (a, b) in self.0.iter_mut().zip(other.0.iter()) {
            *a |= b;
        }
    }

    /// Elements of `self` not in `other`.
    #[inline]
    pub fn difference(&self, other: &Self) -> Self {
        let mut s = self.clone();
        for (a, b) in s.0.iter_mut().zip(other.0.iter()) {
            *a &= !b;
        }
        s.trim();
        s
    }

    /// The sum of `weight` over the elements of `self` not in `other`, as a
    /// plain loop over the words (the weighted walks make this sum for every region they
    /// reach, and most words of a wide set are zero).
    #[inline]
    pub(crate) fn sum_minus(&self, other: &Self, weight: impl Fn(usize) -> u64) -> u64 {
        let mut sum = 0;
        for (w, &word) in self.0.iter().enumerate() {
            let mut bits = word & !other.0.get(w).copied().unwrap_or(0);
            while bits != 0 {
                sum += weight(w * 64 + bits.trailing_zeros() as usize);
                bits &= bits - 1;
            }
        }
        sum
    }

    /// The elements in increasing order.
    pub fn iter(&self) -> impl Iterator<Item = usize> + '_ {
        self.0
            .iter()
            .enumerate()
            .flat_map(|(w, &word)| word_elements(w, word))
    }

    /// The largest element, if any.
    pub fn last(&self) -> Option<usize> {
        // Canonical: the last word, if any, is not zero.
        let w = *self.0.last()?;
        Some((self.0.len() - 1) * 64 + 63 - w.leading_zeros() as usize)
    }

    /// The words of the set, lowest elements first, without trailing zero words.
    pub fn words(&self) -> &[u64] {
        &self.0
    }
}

impl FromIterator<usize> for BitSet {
    fn from_iter<T: IntoIterator<Item = usize>>(iter: T) -> Self {
        let mut s = Self::new();
        for i in iter {
            s.insert(i);
        }
        s
    }
}

impl fmt::Debug for BitSet {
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
        assert_eq!(
            a.difference(&b).iter().collect::<Vec<_>>(),
            vec![1, 64, 511]
        );
        assert!(b.without(6).is_subset(&a));
        assert!(!b.is_subset(&a));
        assert_eq!(a.last(), Some(511));
        assert_eq!(b.last(), Some(300));
        assert_eq!(PosSet::new().last(), None);
        assert!(!a.contains(512));
        assert!(a.with(100_000).contains(100_000));
    }

    #[test]
    fn weighted_sums_are_those_of_the_elements() {
        let a: PosSet = [1, 5, 64, 300, 511, 2000].into_iter().collect();
        let b: PosSet = [5, 6, 300, 4000].into_iter().collect();
        let weight = |q: usize| (q as u64) * 3 + 1;
        let sum = |s: &PosSet| s.iter().map(weight).sum::<u64>();
        assert_eq!(a.sum_minus(&PosSet::new(), weight), sum(&a));
        assert_eq!(a.sum_minus(&b, weight), sum(&a.difference(&b)));
        assert_eq!(b.sum_minus(&a, weight), sum(&b.difference(&a)));
        assert_eq!(PosSet::new().sum_minus(&a, weight), 0);
    }

    #[test]
    fn first_n_fills_exactly_n_bits() {
        for n in [0, 1, 63, 64, 65, 128, 200, 256, 1000] {
            let s = ObjSet::first_n(n);
            assert_eq!(s.len(), n);
            assert_eq!(s.iter().last(), n.checked_sub(1));
        }
    }

    #[test]
    fn sets_are_canonical_whatever_their_history() {
        // A set that once held a large element equals (and hashes like) one that never did.
        let grown = BitSet::single(3).with(900).without(900);
        assert_eq!(grown, BitSet::single(3));
        let hash = |s: &BitSet| {
            use std::hash::{Hash, Hasher};
            let mut h = std::collections::hash_map::DefaultHasher::new();
            s.hash(&mut h);
            h.finish()
        };
        assert_eq!(hash(&grown), hash(&BitSet::single(3)));
        assert!(BitSet::new().is_empty() && grown.without(3).is_empty());
        // Sets of different widths combine as if padded with zeros.
        let wide = BitSet::single(700);
        assert!(!wide.intersects(&grown));
        let mut both = grown.clone();
        both.union_with(&wide);
        assert!(grown.is_subset(&both));
        assert!(!wide.is_subset(&grown));
        assert_eq!(wide.difference(&wide), BitSet::new());
        assert_eq!(both.difference(&wide), grown);
    }

    #[test]
    fn order_is_that_of_the_padded_words() {
        let small = BitSet::single(1);
        let big = BitSet::single(200);
        assert!(small < small.with(200));
        assert!(BitSet::new() < small);
        assert!(small.with(200) > big.with(0).without(0));
    }
}
