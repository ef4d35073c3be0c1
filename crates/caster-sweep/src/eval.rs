//! One sweep point: the analytic comparison at the nominal state, and for
//! `compare = "engine"` the point's wall scene in Rapier.

use caster_model::impulse::impulse_for_inertia;
use caster_model::kinematics::actuator_condition;
use caster_model::lagrangian::LagrangianModel;
use caster_model::operational::operational_inertia;
use caster_model::{WallContact, WheelDynamics};
use caster_sim::{RootMode, SimRobot};
use nalgebra::{Vector2, Vector3};

use caster_registry::scene::{normal_in_body, travel_in_body, wall_touch};
use caster_registry::spatial::predict_at;
use caster_registry::{RestCache, Subject, run_scene_cached};

use crate::column::{COLUMN_COUNT, COLUMNS, Column};
use crate::error::RowError;
use crate::{Compare, Input, Point, SweepPlan};

/// How a point came out.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// Every comparison ran (and, for engine points, passed its tolerances).
    Ok,
    /// An engine point outside its scene tolerances (the reasons in `note`).
    Failed,
    /// A comparison could not run (the reason in `note`).
    Error,
}

impl Status {
    /// The name in the CSV.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Ok => "ok",
            Self::Failed => "failed",
            Self::Error => "error",
        }
    }

    fn parse(s: &str) -> Option<Self> {
        match s {
            "ok" => Some(Self::Ok),
            "failed" => Some(Self::Failed),
            "error" => Some(Self::Error),
            _ => None,
        }
    }
}

/// One row of a sweep's CSV.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// The point's number.
    pub point: u64,
    /// One value per [`Column::ALL`], `None` where not computed.
    pub values: [Option<f64>; COLUMN_COUNT],
    /// How it came out.
    pub status: Status,
    /// Why not `ok`, or empty.
    pub note: String,
}

/// The CSV header line (no newline).
#[must_use]
pub fn csv_header() -> String {
    format!("point,{},status,note", COLUMNS.join(","))
}

impl Row {
    /// The row as a CSV line (no newline). Numbers are printed
    /// shortest-round-trip, so [`Row::from_csv_line`] gives back the same bits.
    #[must_use]
    pub fn to_csv_line(&self) -> String {
        use std::fmt::Write as _;
        let mut s = self.point.to_string();
        for v in &self.values {
            s.push(',');
            if let Some(v) = v {
                let _ = write!(s, "{v:?}");
            }
        }
        let note = self.note.replace(['\n', '\r'], " ").replace('"', "\"\"");
        let _ = write!(s, ",{},\"{note}\"", self.status.name());
        s
    }

    /// Parse a line written by [`Row::to_csv_line`].
    ///
    /// # Errors
    /// What is wrong with the line.
    pub fn from_csv_line(line: &str) -> Result<Self, RowError> {
        Self::parse_csv_line(line).map_err(RowError)
    }

    fn parse_csv_line(line: &str) -> Result<Self, String> {
        let n = COLUMN_COUNT;
        let mut parts = line.splitn(n + 3, ',');
        let point = parts
            .next()
            .and_then(|p| p.parse::<u64>().ok())
            .ok_or("the first field is not a point number")?;
        let mut values = [None; COLUMN_COUNT];
        for (slot, name) in values.iter_mut().zip(COLUMNS) {
            let cell = parts.next().ok_or_else(|| format!("no `{name}` field"))?;
            if !cell.is_empty() {
                *slot = Some(
                    cell.parse::<f64>()
                        .map_err(|_| format!("`{name}` = `{cell}` is not a number"))?,
                );
            }
        }
        let status = parts
            .next()
            .and_then(Status::parse)
            .ok_or("no status (ok, failed or error)")?;
        let note = parts.next().ok_or("no note field")?;
        let note = note
            .strip_prefix('"')
            .and_then(|n| n.strip_suffix('"'))
            .ok_or("the note is not quoted")?
            .replace("\"\"", "\"");
        Ok(Self {
            point,
            values,
            status,
            note,
        })
    }

    /// The value of a column.
    #[must_use]
    pub fn get(&self, column: Column) -> Option<f64> {
        self.values[column.index()]
    }
}

/// Evaluate one point: the analytic comparison always, the engine scene
/// on subject `S` for `compare = "engine"` (robots at rest shared through
/// `cache`).
#[must_use]
pub fn evaluate<S: Subject>(plan: &SweepPlan, p: &Point, cache: &RestCache<S>) -> Row {
    let mut values = [None; COLUMN_COUNT];
    for input in Input::ALL {
        values[input.index()] = Some(input.of(p));
    }
    let mut row = Row {
        point: p.index,
        values,
        status: Status::Ok,
        note: String::new(),
    };
    if let Err(why) = analytic(plan, p, &mut row.values) {
        row.status = Status::Error;
        row.note = one_line(&why);
        return row;
    }
    if plan.sweep.compare == Compare::Engine {
        // A measured subject runs at its best configuration.
        let scene = match caster_registry::profiles::for_subject(
            &plan.scene_at(p),
            S::NAME,
            caster_registry::Profile::Best,
        ) {
            Ok(scene) => scene,
            Err(why) => {
                row.status = Status::Error;
                row.note = one_line(&why.to_string());
                return row;
            }
        };
        let report = run_scene_cached(&format!("point-{}", p.index), &scene, cache);
        match &report.sim {
            Some(sim) => {
                let v = &mut row.values;
                v[Column::SimImpulse.index()] = Some(sim.impulse_n_s);
                v[Column::SimRel.index()] = report.impulse_rel_error;
                v[Column::TwoMassRel.index()] = report.two_mass_rel_error;
                v[Column::SimTwist.index()] = report.twist_rel_error;
                v[Column::SimRestitution.index()] = Some(sim.effective_restitution);
                v[Column::SimVsSpatialRel.index()] = report.spatial_rel_error;
                if !report.passed {
                    row.status = Status::Failed;
                    row.note = one_line(&report.failures.join("; "));
                }
            }
            None => {
                row.status = Status::Error;
                row.note = one_line(&report.failures.join("; "));
            }
        }
    }
    row
}

/// A note as the CSV keeps it (one line), so a row read back equals the row.
fn one_line(note: &str) -> String {
    note.replace(['\n', '\r'], " ")
}

/// The analytic comparison at the nominal pre-impact state: the exact model
/// (Eq. 45 inertia, Eq. 62), the model without wheel dynamics (Eq. 47), and
/// the independent Lagrangian's KKT impulse.
fn analytic(
    plan: &SweepPlan,
    p: &Point,
    v: &mut [Option<f64>; COLUMN_COUNT],
) -> Result<(), String> {
    let robot = plan.robot_at(p);
    let params = &robot;
    let phi = caster_model::deg_to_rad(&p.phi_deg);
    let travel = Vector2::from(travel_in_body(p.direction_deg));
    let normal = normal_in_body(p.direction_deg, p.incidence_deg);
    let offset = plan.sweep.wall.bumper_offset_m;
    let engine = plan.engine_at(p);
    let bumper_radius = SimRobot::bumper_radius(params, &engine, offset);
    let touch = wall_touch(params, &engine, offset, normal)
        .map_err(|e| format!("the bumper refused the point: {e}"))?;
    let contact = WallContact {
        contact_in_body: Vector2::from(touch.point_in_body_m),
        normal_in_body: Vector2::from(normal),
        restitution: p.restitution,
    };
    let u = Vector3::new(travel.x, travel.y, 0.0) * p.speed_m_per_s;
    let refused =
        |what: &str, e: caster_model::ModelError| format!("the {what} refused the point: {e}");
    let exact = impulse_for_inertia(
        &operational_inertia(params, &phi, WheelDynamics::Included),
        &u,
        &contact,
    )
    .map_err(|e| refused("exact model", e))?;
    let incomplete = impulse_for_inertia(
        &operational_inertia(params, &phi, WheelDynamics::Ignored),
        &u,
        &contact,
    )
    .map_err(|e| refused("model without wheel dynamics", e))?;
    let lagrangian = LagrangianModel::new(params, WheelDynamics::Included)
        .impulse(&LagrangianModel::coordinates(&phi, [0.0; 3]), &u, &contact)
        .map_err(|e| refused("Lagrangian model", e))?;
    let rel = |a: f64| (a - exact.impulse_n_s) / exact.impulse_n_s;
    let twist_err = {
        let d = Vector3::from(incomplete.twist_after) - Vector3::from(exact.twist_after);
        Vector3::new(d.x, d.y, d.z * bumper_radius).norm() / p.speed_m_per_s
    };
    v[Column::ActuatorCondition.index()] = Some(actuator_condition(params, &phi));
    v[Column::ExactImpulse.index()] = Some(exact.impulse_n_s);
    v[Column::ExactMass.index()] = Some(exact.effective_mass_kg);
    v[Column::ExactEnergy.index()] = Some(exact.energy_lost_j);
    v[Column::IncompleteImpulse.index()] = Some(incomplete.impulse_n_s);
    v[Column::IncompleteRel.index()] = Some(rel(incomplete.impulse_n_s));
    v[Column::IncompleteTwist.index()] = Some(twist_err);
    v[Column::LagrangianRel.index()] = Some(rel(lagrangian.impulse_n_s));
    if plan.sweep.engine.root == RootMode::Free {
        spatial(plan, p, &u, &contact, exact.impulse_n_s, v)?;
    }
    Ok(())
}

/// The spatial model for a free root (`docs/spatial.md`): its impulse with
/// the point's friction, how far the planar one is from it, and how many
/// wheels lift and slip.
fn spatial(
    plan: &SweepPlan,
    p: &Point,
    u: &Vector3<f64>,
    contact: &WallContact,
    exact_n_s: f64,
    v: &mut [Option<f64>; COLUMN_COUNT],
) -> Result<(), String> {
    let phi = caster_model::deg_to_rad(&p.phi_deg);
    let prediction = predict_at(&plan.robot_at(p), &plan.engine_at(p), &phi, u, contact)
        .map_err(|e| format!("the point is refused: {e}"))?;
    let r = &prediction.impact;
    let count = |f: fn(&caster_model::spatial::WheelImpulse) -> bool| {
        Some(r.wheels.iter().filter(|w| f(w)).count() as f64)
    };
    v[Column::SpatialImpulse.index()] = Some(r.wall_impulse_n_s);
    v[Column::ExactVsSpatialRel.index()] =
        Some((exact_n_s - r.wall_impulse_n_s) / r.wall_impulse_n_s);
    v[Column::SpatialLifted.index()] = count(|w| w.lifted);
    v[Column::SpatialSlipped.index()] = count(|w| w.slipped);
    Ok(())
}

impl SweepPlan {
    /// Why `row` is not a row of this sweep, if it is not: a point number
    /// beyond the sweep, or an input that is not its point's value bit for
    /// bit (a file edited or damaged, or written by another sweep). Rows
    /// read back from a journal or a shard's `points.csv` are checked with
    /// it, so that no damaged row is merged or resumed as data.
    #[must_use]
    pub fn foreign_row(&self, row: &Row) -> Option<String> {
        if row.point >= self.total {
            return Some(format!(
                "point {} is beyond the sweep's {} points",
                row.point, self.total
            ));
        }
        let p = self.point(row.point);
        Input::ALL.into_iter().find_map(|input| {
            let want = input.of(&p);
            match row.get(Column::Input(input)) {
                Some(got) if got.to_bits() == want.to_bits() => None,
                got => Some(format!(
                    "point {}'s {} is {} in the file, {want} in the sweep (the file was changed, or written by another sweep)",
                    row.point,
                    input.name(),
                    got.map_or_else(|| "empty".to_owned(), |g| g.to_string())
                )),
            }
        })
    }
}
