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

/// The environment variables [`Shard::from_scheduler`] reads, in order.
pub const SCHEDULER_VARIABLES: &str = "SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_MIN, SLURM_ARRAY_TASK_MAX, SLURM_ARRAY_TASK_COUNT (a Slurm job array), or JOB_COMPLETION_INDEX with CASTER_SHARD_COUNT (a Kubernetes indexed Job)";

impl Shard {
    /// The shard a scheduler's array task is (`--shard auto`), from its
    /// environment as `var` reads it:
    /// - a Slurm job array (`sbatch --array=A-B`, any first index, step 1):
    ///   task `SLURM_ARRAY_TASK_ID` is shard `ID − MIN + 1` of
    ///   `SLURM_ARRAY_TASK_COUNT`;
    /// - a Kubernetes indexed Job: `JOB_COMPLETION_INDEX` (0-based) is shard
    ///   `index + 1` of `CASTER_SHARD_COUNT` (Kubernetes does not put the
    ///   completion count in the environment: set it to `spec.completions`).
    ///
    /// # Errors
    /// [`SweepError::Input`] naming the variable that is missing or wrong.
    pub fn from_scheduler(var: impl Fn(&str) -> Option<String>) -> Result<Self, SweepError> {
        let number = |name: &str| whole(name, var(name));
        if let Some(id) = number("SLURM_ARRAY_TASK_ID")? {
            return Self::from_slurm_array(id, &number);
        }
        if let Some(index) = number("JOB_COMPLETION_INDEX")? {
            return Self::from_completion_index(index, number("CASTER_SHARD_COUNT")?);
        }
        Err(SweepError::Input(format!(
            "--shard auto: no scheduler array in the environment: expected {SCHEDULER_VARIABLES}"
        )))
    }

    /// Task `id` of a Slurm job array with step 1.
    fn from_slurm_array(
        id: u64,
        number: &dyn Fn(&str) -> Result<Option<u64>, SweepError>,
    ) -> Result<Self, SweepError> {
        let need = |name: &str| {
            number(name)?.ok_or_else(|| {
                SweepError::Input(format!(
                    "--shard auto: {name} is not set (a Slurm job array sets it)"
                ))
            })
        };
        let (min, max, count) = (
            need("SLURM_ARRAY_TASK_MIN")?,
            need("SLURM_ARRAY_TASK_MAX")?,
            need("SLURM_ARRAY_TASK_COUNT")?,
        );
        if count == 0 || max < min || max - min + 1 != count || !(min..=max).contains(&id) {
            return Err(SweepError::Input(format!(
                "--shard auto: the job array {min}-{max} with {count} tasks (task {id}) is not a range with step 1: submit it as --array=1-N"
            )));
        }
        Ok(Self {
            number: id - min + 1,
            count,
        })
    }

    /// Completion `index` (0-based) of a Kubernetes indexed Job of `count`.
    fn from_completion_index(index: u64, count: Option<u64>) -> Result<Self, SweepError> {
        let count = count.ok_or_else(|| {
            SweepError::Input(
                "--shard auto: JOB_COMPLETION_INDEX is set but CASTER_SHARD_COUNT is not: set it to the Job's spec.completions".to_owned(),
            )
        })?;
        if index >= count {
            return Err(SweepError::Input(format!(
                "--shard auto: JOB_COMPLETION_INDEX = {index} is not below CASTER_SHARD_COUNT = {count}"
            )));
        }
        Ok(Self {
            number: index + 1,
            count,
        })
    }
}

/// An environment variable's value as a whole number, if it is set.
fn whole(name: &str, value: Option<String>) -> Result<Option<u64>, SweepError> {
    value
        .map(|v| {
            v.trim().parse::<u64>().map_err(|_| {
                SweepError::Input(format!(
                    "--shard auto: {name} = `{v}`: expected a whole number >= 0"
                ))
            })
        })
        .transpose()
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

#[cfg(test)]
mod tests {
    use super::*;

    fn env<'a>(vars: &'a [(&'a str, &'a str)]) -> impl Fn(&str) -> Option<String> + 'a {
        move |name| {
            vars.iter()
                .find(|(k, _)| *k == name)
                .map(|(_, v)| (*v).to_owned())
        }
    }

    fn slurm(id: &str, min: &str, max: &str, count: &str) -> Result<Shard, SweepError> {
        Shard::from_scheduler(env(&[
            ("SLURM_ARRAY_TASK_ID", id),
            ("SLURM_ARRAY_TASK_MIN", min),
            ("SLURM_ARRAY_TASK_MAX", max),
            ("SLURM_ARRAY_TASK_COUNT", count),
        ]))
    }

    #[test]
    fn a_slurm_array_task_is_its_shard_whatever_the_first_index() {
        assert_eq!(
            slurm("3", "1", "4", "4").unwrap(),
            Shard {
                number: 3,
                count: 4
            }
        );
        assert_eq!(
            slurm("0", "0", "7", "8").unwrap(),
            Shard {
                number: 1,
                count: 8
            }
        );
        assert_eq!(
            slurm("7", "0", "7", "8").unwrap(),
            Shard {
                number: 8,
                count: 8
            }
        );
    }

    #[test]
    fn a_stepped_or_inconsistent_array_is_refused() {
        // --array=0-6:2 has 4 tasks over 0..=6
        assert!(slurm("2", "0", "6", "4").is_err());
        assert!(slurm("9", "1", "4", "4").is_err());
        assert!(
            slurm("x", "1", "4", "4")
                .unwrap_err()
                .to_string()
                .contains("SLURM_ARRAY_TASK_ID = `x`")
        );
        let partial = Shard::from_scheduler(env(&[("SLURM_ARRAY_TASK_ID", "1")]));
        assert!(
            partial
                .unwrap_err()
                .to_string()
                .contains("SLURM_ARRAY_TASK_MIN")
        );
    }

    #[test]
    fn a_kubernetes_completion_index_is_its_shard_of_the_count_given() {
        let s = Shard::from_scheduler(env(&[
            ("JOB_COMPLETION_INDEX", "0"),
            ("CASTER_SHARD_COUNT", "3"),
        ]));
        assert_eq!(
            s.unwrap(),
            Shard {
                number: 1,
                count: 3
            }
        );
        let no_count = Shard::from_scheduler(env(&[("JOB_COMPLETION_INDEX", "0")]));
        assert!(
            no_count
                .unwrap_err()
                .to_string()
                .contains("CASTER_SHARD_COUNT")
        );
        let over = Shard::from_scheduler(env(&[
            ("JOB_COMPLETION_INDEX", "3"),
            ("CASTER_SHARD_COUNT", "3"),
        ]));
        assert!(over.is_err());
    }

    #[test]
    fn no_scheduler_says_which_variables_it_reads() {
        let e = Shard::from_scheduler(|_| None).unwrap_err().to_string();
        assert!(
            e.contains("SLURM_ARRAY_TASK_ID") && e.contains("JOB_COMPLETION_INDEX"),
            "{e}"
        );
    }
}
