//! # caster-plot
//!
//! Minimal, dependency-free SVG figures (line plots, polar curves, heat maps
//! with a colour bar): deterministic text files that browsers and GitHub
//! render, the same bytes for the same data. A leaf crate: it knows nothing
//! of the robot, the engine or the scenes.
//!
//! ```
//! use caster_plot::{Plot, Series};
//! let svg = Plot {
//!     title: "a line".into(),
//!     x_label: "x".into(),
//!     y_label: "y".into(),
//!     series: vec![Series {
//!         name: "y = 2x".into(),
//!         points: vec![(0.0, 0.0), (1.0, 2.0)],
//!         color: "#1f77b4",
//!         markers: false,
//!     }],
//!     equal_aspect: false,
//! }
//! .to_svg();
//! assert!(svg.starts_with("<svg") && svg.ends_with("</svg>\n"));
//! ```
#![warn(missing_docs)]

mod heat;
mod line;
mod scale;

pub use heat::{ColourBar, heat_map};
pub use line::{Plot, Series};
pub use scale::{fmt_tick, nice_ticks, viridis_rgb};
