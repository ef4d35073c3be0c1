//! The little XML both writers need: numbers that read back exactly,
//! attribute lists, and comments that cannot close early.

use std::fmt::Write as _;

/// A number as the shortest text that reads back as the same `f64` (Rust's
/// `Display` never uses an exponent, which every XML consumer reads); `-0`
/// is written `0`.
pub(crate) fn num(x: f64) -> String {
    if x == 0.0 {
        "0".to_owned()
    } else {
        format!("{x}")
    }
}

/// Three numbers separated by spaces, as URDF's `xyz` and MJCF's `pos`.
pub(crate) fn vec3(v: [f64; 3]) -> String {
    format!("{} {} {}", num(v[0]), num(v[1]), num(v[2]))
}

/// An XML comment holding `text`: `--` (which would end it) is broken up.
pub(crate) fn comment(out: &mut String, indent: &str, text: &str) {
    let mut safe = text.to_owned();
    while safe.contains("--") {
        safe = safe.replace("--", "- -");
    }
    for line in safe.lines() {
        let _ = writeln!(out, "{indent}<!-- {line} -->");
    }
}

/// `name` is made of letters, digits and `_` only (the writers' own names):
/// no attribute value needs escaping.
pub(crate) fn checked_name(name: &str) -> &str {
    debug_assert!(
        name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_'),
        "{name}"
    );
    name
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_read_back_bit_for_bit() {
        for x in [0.1, 1e-5, 2.5e-7, 123_456.789, -0.0, 1.0 / 3.0, 6.02e23] {
            let text = num(x);
            assert!(!text.contains('e'), "{text}");
            let back: f64 = text.parse().expect("a number");
            assert_eq!(back.to_bits(), (x + 0.0).to_bits(), "{x} → {text}");
        }
    }

    #[test]
    fn a_comment_cannot_close_early() {
        let mut out = String::new();
        comment(&mut out, "", "a --> b ---");
        assert_eq!(out, "<!-- a - -> b - - - -->\n");
    }
}
