//! The checks of a scene's second wall: a repeated-impact scene's, facing
//! the first, and a corner's, beside it.

use super::{BumperError, RestitutionMode, Scene, SceneError, error_at, wall_touch};

/// The least the travel must head into a corner's second wall: the
/// cosine of 84° (a wall met at a grazing angle is reached late and
/// slowly, and its contact is no corner impact).
const CORNER_MIN_APPROACH: f64 = 0.1;

impl Scene {
    /// The bumper also meets the second wall at one point.
    pub(super) fn check_repeat(&self, text: &str, origin: &str) -> Result<(), SceneError> {
        if self.repeat.is_none() {
            return Ok(());
        }
        if self.mode() == RestitutionMode::Plastic {
            return Err(error_at(
                text,
                origin,
                "repeat",
                "impacts",
                "repeat.impacts: a plastic impact (wall.restitution = 0) does not bounce back to the second wall: expected wall.restitution > 0".to_owned(),
            ));
        }
        let [nx, ny] = self.normal_in_body();
        match wall_touch(
            &self.robot,
            &self.engine,
            self.wall.bumper_offset_m,
            [-nx, -ny],
        ) {
            Err(BumperError::Touch(why)) => Err(error_at(
                text,
                origin,
                "repeat",
                "second_wall_gap_m",
                format!("the second wall, facing the first, would meet the bumper badly: {why}"),
            )),
            _ => Ok(()),
        }
    }

    /// A corner's second wall: one the robot travels towards, the bounce
    /// not the harness's (its push acts along one normal at one point, and
    /// a corner's two compressions need not end together), not beside a
    /// repeated-impact scene's.
    pub(super) fn check_corner(&self, text: &str, origin: &str) -> Result<(), SceneError> {
        let Some(corner) = self.corner else {
            return Ok(());
        };
        let at = |key: &str, message: String| error_at(text, origin, "corner", key, message);
        if self.repeat.is_some() {
            return Err(at(
                "angle_deg",
                "corner: [corner] with [repeat]: expected one second wall, a corner's or a parallel one"
                    .to_owned(),
            ));
        }
        if self.mode() == RestitutionMode::Harness {
            return Err(error_at(
                text,
                origin,
                "wall",
                "restitution_mode",
                "wall.restitution_mode = \"harness\" with a [corner]: a corner's bounce by the harness is not defined (its push acts along one normal, and the two contacts' compressions need not end together): expected wall.restitution_mode = \"engine\" or a plastic wall".to_owned(),
            ));
        }
        let n2 = self.second_normal_in_body(corner);
        let travel = self.travel_in_body();
        if travel[0] * n2[0] + travel[1] * n2[1] > -CORNER_MIN_APPROACH {
            return Err(at(
                "angle_deg",
                format!(
                    "corner.angle_deg = {}: the robot does not travel towards the second wall (its normal {:.3}, {:.3} against the travel): expected a wall it approaches",
                    corner.angle_deg, n2[0], n2[1]
                ),
            ));
        }
        match wall_touch(&self.robot, &self.engine, self.wall.bumper_offset_m, n2) {
            Err(BumperError::Touch(why)) => Err(at(
                "angle_deg",
                format!("the second wall would meet the bumper badly: {why}"),
            )),
            _ => Ok(()),
        }
    }
}
