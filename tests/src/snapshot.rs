//! The human-readable, rounded form of a scene report that the snapshot
//! tests keep under `snapshots/` (one file per scene).
//!
//! Rounding, per quantity (significant digits):
//! - impulses, effective masses, energies: 6;
//! - twists and joint rates: 5, with values below 1e-6 shown as 0 (rounding
//!   noise of quantities that are zero in exact arithmetic);
//! - relative errors: 3, in per cent, with values below 1e-6 % shown as 0;
//! - inputs (robot parameters, engine settings): as given, shortest round trip.
//!
//! The hard pass/fail stays the scene's tolerance check; the snapshot's job
//! is to show that *any* number moved.

use std::fmt::Write;

use caster_registry::SceneReport;

/// `x` to `digits` significant digits, in positional notation; `|x| < floor`
/// prints as `0`.
#[must_use]
pub fn sig(x: f64, digits: usize, floor: f64) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    if x.abs() < floor || x == 0.0 {
        return "0".to_owned();
    }
    // The exponent of a finite non-zero f64 is within ±324: the casts are exact.
    let decimals = {
        let exponent = x.abs().log10().floor() as i64;
        (i64::try_from(digits).unwrap_or(6) - 1 - exponent).max(0) as usize
    };
    let s = format!("{x:.decimals$}");
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        "0".to_owned()
    } else {
        s
    }
}

fn big(x: f64) -> String {
    sig(x, 6, 1e-12)
}

fn rate(x: f64) -> String {
    sig(x, 5, 1e-6)
}

fn pct(x: Option<f64>) -> String {
    x.map_or_else(
        || "—".to_owned(),
        |v| format!("{} %", sig(v * 100.0, 3, 1e-6)),
    )
}

fn rates3(v: [f64; 3]) -> String {
    format!("[{}, {}, {}]", rate(v[0]), rate(v[1]), rate(v[2]))
}

/// The snapshot text of a scene report, the repository's own path written
/// `<repo>` wherever it appears (a child process's message may name a
/// file of its adapter), so that every checkout writes the same text.
#[must_use]
pub fn snapshot_text(r: &SceneReport) -> String {
    let text = snapshot_text_as_is(r);
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    match root.canonicalize() {
        Ok(repo) => text.replace(&repo.display().to_string(), "<repo>"),
        Err(_) => text,
    }
}

/// [`snapshot_text`] before the repository's path is written `<repo>`.
fn snapshot_text_as_is(r: &SceneReport) -> String {
    let mut t = String::new();
    let _ = writeln!(t, "scene: {}", r.scene);
    let _ = writeln!(t, "subject: {}", r.subject);
    if !r.profile.is_as_stated() {
        let _ = writeln!(
            t,
            "settings: {} ({})",
            r.profile.profile,
            r.profile.options.summary()
        );
    }
    let _ = writeln!(t, "description: {}", r.description);
    let _ = writeln!(
        t,
        "result: {}",
        if r.passed {
            "pass".to_owned()
        } else {
            format!("FAIL — {}", r.failures.join("; "))
        }
    );
    let _ = writeln!(
        t,
        "restitution: {} ({}; bounce applied by {})",
        r.restitution, r.restitution_mode, r.bounce_applied_by
    );
    let _ = writeln!(
        t,
        "contact_in_body_m: [{}, {}]",
        big(r.contact_in_body_m[0]),
        big(r.contact_in_body_m[1])
    );
    let _ = writeln!(
        t,
        "normal_in_body: [{}, {}]",
        big(r.normal_in_body[0]),
        big(r.normal_in_body[1])
    );
    reference(&mut t, r);
    rest(&mut t, r);
    predictions(&mut t, r);
    if let Some(s) = &r.sim {
        measured(&mut t, s);
    }
    residuals(&mut t, r);
    later_impacts(&mut t, r);
    corner(&mut t, r);
    // What produced it: every input, as given.
    if let Some(e) = &r.engine {
        let _ = writeln!(t, "produced_by:");
        let _ = writeln!(t, "  {}", e.headline());
        let value = serde_json::to_value(e).unwrap_or_default();
        if let Some(map) = value.as_object() {
            for (k, v) in map {
                if !e.headline_keys().contains(&k.as_str()) {
                    let _ = writeln!(t, "  {k}: {v}");
                }
            }
        }
    }
    let _ = writeln!(
        t,
        "robot: {}",
        serde_json::to_string(&r.robot).unwrap_or_default()
    );
    t
}

/// The impact's residuals, two significant digits each (below 1e-12: 0),
/// with the laws broken.
fn residuals(t: &mut String, r: &SceneReport) {
    let Some(res) = &r.residuals else {
        return;
    };
    let _ = writeln!(t, "residuals:");
    residual_rows(t, res, "  ");
}

/// Each later impact of a repeated-impact scene: its wall, verdict, its
/// reference, the engine's impulse and twist and their errors, its residuals.
fn later_impacts(t: &mut String, r: &SceneReport) {
    if r.later_impacts.is_empty() {
        return;
    }
    let _ = writeln!(t, "later_impacts:");
    for l in &r.later_impacts {
        let verdict = if l.passed { "pass" } else { "FAIL" };
        let _ = writeln!(t, "  - impact: {} (wall {}, {verdict})", l.impact, l.wall);
        let _ = writeln!(t, "    time_before_s: {}", sig(l.time_before_s, 5, 1e-12));
        let _ = writeln!(
            t,
            "    judged_by: {} (slip before {} m/s)",
            match l.judged_by {
                caster_registry::JudgedBy::Reference => "reference",
                caster_registry::JudgedBy::Residuals => "residuals",
            },
            sig(l.slip_before_m_per_s, 2, 1e-9)
        );
        if let Some(j) = &l.reference {
            let _ = writeln!(
                t,
                "    reference: {} {}",
                j.impulse_model,
                big(j.impulse_n_s)
            );
        }
        let _ = writeln!(t, "    impulse: {}", big(l.sim.impulse_n_s));
        let _ = writeln!(t, "    sim_vs_reference: {}", pct(l.reference_rel_error));
        let _ = writeln!(t, "    twist_before: {}", rates3(l.sim.twist_before));
        let _ = writeln!(t, "    twist_after: {}", rates3(l.sim.twist_after));
        let _ = writeln!(t, "    twist_error: {}", pct(l.twist_rel_error));
        let _ = writeln!(
            t,
            "    effective_restitution: {}",
            sig(l.sim.effective_restitution, 4, 1e-12)
        );
        let _ = writeln!(t, "    residuals:");
        residual_rows(t, &l.residuals, "      ");
    }
}

/// A corner impact: each wall's impulse, the engine's and, for a plastic
/// wall held level, the exact two-contact model's.
fn corner(t: &mut String, r: &SceneReport) {
    let Some(c) = &r.corner else {
        return;
    };
    let _ = writeln!(t, "corner:");
    let _ = writeln!(t, "  angle_deg: {}", c.angle_deg);
    let _ = writeln!(t, "  offset_steps: {}", c.offset_steps);
    let _ = writeln!(
        t,
        "  wall_impulses_n_s: [{}, {}]",
        big(c.wall_impulses_n_s[0]),
        big(c.wall_impulses_n_s[1])
    );
    if let Some(e) = &c.exact {
        let _ = writeln!(
            t,
            "  exact_two_contact_n_s: [{}, {}]",
            big(e.impulses_n_s[0]),
            big(e.impulses_n_s[1])
        );
        let _ = writeln!(t, "  exact_twist_after: {}", rates3(e.twist_after));
        let _ = writeln!(t, "  twist_error: {}", pct(Some(e.twist_rel_error)));
    }
}

fn residual_rows(t: &mut String, res: &caster_registry::ImpactResiduals, indent: &str) {
    for row in res.rows() {
        let value = if row.value.abs() < 1e-12 {
            "0".to_owned()
        } else {
            format!("{:.1e}", row.value)
        };
        let broken = if row.kept { "" } else { " (broken)" };
        let _ = writeln!(t, "{indent}{}: {value}{broken}", row.law.name());
    }
}

/// How the robot came to rest: placed (its wheel loads and drop, to five
/// digits) or settled (for how long).
fn rest(t: &mut String, r: &SceneReport) {
    let _ = writeln!(t, "rest: {}", r.rest.start.name());
    if let Some(s) = r.rest.settle_s {
        let _ = writeln!(t, "  settle_s: {s}");
    }
    if let Some(p) = &r.rest.placed {
        let loads: Vec<String> = p.contacts.iter().map(|c| rate(c.normal_force_n)).collect();
        let _ = writeln!(t, "  wheel_loads_n: [{}]", loads.join(", "));
        let _ = writeln!(t, "  platform_drop_m: {}", sig(p.platform_drop_m, 5, 1e-12));
        if let Some(s) = p.settled_in_place_s {
            let _ = writeln!(t, "  settled_in_place_s: {}", sig(s, 5, 1e-12));
        }
    }
}

/// What the scene is judged against, first: its impulse and twist, and
/// the simulated impulse's error from it.
fn reference(t: &mut String, r: &SceneReport) {
    if r.judged_by == caster_registry::JudgedBy::Residuals {
        let _ = writeln!(t, "judged_by: {}", r.judged_by_text());
    }
    let Some(j) = &r.reference else {
        return;
    };
    let _ = writeln!(t, "reference:");
    let _ = writeln!(t, "  impulse: {} {}", j.impulse_model, big(j.impulse_n_s));
    let sim = r.sim.as_ref().map(|s| j.impulse_rel_error(s.impulse_n_s));
    let _ = writeln!(t, "  sim_vs_reference: {}", pct(sim));
    let judged = if j.twist_judged {
        "judged"
    } else {
        "not judged"
    };
    let _ = writeln!(
        t,
        "  twist_after: {} {} ({judged})",
        j.twist_model,
        rates3(j.twist_after)
    );
}

/// The errors, the exact and incomplete predictions and the two-mass explanation.
fn predictions(t: &mut String, r: &SceneReport) {
    let _ = writeln!(t, "errors:");
    let _ = writeln!(t, "  sim_vs_exact: {}", pct(r.impulse_rel_error));
    let _ = writeln!(t, "  sim_vs_two_mass: {}", pct(r.two_mass_rel_error));
    let _ = writeln!(t, "  incomplete_vs_exact: {}", pct(r.incomplete_rel_error));
    let _ = writeln!(t, "  twist: {}", pct(r.twist_rel_error));
    let _ = writeln!(t, "  momentum: {}", pct(r.momentum_rel_error));
    for (name, p) in [("analytic", &r.analytic), ("incomplete", &r.incomplete)] {
        if let Some(p) = p {
            let _ = writeln!(t, "{name}:");
            let _ = writeln!(t, "  impulse_n_s: {}", big(p.impulse_n_s));
            let _ = writeln!(t, "  effective_mass_kg: {}", big(p.effective_mass_kg));
            let _ = writeln!(t, "  twist_after: {}", rates3(p.twist_after));
            let _ = writeln!(t, "  energy_lost_j: {}", big(p.energy_lost_j));
        }
    }
    if let Some(m) = &r.two_mass {
        let _ = writeln!(t, "two_mass:");
        let _ = writeln!(t, "  rolling_mass_kg: {}", big(m.rolling_mass_kg));
        let _ = writeln!(t, "  free_mass_kg: {}", big(m.free_mass_kg));
        let _ = writeln!(t, "  impulse_n_s: {}", big(m.impulse_n_s));
    }
    if let Some(s) = &r.spatial {
        spatial(t, s, r.spatial_rel_error, r.relaxed_rel_error);
    }
    if let Some(c) = &r.cylinder {
        cylinder(t, c, r.cylinder_rel_error, r.cylinder_twist_rel_error);
    }
    if let Some(rates) = &r.analytic_chain_rates_after {
        let _ = writeln!(
            t,
            "analytic_chain_rates_after: [{}, {}, {}]",
            rates3(rates[0]),
            rates3(rates[1]),
            rates3(rates[2])
        );
    }
}

/// The cylinder model's prediction: its mode, the friction it needs, the
/// impulses at each wheel's ends, the velocity after.
fn cylinder(
    t: &mut String,
    c: &caster_registry::cylinder::CylinderPrediction,
    err: Option<f64>,
    twist_err: Option<f64>,
) {
    let i = &c.impact;
    let _ = writeln!(t, "cylinder:");
    let _ = writeln!(t, "  width_m: {}", big(i.width_m));
    let _ = writeln!(
        t,
        "  end_speed_before_m_per_s: {}",
        sig(c.end_speed_before_m_per_s, 2, 1e-9)
    );
    let _ = writeln!(t, "  sim_vs_cylinder: {}", pct(err));
    let _ = writeln!(t, "  wall_impulse_n_s: {}", big(i.wall_impulse_n_s));
    let _ = writeln!(t, "  mode: {}", i.mode);
    let _ = writeln!(t, "  friction_needed: {}", sig(i.friction_needed, 4, 1e-9));
    for (k, ends) in i.ends.iter().enumerate() {
        let loads: Vec<String> = ends.iter().map(|e| rate(e.impulse_n_s[2])).collect();
        let _ = writeln!(t, "  wheel_{}_end_normals: [{}]", k + 1, loads.join(", "));
    }
    let _ = writeln!(t, "  twist_after: {}", rates3(i.twist_after));
    let _ = writeln!(t, "  sim_twist_vs_cylinder: {}", pct(twist_err));
    let _ = writeln!(
        t,
        "  roll_pitch_heave_after: {}",
        rates3(i.roll_pitch_heave_after)
    );
    let _ = writeln!(t, "  energy_lost_j: {}", big(i.energy_lost_j));
    let m = &c.two_mass;
    let _ = writeln!(
        t,
        "  two_mass: compression {} free_flying_mass_kg {} impulse {}",
        big(m.compression_n_s),
        big(m.free_flying_mass_kg),
        big(m.impulse_n_s)
    );
}

/// The spatial model's prediction (free root): law, impulses, each wheel's
/// fate, the velocity after.
fn spatial(
    t: &mut String,
    s: &caster_registry::spatial::SpatialPrediction,
    err: Option<f64>,
    relaxed_err: Option<f64>,
) {
    let i = &s.impact;
    let _ = writeln!(t, "spatial:");
    let _ = writeln!(
        t,
        "  law: {}",
        serde_json::to_string(&s.law).unwrap_or_default()
    );
    let _ = writeln!(t, "  sim_vs_spatial: {}", pct(err));
    let _ = writeln!(t, "  wall_impulse_n_s: {}", big(i.wall_impulse_n_s));
    let _ = writeln!(t, "  modes: {}", i.modes.join(" → "));
    for (k, w) in i.wheels.iter().enumerate() {
        let _ = writeln!(
            t,
            "  wheel_{}: normal {} tangential [{}, {}] lifted {} slipped {}",
            k + 1,
            big(w.normal_n_s),
            big(w.tangential_n_s[0]),
            big(w.tangential_n_s[1]),
            w.lifted,
            w.slipped
        );
    }
    let _ = writeln!(t, "  twist_after: {}", rates3(i.twist_after));
    let _ = writeln!(
        t,
        "  roll_pitch_heave_after: {}",
        rates3(i.roll_pitch_heave_after)
    );
    let _ = writeln!(t, "  energy_lost_j: {}", big(i.energy_lost_j));
    let _ = writeln!(
        t,
        "  two_mass: compression {} free_flying_mass_kg {} impulse {}",
        big(s.two_mass.compression_n_s),
        big(s.two_mass.free_flying_mass_kg),
        big(s.two_mass.impulse_n_s)
    );
    let _ = writeln!(
        t,
        "  relaxed: compression {} wheels {}{}",
        big(s.relaxed.compression_n_s),
        s.relaxed.wheels,
        relaxed_err.map_or(String::new(), |e| format!(
            " sim_compression_vs_relaxed {}",
            pct(Some(e))
        ))
    );
}

/// What the engine measured.
fn measured(t: &mut String, s: &caster_registry::Measured) {
    let _ = writeln!(t, "sim:");
    let _ = writeln!(t, "  impulse_n_s: {}", big(s.impulse_n_s));
    let _ = writeln!(t, "  engine_impulse_n_s: {}", big(s.engine_impulse_n_s));
    let _ = writeln!(t, "  harness_impulse_n_s: {}", big(s.harness_impulse_n_s));
    let _ = writeln!(
        t,
        "  tangential_impulse_n_s: {}",
        big(s.tangential_impulse_n_s)
    );
    let _ = writeln!(t, "  momentum_impulse_n_s: {}", big(s.momentum_impulse_n_s));
    let _ = writeln!(t, "  impact_steps: {}", s.impact_steps);
    let _ = writeln!(t, "  phi_before_deg: {}", rates3(s.phi_before_deg));
    let _ = writeln!(t, "  twist_before: {}", rates3(s.twist_before));
    let _ = writeln!(t, "  twist_after: {}", rates3(s.twist_after));
    let _ = writeln!(
        t,
        "  chain_rates_before: [{}, {}, {}]",
        rates3(s.chain_rates_before[0]),
        rates3(s.chain_rates_before[1]),
        rates3(s.chain_rates_before[2])
    );
    let _ = writeln!(
        t,
        "  chain_rates_after: [{}, {}, {}]",
        rates3(s.chain_rates_after[0]),
        rates3(s.chain_rates_after[1]),
        rates3(s.chain_rates_after[2])
    );
    let _ = writeln!(
        t,
        "  effective_restitution: {}",
        rate(s.effective_restitution)
    );
    let _ = writeln!(t, "  energy_lost_j: {}", big(s.energy_lost_j));
    let _ = writeln!(
        t,
        "  max_slip_during_impact_m_per_s: {}",
        sig(s.max_slip_during_impact_m_per_s, 3, 1e-9)
    );
}

#[cfg(test)]
mod tests {
    use super::sig;

    #[test]
    fn significant_digits() {
        assert_eq!(sig(7.400_001_234, 6, 1e-12), "7.40000");
        assert_eq!(sig(-0.000_123_456_7, 3, 1e-12), "-0.000123");
        assert_eq!(sig(24.412_406, 6, 1e-12), "24.4124");
        assert_eq!(sig(123_456_789.0, 6, 1e-12), "123456789");
        assert_eq!(sig(-3e-9, 5, 1e-6), "0");
        assert_eq!(sig(0.0, 5, 1e-6), "0");
    }
}
