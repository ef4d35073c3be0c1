//! The two halves of a set of scenes that `caster tune` tunes on and holds
//! out, so that a measured subject's best configuration is scored on
//! scenes its search never saw (`docs/engines.md`, "Defaults and best").
//!
//! The halves split the scenes by *family*: a scene's id without its
//! bounce (`-plastic`, `-harness`, `-engine`), so that the same impact
//! under another bounce is never on the other side. Families are taken in
//! name order and dealt alternately, the first to the tuning half.

/// Which half of the scenes a scene is in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Half {
    /// The scenes the search is scored on.
    Tune,
    /// The scenes it never sees.
    HeldOut,
}

/// The bounce suffixes a family leaves out.
const BOUNCES: [&str; 3] = ["-plastic", "-harness", "-engine"];

/// A scene's family: its id without its bounce suffix.
#[must_use]
pub fn family(id: &str) -> &str {
    BOUNCES
        .iter()
        .find_map(|b| id.strip_suffix(b))
        .unwrap_or(id)
}

/// The families of `ids`, in name order, each once.
fn families<'a>(ids: impl IntoIterator<Item = &'a str>) -> Vec<&'a str> {
    let mut f: Vec<&str> = ids.into_iter().map(family).collect();
    f.sort_unstable();
    f.dedup();
    f
}

/// Each of `ids`' half, in order: their families in name order, dealt
/// alternately.
#[must_use]
pub fn halves_of(ids: &[&str]) -> Vec<Half> {
    let fam = families(ids.iter().copied());
    ids.iter()
        .map(|id| match fam.binary_search(&family(id)) {
            Ok(k) if k % 2 == 1 => Half::HeldOut,
            _ => Half::Tune,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_family_leaves_out_only_the_bounce() {
        assert_eq!(family("fig08-headon-plastic"), "fig08-headon");
        assert_eq!(
            family("freeroot-mu100-fig08-headon-engine"),
            "freeroot-mu100-fig08-headon"
        );
        assert_eq!(family("nearsingular"), "nearsingular");
    }

    #[test]
    fn halves_deal_families_alternately_and_never_split_one() {
        let ids = [
            "a-x-plastic",
            "a-x-engine",
            "b-plastic",
            "c-harness",
            "c-engine",
            "d-plastic",
        ];
        assert_eq!(
            halves_of(&ids),
            [
                Half::Tune,
                Half::Tune,
                Half::HeldOut,
                Half::Tune,
                Half::Tune,
                Half::HeldOut
            ]
        );
    }
}
