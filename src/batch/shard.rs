//! `--shard I/N`: which units one process computes.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use super::error::BatchError;

/// Shard `index` of `count` (0-based): the units whose position in the experiment's canonical
/// order is `index` modulo `count`.
///
/// Round-robin rather than contiguous blocks: the canonical order groups similar units (all
/// runs of one optimiser, all blocks of one cell), so striding spreads the expensive and the
/// cheap ones over every shard.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Shard {
    /// This shard, `0 ≤ index < count`.
    pub index: usize,
    /// How many shards the units are split into.
    pub count: usize,
}

impl Shard {
    /// The whole experiment in one process.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// Whether this shard owns the unit at position `position` of the canonical order.
    pub fn owns(self, position: usize) -> bool {
        position % self.count == self.index
    }

    /// The items of `units` (in canonical order) this shard owns.
    pub fn select<T>(self, units: &[T]) -> Vec<&T> {
        units.iter().enumerate().filter(|(k, _)| self.owns(*k)).map(|(_, u)| u).collect()
    }

    /// The tag in unit file names: `shard-I-of-N`.
    pub fn tag(self) -> String {
        format!("shard-{}-of-{}", self.index, self.count)
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl FromStr for Shard {
    type Err = BatchError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = |why| BatchError::BadShard { given: s.to_owned(), why };
        let (i, n) = s.split_once('/').ok_or_else(|| bad("no `/`"))?;
        let number = |t: &str| t.trim().parse::<usize>().map_err(|_| bad("I and N must be whole numbers"));
        let (index, count) = (number(i)?, number(n)?);
        if count == 0 {
            return Err(bad("N must be at least 1"));
        }
        if index >= count {
            return Err(bad("I must be less than N (I counts from 0)"));
        }
        Ok(Shard { index, count })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_and_rejects_with_the_reason() {
        assert_eq!("2/5".parse::<Shard>().unwrap(), Shard { index: 2, count: 5 });
        assert_eq!("0/1".parse::<Shard>().unwrap(), Shard::ALL);
        for (s, why) in [
            ("5/5", "less than N"),
            ("7/3", "less than N"),
            ("0/0", "at least 1"),
            ("x/4", "whole numbers"),
            ("1/y", "whole numbers"),
            ("-1/4", "whole numbers"),
            ("3", "no `/`"),
            ("1/2/3", "whole numbers"),
            ("", "no `/`"),
        ] {
            let e = s.parse::<Shard>().unwrap_err().to_string();
            assert!(e.contains(why) && e.contains(&format!("`{s}`")), "{s}: {e}");
        }
    }

    #[test]
    fn every_unit_has_exactly_one_shard() {
        let units: Vec<usize> = (0..23).collect();
        for count in 1..=30 {
            let mut seen = vec![0; units.len()];
            for index in 0..count {
                for &u in (Shard { index, count }).select(&units) {
                    seen[u] += 1;
                }
            }
            assert!(seen.iter().all(|&n| n == 1), "N = {count}: {seen:?}");
        }
        // Striding: shard 1 of 4 takes positions 1, 5, 9, …
        assert_eq!(Shard { index: 1, count: 4 }.select(&units)[..3], [&1, &5, &9]);
    }
}
