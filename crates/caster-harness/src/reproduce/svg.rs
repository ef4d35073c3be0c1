//! Minimal, dependency-free SVG plots (line plots, polar curves, heat maps):
//! deterministic text files that browsers and GitHub render.

use std::fmt::Write;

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

const W: f64 = 720.0;
const H: f64 = 440.0;
const ML: f64 = 80.0;
const MR: f64 = 200.0;
const MT: f64 = 40.0;
const MB: f64 = 60.0;

fn nice_ticks(lo: f64, hi: f64) -> Vec<f64> {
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
    while t <= hi + step * 1e-9 && out.len() < 20 {
        out.push(if t.abs() < step * 1e-9 { 0.0 } else { t });
        t += step;
    }
    out
}

fn fmt_tick(v: f64) -> String {
    let s = format!("{v:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.').to_owned();
    if s == "-0" { "0".to_owned() } else { s }
}

impl Plot {
    /// Render to SVG text.
    #[must_use]
    pub fn to_svg(&self) -> String {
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
        let (pw, ph) = (W - ML - MR, H - MT - MB);
        if self.equal_aspect {
            let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
            let half = ((x1 - x0) / pw).max((y1 - y0) / ph) / 2.0 * 1.05;
            (x0, x1, y0, y1) = (
                cx - half * pw,
                cx + half * pw,
                cy - half * ph,
                cy + half * ph,
            );
        }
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
        let _ = writeln!(
            s,
            r#"<text x="{}" y="{}" text-anchor="middle">{}</text>"#,
            ML + pw / 2.0,
            H - 18.0,
            esc(&self.x_label)
        );
        let _ = writeln!(
            s,
            r#"<text x="18" y="{}" text-anchor="middle" transform="rotate(-90 18 {})">{}</text>"#,
            MT + ph / 2.0,
            MT + ph / 2.0,
            esc(&self.y_label)
        );
        for (k, ser) in self.series.iter().enumerate() {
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
            #[allow(clippy::cast_precision_loss)]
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
    let rows = values.len().max(1);
    let cols = values.first().map_or(1, Vec::len).max(1);
    let finite = values.iter().flatten().copied().filter(|v| v.is_finite());
    let (lo, hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    let (lo, hi) = if lo.is_finite() {
        (lo, hi.max(lo + 1e-12))
    } else {
        (0.0, 1.0)
    };
    let (pw, ph) = (W - ML - MR, H - MT - MB);
    #[allow(clippy::cast_precision_loss)]
    let (cw, chh) = (pw / cols as f64, ph / rows as f64);
    let mut s = open_svg(title);
    for (r, row) in values.iter().enumerate() {
        for (c, v) in row.iter().enumerate() {
            let color = if v.is_finite() {
                viridis((v - lo) / (hi - lo))
            } else {
                "rgb(255,0,255)".to_owned()
            };
            #[allow(clippy::cast_precision_loss)]
            let (x, y) = (ML + c as f64 * cw, MT + ph - (r as f64 + 1.0) * chh);
            let _ = writeln!(
                s,
                r#"<rect x="{x:.2}" y="{y:.2}" width="{:.2}" height="{:.2}" fill="{color}"/>"#,
                cw + 0.3,
                chh + 0.3
            );
        }
    }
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
    for k in 0..=10 {
        let f = f64::from(k) / 10.0;
        let y = MT + ph - f * ph;
        // ten swatches between the eleven labels, each its band's middle colour
        if k < 10 {
            let _ = writeln!(
                s,
                r#"<rect x="{}" y="{:.2}" width="16" height="{:.2}" fill="{}"/>"#,
                W - MR + 20.0,
                y - ph / 10.0,
                ph / 10.0 + 0.5,
                viridis(f + 0.05)
            );
        }
        let _ = writeln!(
            s,
            r#"<text x="{}" y="{:.2}">{}</text>"#,
            W - MR + 42.0,
            y + 4.0,
            fmt_tick(((lo + f * (hi - lo)) * 100.0).round() / 100.0)
        );
    }
    let _ = writeln!(
        s,
        r#"<text x="{}" y="{}">{}</text>"#,
        W - MR + 20.0,
        MT - 8.0,
        esc(value_label)
    );
    s.push_str("</svg>\n");
    s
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

fn viridis(f: f64) -> String {
    let (r, g, b) = viridis_mix(f);
    format!("rgb({r:.0},{g:.0},{b:.0})")
}

/// The heat maps' colour scale at `f` in [0, 1] (clamped; NaN gives the low
/// end), as 8-bit RGB: for viewers that colour the same data.
#[must_use]
pub fn viridis_rgb(f: f64) -> [u8; 3] {
    let (r, g, b) = viridis_mix(if f.is_nan() { 0.0 } else { f });
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)] // in 0..=255
    [r, g, b].map(|x| x.round().clamp(0.0, 255.0) as u8)
}

/// The SVG header, white background and centred title shared by every figure.
fn open_svg(title: &str) -> String {
    let pw = W - ML - MR;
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

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}
