//! The scene's verdict in the recording, logged at the impact's end: its
//! reference (the model the scene is judged against) beside the simulated
//! impulse, the planar exact model where that is not the reference, the
//! spatial model's prediction for a free root, and the verdict line.

use caster_registry::{DrawnSubject, ReferenceModel, SceneReport};

use super::{IMPULSE_ARROW_M_PER_N_S, SceneRecorder, contact_in_world};
use crate::{ViewerError, f32s};

/// The wall-impulse labels' spacing above the contact (m): at the 3D
/// view's framing of the robot, a label's height on screen is about 1 cm.
const LABEL_STACK_M: f64 = 0.035;
/// The lowest label's height above the contact (m), over the wall drawn.
const LABEL_BASE_M: f64 = 0.04;
/// How far beyond its wheel, away from the platform's centre, a wheel's
/// label sits (m).
const WHEEL_LABEL_OUT_M: f64 = 0.09;

impl SceneRecorder {
    /// Logged at the time of the impact's end (the last step logged).
    pub(super) fn log_verdict<S: DrawnSubject>(
        &mut self,
        robot: &S,
        r: &SceneReport,
    ) -> Result<(), ViewerError> {
        let rec = self.rec.stream();
        if let Some(wall) = &self.wall {
            // The scene's reference beside the simulated impulse, at the
            // contact; the planar exact model too where it is not the
            // reference (a free root, or the engine's own bounce).
            let c = contact_in_world(robot, &robot.state(), wall);
            let [nx, ny] = wall.normal_in_world;
            // The arrows lie almost on each other (their impulses differ by
            // a few per cent): each label is a point of its own, stacked
            // above the contact ([`LABEL_STACK_M`]), so the labels never
            // overlap however close the arrows are.
            let arrow = |impulse_n_s: f64, slot: usize, rgb: (u8, u8, u8), label: String| {
                let len = impulse_n_s * IMPULSE_ARROW_M_PER_N_S;
                let colour = rerun::Color::from_rgb(rgb.0, rgb.1, rgb.2);
                let lift = LABEL_STACK_M * (slot as f64 + 1.0);
                let arrow = rerun::Arrows3D::from_vectors([f32s([nx * len, ny * len, 0.0])])
                    .with_origins([f32s([c[0], c[1], c[2] + 0.01 * (slot as f64 + 1.0)])])
                    .with_colors([colour]);
                let tag = rerun::Points3D::new([f32s([
                    c[0] + nx * len,
                    c[1] + ny * len,
                    c[2] + LABEL_BASE_M + lift,
                ])])
                .with_radii([0.004])
                .with_colors([colour])
                .with_labels([label]);
                (arrow, tag)
            };
            if let Some(j) = &r.reference {
                let label = format!("reference: {} {:.4} N·s", j.impulse_model, j.impulse_n_s);
                let (a, tag) = arrow(j.impulse_n_s, 0, (60, 200, 90), label);
                rec.log_static("world/contact/impulse_reference", &a)?;
                rec.log_static("world/contact/impulse_reference/label", &tag)?;
                rec.log_static(
                    "plots/wall_impulse/reference",
                    &rerun::Scalars::single(j.impulse_n_s),
                )?;
            }
            let planar_is_reference = r
                .reference
                .as_ref()
                .is_some_and(|j| j.impulse_model == ReferenceModel::Exact);
            if let (Some(exact), false) = (&r.analytic, planar_is_reference) {
                let label = format!("planar exact model {:.4} N·s", exact.impulse_n_s);
                let (a, tag) = arrow(exact.impulse_n_s, 1, (150, 150, 150), label);
                rec.log_static("world/contact/impulse_exact", &a)?;
                rec.log_static("world/contact/impulse_exact/label", &tag)?;
            }
            if let Some(exact) = &r.analytic {
                rec.log_static(
                    "plots/wall_impulse/exact",
                    &rerun::Scalars::single(exact.impulse_n_s),
                )?;
            }
        }
        if let Some(s) = &r.spatial {
            self.log_spatial(robot, s, r.spatial_rel_error)?;
        }
        if let Some(c) = &r.cylinder {
            self.log_cylinder(c, r.cylinder_rel_error, r.cylinder_twist_rel_error)?;
        }
        let pct =
            |x: Option<f64>| x.map_or_else(|| "—".to_owned(), |v| format!("{:+.3} %", v * 100.0));
        let reference = r.reference.as_ref().map_or_else(
            || format!("judged by {}", r.judged_by_text()),
            |j| {
                let sim = r.sim.as_ref().map(|s| j.impulse_rel_error(s.impulse_n_s));
                format!(
                    "judged against {} ({:.5} N·s, sim {} from it)",
                    j.impulse_model,
                    j.impulse_n_s,
                    pct(sim)
                )
            },
        );
        let text = format!(
            "{} {}: {reference}; e = {} ({}, bounce by {}); impulse planar exact {} N·s, sim {} N·s ({} from planar exact, {} from two-mass); incomplete model {} from planar exact; twist error {} from the reference; e_eff {}{}",
            r.scene,
            if r.passed { "PASS" } else { "FAIL" },
            r.restitution,
            r.restitution_mode,
            r.bounce_applied_by,
            r.analytic
                .as_ref()
                .map_or_else(|| "—".to_owned(), |a| format!("{:.5}", a.impulse_n_s)),
            r.sim
                .as_ref()
                .map_or_else(|| "—".to_owned(), |s| format!("{:.5}", s.impulse_n_s)),
            pct(r.impulse_rel_error),
            pct(r.two_mass_rel_error),
            pct(r.incomplete_rel_error),
            r.twist_rel_error
                .map_or_else(|| "—".to_owned(), |v| format!("{:.3} %", v * 100.0)),
            r.sim.as_ref().map_or_else(
                || "—".to_owned(),
                |s| format!("{:.4}", s.effective_restitution)
            ),
            if r.failures.is_empty() {
                String::new()
            } else {
                format!("; failures: {}", r.failures.join("; "))
            },
        );
        self.rec.text("log/verdict", &text, r.passed)?;
        if let Some(res) = &r.residuals {
            let rows: Vec<String> = res.rows().iter().map(|row| row.phrase()).collect();
            let text = format!(
                "{} residuals of the impact, from the engine's own numbers: {}",
                r.scene,
                rows.join(", ")
            );
            self.rec
                .text("log/residuals", &text, res.broken().is_empty())?;
        }
        if let Some(c) = &r.corner {
            let exact = c.exact.as_ref().map_or_else(
                || "no exact model (a bounce: the offset sweep shows the spread)".to_owned(),
                |e| {
                    format!(
                        "exact two-contact model ({:.4}, {:.4}) N·s, twist error {:.3} %",
                        e.impulses_n_s[0],
                        e.impulses_n_s[1],
                        100.0 * e.twist_rel_error
                    )
                },
            );
            let text = format!(
                "{} corner: walls {:.1}° apart in normal, offset {} steps; simulated ({:.4}, {:.4}) N·s; {exact}",
                r.scene,
                c.angle_deg,
                c.offset_steps,
                c.wall_impulses_n_s[0],
                c.wall_impulses_n_s[1]
            );
            self.rec.text("log/corner", &text, c.failures.is_empty())?;
        }
        for l in &r.later_impacts {
            let rows: Vec<String> = l.residuals.rows().iter().map(|row| row.phrase()).collect();
            let reference = l.reference.as_ref().map_or_else(
                || "no reference".to_owned(),
                |j| format!("reference {:.4} N·s ({})", j.impulse_n_s, j.impulse_model),
            );
            let text = format!(
                "{} impact {} (wall {}) at t = {:.4} s: {}; {reference}, simulated {:.4} N·s{}{}; residuals: {}",
                r.scene,
                l.impact,
                l.wall,
                l.time_before_s,
                if l.passed { "pass" } else { "FAIL" },
                l.sim.impulse_n_s,
                l.reference_rel_error.zip(l.twist_rel_error).map_or_else(
                    String::new,
                    |(j, t)| format!(" ({:+.3} %), twist error {:.3} %", 100.0 * j, 100.0 * t)
                ),
                if l.failures.is_empty() {
                    String::new()
                } else {
                    format!("; failures: {}", l.failures.join("; "))
                },
                rows.join(", ")
            );
            self.rec.text("log/impacts", &text, l.passed)?;
        }
        Ok(())
    }
}

impl SceneRecorder {
    /// The spatial model's prediction (free root): its wall impulse beside
    /// the others, each wheel's predicted ground impulse as an arrow at its
    /// wheel (none for a wheel it lifts), and a line saying which wheels
    /// lift and slip.
    fn log_spatial<S: DrawnSubject>(
        &mut self,
        robot: &S,
        s: &caster_registry::spatial::SpatialPrediction,
        rel: Option<f64>,
    ) -> Result<(), ViewerError> {
        let i = &s.impact;
        self.rec.stream().log_static(
            "plots/wall_impulse/spatial",
            &rerun::Scalars::single(i.wall_impulse_n_s),
        )?;
        let (platform, _, wheels) = robot.body_poses();
        // Body frame at impact to world: the platform is level then.
        let heading = robot.state().heading_rad;
        let green = rerun::Color::from_rgb(60, 200, 90);
        for (k, (w, pose)) in i.wheels.iter().zip(wheels).enumerate() {
            let [tx, ty] = caster_model::planar::rotate(heading, w.tangential_n_s);
            let p = [tx, ty, w.normal_n_s];
            let len = IMPULSE_ARROW_M_PER_N_S;
            let fate = w.fate();
            let at = [pose.translation.x, pose.translation.y];
            let path = format!("world/ground_impulse_spatial/wheel_{}", k + 1);
            self.rec.stream().log_static(
                path.as_str(),
                &rerun::Arrows3D::from_vectors([f32s([p[0] * len, p[1] * len, p[2] * len])])
                    .with_origins([f32s([at[0], at[1], 0.0])])
                    .with_colors([green]),
            )?;
            // Each wheel's label outside the platform, along the line
            // from its centre through the wheel: the three are 120° apart
            // around the robot, never on each other.
            let out = [
                at[0] - platform.translation.x,
                at[1] - platform.translation.y,
            ];
            let norm = out[0].hypot(out[1]).max(1e-9);
            let reach = WHEEL_LABEL_OUT_M / norm;
            self.rec.stream().log_static(
                format!("{path}/label"),
                &rerun::Points3D::new([f32s([
                    at[0] + out[0] * reach,
                    at[1] + out[1] * reach,
                    0.01,
                ])])
                .with_radii([0.003])
                .with_colors([green])
                .with_labels([format!(
                    "wheel {}: {fate}, {:.4} N·s",
                    k + 1,
                    w.normal_n_s
                )]),
            )?;
        }
        let fates: Vec<String> = i
            .wheels
            .iter()
            .enumerate()
            .map(|(k, w)| {
                let fate = w.fate();
                format!("wheel {} {fate}", k + 1)
            })
            .collect();
        let text = format!(
            "spatial model ({}): wall impulse {:.5} N·s, sim {} from it; modes {}; {}",
            s.law,
            i.wall_impulse_n_s,
            rel.map_or_else(|| "—".to_owned(), |v| format!("{:+.3} %", v * 100.0)),
            i.modes.join(" → "),
            fates.join(", ")
        );
        self.rec.text("log/spatial", &text, true)?;
        Ok(())
    }

    /// The cylinder model's sticking solution, beside the residuals that
    /// judge a cylinder scene: a solution, not the reference.
    fn log_cylinder(
        &mut self,
        c: &caster_registry::cylinder::CylinderPrediction,
        rel: Option<f64>,
        twist_rel: Option<f64>,
    ) -> Result<(), ViewerError> {
        let i = &c.impact;
        self.rec.stream().log_static(
            "plots/wall_impulse/cylinder",
            &rerun::Scalars::single(i.wall_impulse_n_s),
        )?;
        let pct =
            |x: Option<f64>| x.map_or_else(|| "—".to_owned(), |v| format!("{:+.3} %", v * 100.0));
        let text = format!(
            "cylinder model ({}, every end sticking, mode {}; one solution of the rigid impact, not the reference): wall impulse {:.5} N·s, sim {} from it; twist after ({:.5}, {:.5}, {:.5}), sim {} of |v_C⁻| from it",
            i.law,
            i.mode,
            i.wall_impulse_n_s,
            pct(rel),
            i.twist_after[0],
            i.twist_after[1],
            i.twist_after[2],
            pct(twist_rel)
        );
        self.rec.text("log/cylinder", &text, true)?;
        Ok(())
    }
}
