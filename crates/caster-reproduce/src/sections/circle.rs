//! The circle's configuration and both inertia matrices beside the paper's.

use std::fmt::Write as _;

use caster_model::RobotParams;

use super::{Options, Outputs, ReproduceError, json};
use crate::Circle;

/// `circle.json` and the inertia table.
///
/// # Errors
/// The model's, if the circle's configuration is singular.
pub fn circle(
    params: &RobotParams,
    opts: &Options,
    o: &mut Outputs,
) -> Result<Circle, ReproduceError> {
    let circle = crate::circle(params, opts.radius_m)?;
    o.data("circle.json", json(&circle)?);
    let _ = writeln!(
        o.markdown,
        "### The circle's configuration (R = {} m, centre of rotation at ({}, 0) in the body frame)\n",
        opts.radius_m, -opts.radius_m
    );
    let [a, b, c] = circle.steering_deg;
    let _ = writeln!(
        o.markdown,
        "Steering angles (trailing casters, φ̇ = 0): ({a:.3}°, {b:.3}°, {c:.3}°); actuator condition number {:.1}.\n",
        circle.actuator_condition
    );
    let _ = writeln!(
        o.markdown,
        "| entry | paper, exact | ours, exact | paper, incomplete | ours, incomplete |\n|---|---|---|---|---|"
    );
    for r in 0..3 {
        for col in r..3 {
            let _ = writeln!(
                o.markdown,
                "| I[{r}{col}] | {} | {:.5} | {} | {:.5} |",
                circle.inertia_exact_paper[r][col],
                circle.inertia_exact[r][col],
                circle.inertia_incomplete_paper[r][col],
                circle.inertia_incomplete[r][col]
            );
        }
    }

    Ok(circle)
}
