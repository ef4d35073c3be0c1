//! Shards: whole groups of points that share a robot at rest, dealt out in turn.

use serde::Serialize;

use crate::SweepError;

/// A part of a sweep. Points come in groups that share a robot at rest
/// ([`crate::SweepPlan::group_size`] consecutive points); shard `K` of `N` holds the
/// groups with `group % N == K − 1`, so no robot at rest is split between
/// shards.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Shard {
    /// 1-based shard number.
    pub number: u64,
    /// Number of shards.
    pub count: u64,
}

impl Shard {
    /// The whole sweep.
    pub const WHOLE: Self = Self {
        number: 1,
        count: 1,
    };

    /// Whether group `group` belongs to this shard.
    #[must_use]
    pub fn contains_group(&self, group: u64) -> bool {
        group % self.count == self.number - 1
    }

    /// How many of `groups` groups belong to this shard.
    #[must_use]
    pub fn groups(&self, groups: u64) -> u64 {
        let k = self.number - 1;
        if groups > k {
            (groups - k).div_ceil(self.count)
        } else {
            0
        }
    }

    /// The `j`-th group of this shard.
    #[must_use]
    pub fn group(&self, j: u64) -> u64 {
        j * self.count + self.number - 1
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.number, self.count)
    }
}

impl std::str::FromStr for Shard {
    type Err = SweepError;

    fn from_str(s: &str) -> Result<Self, SweepError> {
        let bad = || {
            SweepError::Input(format!(
                "expected a shard as K/N with 1 <= K <= N (e.g. 2/8), got `{s}`"
            ))
        };
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let number: u64 = k.trim().parse().map_err(|_| bad())?;
        let count: u64 = n.trim().parse().map_err(|_| bad())?;
        if number == 0 || count == 0 || number > count {
            return Err(bad());
        }
        Ok(Self { number, count })
    }
}
