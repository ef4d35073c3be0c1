//! Putting up the walls: the first `gap_steps` steps of travel ahead of
//! the bumper, a repeated-impact scene's second behind it, a corner's
//! second beside it; and finding again where the bumper meets a wall as
//! the robot turns.

use caster_model::planar::rotate;
use caster_subject::{Bumper, CombineRule, Subject, WallMaterial};

use super::{Run, normal_in_body};
use crate::error::RunError;
use crate::report::{SceneReport, WallGeometry};
use crate::scene::RestitutionMode;

impl<S: Subject> Run<'_, S> {
    /// The engine's restitution in force: the scene's in engine mode, else 0.
    pub(super) fn engine_restitution(&self) -> f64 {
        if self.scene.mode() == RestitutionMode::Engine {
            self.scene.wall.restitution
        } else {
            0.0
        }
    }

    /// Switch to the impact step, put the wall `gap_steps` steps of travel
    /// ahead of the bumper (and, for repeated impacts, the second wall
    /// behind it, facing it; for a corner, the second beside it, reached
    /// `offset_steps` later), and set the robot rolling.
    pub(super) fn place_walls(
        &mut self,
        report: &mut SceneReport,
    ) -> Result<Vec<WallGeometry>, RunError> {
        let scene = self.scene;
        let normal = report.normal_in_body;
        let engine_e = self.engine_restitution();
        self.robot
            .set_bumper_restitution(engine_e, CombineRule::Max);
        self.robot
            .set_dt(scene.engine.dt_s)
            .map_err(RunError::ImpactStep)?;
        report.engine = Some(self.robot.engine_record());
        let dt = scene.engine.dt_s;
        let gaps = scene.corner.map_or([scene.wall.gap_steps; 2], |c| {
            c.gaps_steps(scene.wall.gap_steps)
        });
        let gap = gaps[0] * self.approach_normal_speed(normal) * dt;
        let first = self.put_wall(0, normal, gap)?;
        report.contact_in_body_m = first.contact_in_body_m;
        let mut walls = vec![first];
        if let Some(repeat) = scene.repeat {
            walls.push(self.put_wall(1, [-normal[0], -normal[1]], repeat.second_wall_gap_m)?);
        }
        if let Some(corner) = scene.corner {
            let n2 = scene.second_normal_in_body(corner);
            let gap2 = gaps[1] * self.approach_normal_speed(n2) * dt;
            let second = self.put_wall(1, n2, gap2)?;
            self.corner_wall = Some(second);
            walls.push(second);
        }
        self.walls_placed = walls.len();
        self.observer.setup(&self.robot, scene, &first);
        if let Some(second) = walls.get(1) {
            self.observer.second_wall(&self.robot, second);
        }
        self.robot.set_twist(&scene.twist_in_body());
        self.rolling_j = self.robot.kinetic_energy_j();
        Ok(walls)
    }

    /// Add wall `index`, of inward normal `normal` (body frame, now), `gap_m`
    /// beyond the bumper's point that touches it first.
    pub(super) fn put_wall(
        &mut self,
        index: usize,
        normal: [f64; 2],
        gap_m: f64,
    ) -> Result<WallGeometry, RunError> {
        let scene = self.scene;
        let offset = scene.wall.bumper_offset_m;
        let bumper = Bumper::new(&scene.robot, &scene.engine, offset)
            .map_err(|e| RunError::Bumper(e.into()))?;
        let touch = bumper
            .wall_touch(normal)
            .map_err(|e| RunError::Bumper(e.into()))?;
        let state = self.robot.state();
        let n_world = rotate(state.heading_rad, normal);
        let b = rotate(state.heading_rad, offset);
        let bumper_world = [state.position_m[0] + b[0], state.position_m[1] + b[1]];
        // `gap` behind the contact point along the normal: the bumper's
        // reach from its centre (its radius for the ball) plus the gap.
        let point_m = [
            bumper_world[0] - n_world[0] * (touch.reach_m + gap_m),
            bumper_world[1] - n_world[1] * (touch.reach_m + gap_m),
        ];
        let material = WallMaterial {
            restitution: self.engine_restitution(),
            restitution_combine: CombineRule::Max,
            friction: scene.wall.friction,
            friction_combine: CombineRule::Max,
        };
        self.robot.add_wall(point_m, n_world, &material);
        Ok(WallGeometry {
            index,
            point_m,
            normal_in_world: n_world,
            contact_in_body_m: touch.point_in_body_m,
            bumper,
        })
    }

    /// `|v_n|` of the approach twist at the contact along `normal` (m/s).
    pub(super) fn approach_normal_speed(&self, normal: [f64; 2]) -> f64 {
        let travel = self.scene.travel_in_body();
        let speed = self.scene.approach.speed_m_per_s;
        (speed * (travel[0] * normal[0] + travel[1] * normal[1])).abs()
    }

    /// `wall` with its contact point where the bumper now first meets it
    /// (the robot may have turned since it was placed).
    pub(super) fn wall_now(&self, wall: &WallGeometry) -> WallGeometry {
        let heading = self.robot.state().heading_rad;
        let normal = normal_in_body(heading, wall.normal_in_world);
        let contact = wall
            .bumper
            .wall_touch(normal)
            .map_or(wall.contact_in_body_m, |t| t.point_in_body_m);
        WallGeometry {
            contact_in_body_m: contact,
            ..*wall
        }
    }
}
