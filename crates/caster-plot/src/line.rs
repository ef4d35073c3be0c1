//! Line plots and polar curves.

use std::fmt::Write;

use crate::scale::{ML, MR, MT, W, axis_labels, esc, fmt_tick, nice_ticks, open_svg, plot_area};

/// One line of a plot.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend text.
    pub name: String,
    /// Points.
    pub points: Vec<(f64, f64)>,
    /// CSS colour.
    pub color: &'static str,
    /// Draw markers instead of a line.
    pub markers: bool,
}

/// A line plot.
#[derive(Debug, Clone)]
pub struct Plot {
    /// Title.
    pub title: String,
    /// x-axis label.
    pub x_label: String,
    /// y-axis label.
    pub y_label: String,
    /// The lines.
    pub series: Vec<Series>,
    /// Same scale on both axes (polar curves).
    pub equal_aspect: bool,
}

/// The data range `(x0, x1, y0, y1)` a plot shows.
type Bounds = (f64, f64, f64, f64);

impl Plot {
    /// The data range: every finite point, y padded by 5 % (a flat line by
    /// ±1), widened on one axis to equal scales if asked; `(0, 1)²` if there
    /// are no finite points.
    fn bounds(&self) -> Bounds {
        let pts = self
            .series
            .iter()
            .flat_map(|s| s.points.iter().copied())
            .filter(|(x, y)| x.is_finite() && y.is_finite());
        let (mut x0, mut x1, mut y0, mut y1) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        for (x, y) in pts {
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
        if !x0.is_finite() {
            (x0, x1, y0, y1) = (0.0, 1.0, 0.0, 1.0);
        }
        if (y1 - y0).abs() < 1e-12 {
            y0 -= 1.0;
            y1 += 1.0;
        }
        let pad = 0.05 * (y1 - y0);
        y0 -= pad;
        y1 += pad;
        if self.equal_aspect {
            let (pw, ph) = plot_area();
            let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
            let half = ((x1 - x0) / pw).max((y1 - y0) / ph) / 2.0 * 1.05;
            (x0, x1, y0, y1) = (
                cx - half * pw,
                cx + half * pw,
                cy - half * ph,
                cy + half * ph,
            );
        }
        (x0, x1, y0, y1)
    }

    /// Render to SVG text.
    #[must_use]
    pub fn to_svg(&self) -> String {
        let (x0, x1, y0, y1) = self.bounds();
        let (pw, ph) = plot_area();
        let sx = |x: f64| ML + (x - x0) / (x1 - x0) * pw;
        let sy = |y: f64| MT + ph - (y - y0) / (y1 - y0) * ph;
        let mut s = open_svg(&self.title);
        let _ = writeln!(
            s,
            r##"<rect x="{ML}" y="{MT}" width="{pw}" height="{ph}" fill="none" stroke="#444"/>"##
        );
        for t in nice_ticks(x0, x1) {
            let x = sx(t);
            let _ = writeln!(
                s,
                r##"<line x1="{x:.2}" y1="{MT}" x2="{x:.2}" y2="{:.2}" stroke="#eee"/><text x="{x:.2}" y="{:.2}" text-anchor="middle">{}</text>"##,
                MT + ph,
                MT + ph + 16.0,
                fmt_tick(t)
            );
        }
        for t in nice_ticks(y0, y1) {
            let y = sy(t);
            let _ = writeln!(
                s,
                r##"<line x1="{ML}" y1="{y:.2}" x2="{:.2}" y2="{y:.2}" stroke="#eee"/><text x="{:.2}" y="{:.2}" text-anchor="end">{}</text>"##,
                ML + pw,
                ML - 6.0,
                y + 4.0,
                fmt_tick(t)
            );
        }
        axis_labels(&mut s, &self.x_label, &self.y_label);
        for (k, ser) in self.series.iter().enumerate() {
            draw_series(&mut s, ser, &sx, &sy);
            let ly = MT + 10.0 + 18.0 * k as f64;
            let _ = writeln!(
                s,
                r#"<rect x="{}" y="{}" width="14" height="4" fill="{}"/><text x="{}" y="{}">{}</text>"#,
                W - MR + 14.0,
                ly - 4.0,
                ser.color,
                W - MR + 34.0,
                ly + 2.0,
                esc(&ser.name)
            );
        }
        s.push_str("</svg>\n");
        s
    }
}

/// One series as markers or a polyline, in page coordinates.
fn draw_series(s: &mut String, ser: &Series, sx: &dyn Fn(f64) -> f64, sy: &dyn Fn(f64) -> f64) {
    if ser.markers {
        for (x, y) in &ser.points {
            let _ = writeln!(
                s,
                r#"<circle cx="{:.2}" cy="{:.2}" r="3" fill="{}"/>"#,
                sx(*x),
                sy(*y),
                ser.color
            );
        }
    } else {
        let d: Vec<String> = ser
            .points
            .iter()
            .map(|(x, y)| format!("{:.2},{:.2}", sx(*x), sy(*y)))
            .collect();
        let _ = writeln!(
            s,
            r#"<polyline fill="none" stroke="{}" stroke-width="1.6" points="{}"/>"#,
            ser.color,
            d.join(" ")
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plot(points: Vec<(f64, f64)>, equal_aspect: bool) -> Plot {
        Plot {
            title: "t".into(),
            x_label: "x".into(),
            y_label: "y".into(),
            series: vec![Series {
                name: "s".into(),
                points,
                color: "red",
                markers: false,
            }],
            equal_aspect,
        }
    }

    #[test]
    fn the_range_covers_the_data_with_five_percent_padding_in_y() {
        let (x0, x1, y0, y1) = plot(vec![(0.0, 0.0), (2.0, 10.0)], false).bounds();
        assert_eq!((x0, x1), (0.0, 2.0));
        assert!((y0 + 0.5).abs() < 1e-12 && (y1 - 10.5).abs() < 1e-12);
    }

    #[test]
    fn non_finite_points_are_left_out_of_the_range() {
        let (x0, x1, _, y1) = plot(
            vec![
                (0.0, 0.0),
                (1.0, f64::NAN),
                (f64::INFINITY, 3.0),
                (2.0, 1.0),
            ],
            false,
        )
        .bounds();
        assert_eq!((x0, x1), (0.0, 2.0));
        assert!(y1 < 1.1);
    }

    #[test]
    fn equal_aspect_gives_both_axes_the_same_scale() {
        let (x0, x1, y0, y1) = plot(vec![(-1.0, -1.0), (1.0, 1.0)], true).bounds();
        let (pw, ph) = plot_area();
        assert!(((x1 - x0) / pw - (y1 - y0) / ph).abs() < 1e-12);
    }

    #[test]
    fn a_point_lands_where_its_value_says() {
        // x = 1 of 0..2 is the middle of the plot area
        let svg = plot(vec![(0.0, 0.0), (1.0, 5.0), (2.0, 10.0)], false).to_svg();
        let (pw, _) = plot_area();
        assert!(svg.contains(&format!("{:.2},", ML + pw / 2.0)), "{svg}");
    }
}
