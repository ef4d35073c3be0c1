//! `caster run`'s lines for what follows a scene's first impact: each
//! later impact of a repeated-impact scene, a corner's two walls, and the
//! residual rows every impact shares.

use caster_registry::SceneReport;

/// Each later impact of a repeated-impact scene: its reference from the
/// state before it, the engine's impulse, the errors, its residuals.
pub(crate) fn later_lines(r: &SceneReport) -> String {
    let mut t = String::new();
    for l in &r.later_impacts {
        t += &format!(
            "  impact {} (wall {}) at t = {:.5} s: {}\n",
            l.impact,
            l.wall,
            l.time_before_s,
            if l.passed { "pass" } else { "FAIL" }
        );
        match &l.reference {
            Some(j) => {
                t += &format!(
                    "    impulse, reference (N·s)                    {:>12.6}  ({})\n",
                    j.impulse_n_s, j.impulse_model
                );
            }
            None if r.judged_by == caster_registry::JudgedBy::Residuals => {
                t += "    judged by its residuals, as the scene is\n";
            }
            None => {
                t += &format!(
                    "    judged by its residuals: it arrived with a wheel sliding at {:.3e} m/s, which no exact model covers\n",
                    l.slip_before_m_per_s
                );
            }
        }
        let from = |x: Option<f64>, digits: usize| {
            x.map_or_else(String::new, |x| {
                format!("  ({:+.digits$} % from the reference)", 100.0 * x)
            })
        };
        t += &format!(
            "    impulse, simulated (N·s)                    {:>12.6}{}\n",
            l.sim.impulse_n_s,
            from(l.reference_rel_error, 4)
        );
        t += &format!(
            "    twist before (sim)                     ({:.5}, {:.5}, {:.5})\n",
            l.sim.twist_before[0], l.sim.twist_before[1], l.sim.twist_before[2]
        );
        t += &format!(
            "    twist after (sim)                      ({:.5}, {:.5}, {:.5}){}\n",
            l.sim.twist_after[0],
            l.sim.twist_after[1],
            l.sim.twist_after[2],
            l.twist_rel_error.map_or_else(String::new, |x| format!(
                "  (error {:.4} % from the reference)",
                100.0 * x
            ))
        );
        t += &format!(
            "    effective restitution −v_n⁺/v_n⁻            {:>12.6}\n",
            l.sim.effective_restitution
        );
        t += "    residuals of the impact:\n";
        t += &residual_rows(&l.residuals, "      ");
    }
    t
}

/// A corner impact: each wall's impulse, and the exact two-contact model's
/// where one follows (a plastic wall, held level).
pub(crate) fn corner_lines(r: &SceneReport) -> String {
    let Some(c) = &r.corner else {
        return String::new();
    };
    let mut t = format!(
        "  corner: the second wall's normal turned {}° from the first's, reached {} steps after it\n",
        c.angle_deg, c.offset_steps
    );
    t += &format!(
        "    wall impulses, simulated (N·s)          ({:.6}, {:.6})\n",
        c.wall_impulses_n_s[0], c.wall_impulses_n_s[1]
    );
    match &c.exact {
        Some(e) => {
            t += &format!(
                "    wall impulses, exact two-contact model  ({:.6}, {:.6})\n",
                e.impulses_n_s[0], e.impulses_n_s[1]
            );
            t += &format!(
                "    twist after, exact two-contact model    ({:.5}, {:.5}, {:.5})  (simulated error {:.4} %)\n",
                e.twist_after[0],
                e.twist_after[1],
                e.twist_after[2],
                100.0 * e.twist_rel_error
            );
        }
        None => {
            t += "    no exact model: with a bounce a corner impact has no single answer (the offset sweep shows its spread)\n";
        }
    }
    t
}

/// One law a line, each against its tolerance.
pub(crate) fn residual_rows(res: &caster_registry::ImpactResiduals, indent: &str) -> String {
    let mut t = String::new();
    for row in res.rows() {
        t += &format!(
            "{indent}{:<42} {:>10.2e}  {} {:e}{}\n",
            row.law.name(),
            row.value,
            if row.kept { "≤" } else { ">" },
            row.tolerance,
            if row.kept { "" } else { "  BROKEN" }
        );
    }
    t
}
