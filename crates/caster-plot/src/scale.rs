//! Axis ticks, tick labels, the colour scale and the page frame shared by
//! every figure.

use std::fmt::Write;

/// Figure width (px).
pub(crate) const W: f64 = 720.0;
/// Figure height (px).
pub(crate) const H: f64 = 440.0;
/// Left margin (px).
pub(crate) const ML: f64 = 80.0;
/// Right margin, legend or colour bar (px).
pub(crate) const MR: f64 = 200.0;
/// Top margin, title (px).
pub(crate) const MT: f64 = 40.0;
/// Bottom margin, x labels (px).
pub(crate) const MB: f64 = 60.0;
/// Ticks per axis never exceed this (a guard against a degenerate span).
const MAX_TICKS: usize = 20;

/// The plot area's width and height (px).
pub(crate) fn plot_area() -> (f64, f64) {
    (W - ML - MR, H - MT - MB)
}

/// Round tick values covering `[lo, hi]`: a step of 1, 2 or 5 times a power
/// of ten giving at most six intervals over the span, the ticks its
/// multiples inside the range (a value within rounding of zero is zero).
#[must_use]
pub fn nice_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let span = (hi - lo).abs().max(1e-300);
    let raw = span / 5.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| span / s <= 6.0)
        .unwrap_or(10.0 * mag);
    let mut t = (lo / step).ceil() * step;
    let mut out = Vec::new();
    while t <= hi + step * 1e-9 && out.len() < MAX_TICKS {
        out.push(if t.abs() < step * 1e-9 { 0.0 } else { t });
        t += step;
    }
    out
}

/// A tick label: at most six decimals, trailing zeros and a bare point
/// dropped, never `-0`.
#[must_use]
pub fn fmt_tick(v: f64) -> String {
    let s = format!("{v:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.').to_owned();
    if s == "-0" { "0".to_owned() } else { s }
}

/// A three-stop approximation of viridis at `f` in [0, 1], as RGB in 0..=255.
fn viridis_mix(f: f64) -> (f64, f64, f64) {
    let f = f.clamp(0.0, 1.0);
    let stops = [
        (68.0, 1.0, 84.0),
        (33.0, 145.0, 140.0),
        (253.0, 231.0, 37.0),
    ];
    let (a, b, t) = if f < 0.5 {
        (stops[0], stops[1], f * 2.0)
    } else {
        (stops[1], stops[2], (f - 0.5) * 2.0)
    };
    let mix = |p: f64, q: f64| p + (q - p) * t;
    (mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// The colour scale at `f` as a CSS colour.
pub(crate) fn viridis(f: f64) -> String {
    let (r, g, b) = viridis_mix(f);
    format!("rgb({r:.0},{g:.0},{b:.0})")
}

/// The heat maps' colour scale at `f` in [0, 1] (clamped; NaN gives the low
/// end), as 8-bit RGB: for viewers that colour the same data.
#[must_use]
pub fn viridis_rgb(f: f64) -> [u8; 3] {
    let (r, g, b) = viridis_mix(if f.is_nan() { 0.0 } else { f });
    // clamped to 0..=255 first, so the cast is exact
    [r, g, b].map(|x| x.round().clamp(0.0, 255.0) as u8)
}

/// The SVG header, white background and centred title shared by every figure.
pub(crate) fn open_svg(title: &str) -> String {
    let (pw, _) = plot_area();
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" viewBox="0 0 {W} {H}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(s, r#"<rect width="{W}" height="{H}" fill="white"/>"#);
    let _ = writeln!(
        s,
        r#"<text x="{}" y="22" font-size="15" text-anchor="middle">{}</text>"#,
        ML + pw / 2.0,
        esc(title)
    );
    s
}

/// Both axis labels, centred under and beside the plot area.
pub(crate) fn axis_labels(s: &mut String, x_label: &str, y_label: &str) {
    let (pw, ph) = plot_area();
    let _ = writeln!(
        s,
        r#"<text x="{}" y="{}" text-anchor="middle">{}</text>"#,
        ML + pw / 2.0,
        H - 18.0,
        esc(x_label)
    );
    let _ = writeln!(
        s,
        r#"<text x="18" y="{}" text-anchor="middle" transform="rotate(-90 18 {})">{}</text>"#,
        MT + ph / 2.0,
        MT + ph / 2.0,
        esc(y_label)
    );
}

/// Text escaped for SVG.
pub(crate) fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Ticks are equally spaced by 1, 2 or 5 × 10^k, inside the range, and
    /// at most six intervals cover it.
    fn assert_nice(lo: f64, hi: f64) {
        let t = nice_ticks(lo, hi);
        assert!(t.len() >= 2, "{lo}..{hi}: {t:?}");
        let step = t[1] - t[0];
        let mantissa = step / 10f64.powf(step.log10().floor());
        assert!(
            [1.0, 2.0, 5.0, 10.0]
                .iter()
                .any(|m| (mantissa - m).abs() < 1e-9),
            "{lo}..{hi}: step {step}"
        );
        for w in t.windows(2) {
            assert!(((w[1] - w[0]) - step).abs() <= 1e-9 * step.abs(), "{t:?}");
        }
        let slack = 1e-9 * step;
        assert!(t[0] >= lo - slack && *t.last().unwrap_or(&f64::NAN) <= hi + slack);
        assert!((hi - lo) / step <= 6.0 + 1e-9, "{lo}..{hi}: step {step}");
    }

    #[test]
    fn ticks_are_round_evenly_spaced_and_inside_the_range() {
        for (lo, hi) in [
            (0.0, 360.0),
            (0.0, 1.0),
            (-1.0, 1.0),
            (2.33, 16.0),
            (0.0, 0.001),
            (-12.5, 140.0),
            (1e5, 3e5),
        ] {
            assert_nice(lo, hi);
        }
    }

    #[test]
    fn a_full_turn_is_ticked_every_100_degrees() {
        // 360/5 = 72 per interval wanted; 50 would give 7.2 intervals (> 6), so 100.
        assert_eq!(nice_ticks(0.0, 360.0), vec![0.0, 100.0, 200.0, 300.0]);
    }

    #[test]
    fn a_tick_near_zero_is_exactly_zero_and_printed_without_a_sign() {
        let t = nice_ticks(-0.3, 0.3);
        assert!(t.contains(&0.0), "{t:?}");
        assert_eq!(fmt_tick(-0.0), "0");
        assert_eq!(fmt_tick(-1e-9), "0");
    }

    #[test]
    fn tick_labels_drop_trailing_zeros() {
        assert_eq!(fmt_tick(60.0), "60");
        assert_eq!(fmt_tick(0.25), "0.25");
        assert_eq!(fmt_tick(-2.5), "-2.5");
        assert_eq!(fmt_tick(1.0 / 3.0), "0.333333");
    }

    #[test]
    fn a_degenerate_span_gives_a_bounded_tick_list() {
        assert!(nice_ticks(1.0, 1.0).len() <= MAX_TICKS);
        assert!(nice_ticks(0.0, f64::MIN_POSITIVE).len() <= MAX_TICKS);
    }

    #[test]
    fn the_colour_scale_runs_from_viridis_purple_to_yellow_and_clamps() {
        assert_eq!(viridis_rgb(0.0), [68, 1, 84]);
        assert_eq!(viridis_rgb(0.5), [33, 145, 140]);
        assert_eq!(viridis_rgb(1.0), [253, 231, 37]);
        assert_eq!(viridis_rgb(-3.0), viridis_rgb(0.0));
        assert_eq!(viridis_rgb(7.0), viridis_rgb(1.0));
        assert_eq!(viridis_rgb(f64::NAN), viridis_rgb(0.0));
        assert_eq!(viridis(1.0), "rgb(253,231,37)");
    }

    #[test]
    fn text_is_escaped() {
        assert_eq!(esc("a<b & c>d"), "a&lt;b &amp; c&gt;d");
    }
}
