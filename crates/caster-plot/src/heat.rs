//! Heat maps with a colour bar.

use std::fmt::Write;

use crate::scale::{
    ML, MR, MT, W, axis_labels, esc, fmt_tick, nice_ticks, open_svg, plot_area, viridis,
};

/// Labelled steps of the colour bar (eleven labels, ten swatches).
const BAR_STEPS: u32 = 10;

/// The colour scale of a heat map: the finite data's range, or `[0, 1]` if
/// there is none; a flat field gets a span of 1e-12.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ColourBar {
    /// The value at the bottom of the bar (darkest colour).
    pub lo: f64,
    /// The value at the top (brightest colour).
    pub hi: f64,
}

impl ColourBar {
    /// The scale of `values`.
    #[must_use]
    pub fn of(values: &[Vec<f64>]) -> Self {
        let finite = values.iter().flatten().copied().filter(|v| v.is_finite());
        let (lo, hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
        if lo.is_finite() {
            Self {
                lo,
                hi: hi.max(lo + 1e-12),
            }
        } else {
            Self { lo: 0.0, hi: 1.0 }
        }
    }

    /// Where `v` lies on the bar, 0 at `lo` to 1 at `hi`.
    #[must_use]
    pub fn fraction(&self, v: f64) -> f64 {
        (v - self.lo) / (self.hi - self.lo)
    }

    /// The values printed beside the bar, bottom to top, rounded to 0.01.
    #[must_use]
    pub fn labels(&self) -> Vec<f64> {
        (0..=BAR_STEPS)
            .map(|k| {
                let f = f64::from(k) / f64::from(BAR_STEPS);
                ((self.lo + f * (self.hi - self.lo)) * 100.0).round() / 100.0
            })
            .collect()
    }
}

/// A heat map of `values[row][col]` (rows along y) with a colour bar.
#[must_use]
pub fn heat_map(
    title: &str,
    x_label: &str,
    y_label: &str,
    x_range: (f64, f64),
    y_range: (f64, f64),
    values: &[Vec<f64>],
    value_label: &str,
) -> String {
    let bar = ColourBar::of(values);
    let (pw, ph) = plot_area();
    let mut s = open_svg(title);
    cells(&mut s, values, &bar);
    let _ = writeln!(
        s,
        r##"<rect x="{ML}" y="{MT}" width="{pw}" height="{ph}" fill="none" stroke="#444"/>"##
    );
    for t in nice_ticks(x_range.0, x_range.1) {
        let x = ML + (t - x_range.0) / (x_range.1 - x_range.0) * pw;
        let _ = writeln!(
            s,
            r#"<text x="{x:.2}" y="{:.2}" text-anchor="middle">{}</text>"#,
            MT + ph + 16.0,
            fmt_tick(t)
        );
    }
    for t in nice_ticks(y_range.0, y_range.1) {
        let y = MT + ph - (t - y_range.0) / (y_range.1 - y_range.0) * ph;
        let _ = writeln!(
            s,
            r#"<text x="{:.2}" y="{:.2}" text-anchor="end">{}</text>"#,
            ML - 6.0,
            y + 4.0,
            fmt_tick(t)
        );
    }
    axis_labels(&mut s, x_label, y_label);
    colour_bar(&mut s, &bar, value_label);
    s.push_str("</svg>\n");
    s
}

/// One rectangle per value; a non-finite value is magenta.
fn cells(s: &mut String, values: &[Vec<f64>], bar: &ColourBar) {
    let (pw, ph) = plot_area();
    let rows = values.len().max(1);
    let cols = values.first().map_or(1, Vec::len).max(1);
    let (cw, chh) = (pw / cols as f64, ph / rows as f64);
    for (r, row) in values.iter().enumerate() {
        for (c, v) in row.iter().enumerate() {
            let color = if v.is_finite() {
                viridis(bar.fraction(*v))
            } else {
                "rgb(255,0,255)".to_owned()
            };
            let (x, y) = (ML + c as f64 * cw, MT + ph - (r as f64 + 1.0) * chh);
            let _ = writeln!(
                s,
                r#"<rect x="{x:.2}" y="{y:.2}" width="{:.2}" height="{:.2}" fill="{color}"/>"#,
                cw + 0.3,
                chh + 0.3
            );
        }
    }
}

/// Ten swatches between eleven labels, each swatch its band's middle colour.
fn colour_bar(s: &mut String, bar: &ColourBar, value_label: &str) {
    let (_, ph) = plot_area();
    let steps = f64::from(BAR_STEPS);
    for (k, label) in (0..=BAR_STEPS).zip(bar.labels()) {
        let f = f64::from(k) / steps;
        let y = MT + ph - f * ph;
        if k < BAR_STEPS {
            let _ = writeln!(
                s,
                r#"<rect x="{}" y="{:.2}" width="16" height="{:.2}" fill="{}"/>"#,
                W - MR + 20.0,
                y - ph / steps,
                ph / steps + 0.5,
                viridis(f + 0.5 / steps)
            );
        }
        let _ = writeln!(
            s,
            r#"<text x="{}" y="{:.2}">{}</text>"#,
            W - MR + 42.0,
            y + 4.0,
            fmt_tick(label)
        );
    }
    let _ = writeln!(
        s,
        r#"<text x="{}" y="{}">{}</text>"#,
        W - MR + 20.0,
        MT - 8.0,
        esc(value_label)
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The bug of stop 10: the bar's labels must span the data, not
    /// something else.
    #[test]
    fn the_colour_bar_labels_span_the_data_from_its_minimum_to_its_maximum() {
        let data = vec![vec![2.33, 5.0], vec![f64::NAN, 16.0]];
        let bar = ColourBar::of(&data);
        assert_eq!((bar.lo, bar.hi), (2.33, 16.0));
        let labels = bar.labels();
        assert_eq!(labels.len(), 11);
        assert_eq!(labels[0], 2.33);
        assert_eq!(labels[10], 16.0);
        assert!(labels.windows(2).all(|w| w[0] < w[1]));
        let svg = heat_map("t", "x", "y", (0.0, 1.0), (0.0, 1.0), &data, "v");
        assert!(svg.contains(">2.33</text>") && svg.contains(">16</text>"));
    }

    #[test]
    fn the_lowest_cell_is_the_darkest_colour_and_the_highest_the_brightest() {
        let data = vec![vec![0.0, 1.0, 4.0]];
        let svg = heat_map("t", "x", "y", (0.0, 3.0), (0.0, 1.0), &data, "v");
        let fills: Vec<&str> = svg
            .lines()
            .filter(|l| {
                l.starts_with("<rect x=") && l.contains("height") && !l.contains("width=\"16\"")
            })
            .filter_map(|l| l.split("fill=\"").nth(1)?.split('"').next())
            .collect();
        assert_eq!(fills[0], "rgb(68,1,84)");
        assert_eq!(fills[2], "rgb(253,231,37)");
    }

    #[test]
    fn a_non_finite_cell_is_magenta_and_does_not_move_the_scale() {
        let data = vec![vec![1.0, f64::INFINITY, 3.0]];
        assert_eq!(ColourBar::of(&data), ColourBar { lo: 1.0, hi: 3.0 });
        let svg = heat_map("t", "x", "y", (0.0, 3.0), (0.0, 1.0), &data, "v");
        assert!(svg.contains("rgb(255,0,255)"));
    }

    #[test]
    fn an_empty_or_flat_field_still_has_an_increasing_scale() {
        assert_eq!(ColourBar::of(&[]), ColourBar { lo: 0.0, hi: 1.0 });
        let flat = ColourBar::of(&[vec![2.0, 2.0]]);
        assert!(flat.hi > flat.lo);
    }

    #[test]
    fn the_bar_has_ten_swatches() {
        let svg = heat_map(
            "t",
            "x",
            "y",
            (0.0, 1.0),
            (0.0, 1.0),
            &[vec![0.0, 1.0]],
            "v",
        );
        assert_eq!(svg.matches("width=\"16\"").count(), 10);
    }
}
