//! Connected parts of a region graph's open regions, flooded one at a time,
//! only when asked about, in buffers that are reused: a search that labels
//! parts at every step of a plan pays for the parts it looks at, not for the
//! whole graph.

use super::RegionGraph;

const NONE: u32 = u32::MAX;

/// The parts labelled so far, among the regions a filter keeps open. The
/// filter must be the same for every call between two [`Parts::clear`]s.
pub(crate) struct Parts {
    label: Vec<u32>,
    touched: Vec<u32>,
    stack: Vec<u32>,
    count: u32,
}

impl Parts {
    /// Buffers for a graph of `regions` regions, with no part labelled.
    pub(crate) fn new(regions: usize) -> Self {
        Parts {
            label: vec![NONE; regions],
            touched: Vec::new(),
            stack: Vec::new(),
            count: 0,
        }
    }

    /// Forgets every part (for another filter).
    pub(crate) fn clear(&mut self) {
        for &r in &self.touched {
            self.label[r as usize] = NONE;
        }
        self.touched.clear();
        self.count = 0;
    }

    /// The part of region `r` among the regions `open` keeps (numbered
    /// 0, 1, ... in the order they are first asked about), flooded now if it
    /// was not yet; `None` when `r` itself is closed.
    pub(crate) fn label(
        &mut self,
        graph: &RegionGraph,
        r: usize,
        open: impl Fn(usize) -> bool,
    ) -> Option<u32> {
        if self.label[r] != NONE {
            return Some(self.label[r]);
        }
        if !open(r) {
            return None;
        }
        let part = self.count;
        self.count += 1;
        self.label[r] = part;
        self.touched.push(r as u32);
        self.stack.push(r as u32);
        while let Some(r) = self.stack.pop() {
            for &nb in &graph.adjacency[r as usize] {
                if self.label[nb as usize] == NONE && open(nb as usize) {
                    self.label[nb as usize] = part;
                    self.touched.push(nb);
                    self.stack.push(nb);
                }
            }
        }
        Some(part)
    }

    /// The part of region `r`, if it was labelled since the last clear.
    pub(crate) fn of(&self, r: usize) -> Option<u32> {
        Some(self.label[r]).filter(|&l| l != NONE)
    }

    /// How many parts are labelled.
    pub(crate) fn count(&self) -> usize {
        self.count as usize
    }
}
