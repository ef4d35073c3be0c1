//! An axis resolved for the sample kind: the values a grid takes, or the
//! range a random sample draws from; its heat-map bins.

use serde::Serialize;

use crate::RANDOM_BINS;

/// An axis resolved for the sample kind.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Axis {
    /// Values (a grid's, or a random sample's choices).
    Values(Vec<f64>),
    /// Uniform in `[from, to]` (random samples).
    Uniform {
        /// Lower end.
        from: f64,
        /// Upper end.
        to: f64,
    },
}

impl Axis {
    /// Whether the axis takes more than one value.
    #[must_use]
    pub fn varies(&self) -> bool {
        match self {
            Self::Values(v) => v.len() > 1,
            Self::Uniform { from, to } => from != to,
        }
    }

    /// The smallest and largest value a point can take.
    #[must_use]
    pub fn extent(&self) -> (f64, f64) {
        match self {
            Self::Values(v) => (
                v.iter().copied().fold(f64::INFINITY, f64::min),
                v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            ),
            Self::Uniform { from, to } => (*from, *to),
        }
    }

    /// Number of heat-map bins.
    #[must_use]
    pub fn bins(&self) -> usize {
        match self {
            Self::Values(v) => v.len(),
            Self::Uniform { .. } => RANDOM_BINS,
        }
    }

    /// The bin of a value of this axis.
    #[must_use]
    pub fn bin(&self, value: f64) -> Option<usize> {
        match self {
            Self::Values(v) => v.iter().position(|x| x.to_bits() == value.to_bits()),
            Self::Uniform { from, to } => {
                if to == from {
                    return Some(0);
                }
                let t = (value - from) / (to - from);
                // clamped to 0..RANDOM_BINS first, so the cast is exact
                let b = (t * RANDOM_BINS as f64)
                    .floor()
                    .clamp(0.0, (RANDOM_BINS - 1) as f64) as usize;
                Some(b)
            }
        }
    }

    /// The range the bins cover, for plot ticks: cell centres at the values.
    #[must_use]
    pub fn plot_range(&self) -> (f64, f64) {
        match self {
            Self::Values(v) => {
                let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
                let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                let half = if v.len() > 1 {
                    0.5 * (hi - lo) / (v.len() - 1) as f64
                } else {
                    0.5
                };
                (lo - half, hi + half)
            }
            Self::Uniform { from, to } => (*from, *to),
        }
    }
}
