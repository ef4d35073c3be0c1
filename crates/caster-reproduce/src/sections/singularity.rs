//! The algorithmic singularity: the orthogonal complement's `J_p` over a
//! grid of steering angles, and a slice of it as a heat map.

use std::fmt::Write as _;

use caster_model::RobotParams;
use caster_plot::heat_map;

use super::{Options, Outputs, col, csv};
use crate::SingularityRow;

/// The φ2 of the heat map's slice (degrees).
pub const SLICE_PHI2_DEG: f64 = 45.0;

/// `singularity.csv`, the heat map and the scan's summary.
#[must_use]
pub fn singularity(params: &RobotParams, opts: &Options, o: &mut Outputs) -> Vec<SingularityRow> {
    let scan = crate::singularity_scan(params, opts.scan_step_deg);
    let columns = [
        col("phi1_deg", |s: &SingularityRow| s.phi_deg[0]),
        col("phi2_deg", |s: &SingularityRow| s.phi_deg[1]),
        col("phi3_deg", |s: &SingularityRow| s.phi_deg[2]),
        col("actuator_condition", |s: &SingularityRow| {
            s.actuator_condition
        }),
        col("jp_condition", |s: &SingularityRow| s.jp_condition),
        col("noc_vs_eq53_rel", |s: &SingularityRow| {
            s.noc_vs_eq53_rel
                .map_or_else(String::new, |v| v.to_string())
        }),
        col("operational_inertia_max", |s: &SingularityRow| {
            s.operational_inertia_max
        }),
    ];
    o.data("singularity.csv", csv(&scan, &columns));
    // A slice through the map at φ2 = 45°, computed at that angle (it need
    // not lie on the scan's grid).
    let slice = crate::singularity_slice(params, opts.scan_step_deg, SLICE_PHI2_DEG);
    o.figure(
        "singularity_map.svg",
        heat_map(
            &format!("log10 cond J_p (Eq. 23) at φ2 = {SLICE_PHI2_DEG}°"),
            "φ3 (deg)",
            "φ1 (deg)",
            (0.0, 360.0),
            (0.0, 360.0),
            &slice,
            "log10 cond",
        ),
    );
    let defined: Vec<_> = scan
        .iter()
        .filter_map(|s| s.noc_vs_eq53_rel.map(|v| (v, s)))
        .collect();
    let well: Vec<f64> = defined
        .iter()
        .filter(|(_, s)| s.actuator_condition < 1e4)
        .map(|(v, _)| *v)
        .collect();
    let worst_well = well.iter().copied().fold(0.0, f64::max);
    let refused = scan.len() - defined.len();
    let refused_on_actuator_singularity = scan
        .iter()
        .filter(|s| {
            s.noc_vs_eq53_rel.is_none()
                && (s.actuator_condition.is_nan()
                    || s.actuator_condition > caster_model::error::SINGULAR_CONDITION_LIMIT)
        })
        .count();
    let op_max = scan
        .iter()
        .map(|s| s.operational_inertia_max)
        .fold(0.0, f64::max);
    let _ = writeln!(
        o.markdown,
        "\n### The algorithmic singularity (grid every {}°, {} configurations)\n",
        opts.scan_step_deg,
        scan.len()
    );
    let _ = writeln!(
        o.markdown,
        "- the orthogonal complement refuses {refused} configurations (cond J_p > 1e8); at {refused_on_actuator_singularity} of them the actuator Jacobian's condition number exceeds 1e8 too (the same singular set);"
    );
    let _ = writeln!(
        o.markdown,
        "- where the actuator condition number is below 1e4 ({} configurations), GᵀMG and Eq. 53 agree to {worst_well:.1e} (relative, worst);",
        well.len()
    );
    let _ = writeln!(
        o.markdown,
        "- the operational inertia stays finite everywhere: its largest entry over the grid is {op_max:.4} kg."
    );

    scan
}
