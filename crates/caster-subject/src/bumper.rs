//! The bumper: its outline from [`RobotParams`] and [`EngineSettings`] (a
//! ball, or a triangle with rounded corners), its collider shape, and where
//! it meets a wall, from parry's own contact query against the wall's
//! half-space (never from an engine's contact manifold).
//!
//! Every subject builds its bumper from this one description: `caster-sim`
//! as one collider of this shape, the exported files as spheres and
//! cylinders with the same outline (`caster-export`).

use caster_model::RobotParams;
use caster_model::kinematics::CHAINS;
use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::query;
use parry3d_f64::shape::{HalfSpace, SharedShape};

use crate::settings::{BumperShape, EngineSettings, SettingsError};

/// The ball bumper's radius: the farthest any wheel or link can reach from
/// the bumper centre, at any steering angle, plus the clearance (m).
#[must_use]
pub fn ball_radius_m(
    params: &RobotParams,
    settings: &EngineSettings,
    bumper_centre_in_body_m: [f64; 2],
) -> f64 {
    let wheel_extent = match settings.wheel_shape {
        crate::WheelShape::Ball => params.r_m,
        crate::WheelShape::Cylinder => params.r_m.hypot(0.5 * wheel_width_m(params)),
    };
    (0..CHAINS)
        .map(|i| {
            let [ax, ay] = params.steering_axis_in_body(i);
            (ax - bumper_centre_in_body_m[0]).hypot(ay - bumper_centre_in_body_m[1])
                + params.d_m
                + wheel_extent
        })
        .fold(0.0, f64::max)
        + settings.bumper_clearance_m
}

/// Cylinder wheel width: the paper gives none; `r` (a wheel as wide as its
/// radius), documented in `docs/simulation.md`.
#[must_use]
pub fn wheel_width_m(params: &RobotParams) -> f64 {
    params.r_m
}

/// How close (degrees) the wall's normal may come to an edge's normal of a
/// rounded-triangle bumper. At an edge's normal the wall meets a whole
/// edge: two contact points share the impulse in a way the single-contact
/// models cannot say. Five degrees keeps the edge's far corner
/// `L·sin 5° ≈ 0.09 L` (edge length `L`) from the wall, far beyond any turn
/// during an impact of a few milliseconds.
pub const EDGE_ON_MARGIN_DEG: f64 = 5.0;

/// The bumper on the platform.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bumper {
    /// Its centre in the body frame, from `C` (m): `z` is the bumper
    /// height above the platform's height.
    pub centre_in_body_m: [f64; 3],
    /// The radius of its inscribed circle, the ball bumper's radius
    /// [`ball_radius_m`] (m).
    pub radius_m: f64,
    /// Its outline.
    pub outline: Outline,
}

/// A bumper's outline in the horizontal plane through its centre.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Outline {
    /// A ball of the bumper's radius.
    Ball,
    /// The flat triangle `corners_m` (from the bumper's centre, body axes)
    /// swept by a ball of `corner_radius_m`.
    RoundedTriangle {
        /// The flat triangle's corners from the bumper's centre (m),
        /// counter-clockwise, the first at the setting's `first_corner_deg`.
        corners_m: [[f64; 2]; CHAINS],
        /// The sweeping ball's radius (m).
        corner_radius_m: f64,
    },
}

/// Where a wall of a given normal first touches the bumper.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallTouch {
    /// The contact point in the body frame, from `C` (m).
    pub point_in_body_m: [f64; 2],
    /// How far the bumper reaches from its centre towards the wall (m): the
    /// bumper's radius for the ball, more at a corner.
    pub reach_m: f64,
}

/// Why no single contact point can be given.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum TouchError {
    /// The wall meets an edge of the triangle (within [`EDGE_ON_MARGIN_DEG`]).
    #[error(
        "the wall's normal is {margin_deg:.2}° from an edge's normal of the rounded-triangle bumper (at least {EDGE_ON_MARGIN_DEG}° needed): the wall would meet a whole edge, two contact points whose shares of the impulse no single-contact model gives"
    )]
    EdgeOn {
        /// The angle between the wall's normal and the nearest edge's normal.
        margin_deg: f64,
    },
    /// parry's contact query gave no contact (not expected for a convex
    /// shape against a half-space behind it).
    #[error("parry's contact query found no contact between the bumper and the wall's half-space")]
    NoContact,
}

impl Bumper {
    /// The bumper `SimRobot::build` puts on the platform, its centre at
    /// `centre_in_body_m` from `C`.
    ///
    /// # Errors
    /// A rounded triangle whose corner radius is not below the ball
    /// bumper's radius (its flat triangle would vanish).
    pub fn new(
        params: &RobotParams,
        settings: &EngineSettings,
        centre_in_body_m: [f64; 2],
    ) -> Result<Self, SettingsError> {
        let radius_m = ball_radius_m(params, settings, centre_in_body_m);
        let outline = match settings.bumper {
            BumperShape::Ball => Outline::Ball,
            BumperShape::RoundedTriangle {
                corner_radius_m,
                first_corner_deg,
            } => {
                if corner_radius_m >= radius_m {
                    return Err(SettingsError {
                        field: "bumper.corner_radius_m",
                        value: corner_radius_m.to_string(),
                        expected: "a number below the ball bumper's radius (the inscribed circle of the rounded triangle; `caster run` reports it as bumper_radius_m)",
                    });
                }
                Outline::RoundedTriangle {
                    corners_m: triangle(radius_m - corner_radius_m, first_corner_deg),
                    corner_radius_m,
                }
            }
        };
        let [x, y] = centre_in_body_m;
        Ok(Self {
            centre_in_body_m: [
                x,
                y,
                params.bumper_contact_height_m() - params.platform_height_m(),
            ],
            radius_m,
            outline,
        })
    }

    /// Its centre in the body frame's plane (m).
    #[must_use]
    pub fn centre_xy_m(&self) -> [f64; 2] {
        [self.centre_in_body_m[0], self.centre_in_body_m[1]]
    }

    /// The collider's shape, in the bumper's frame (its centre, body axes).
    #[must_use]
    pub fn shape(&self) -> SharedShape {
        match self.outline {
            Outline::Ball => SharedShape::ball(self.radius_m),
            Outline::RoundedTriangle {
                corners_m,
                corner_radius_m,
            } => {
                let [a, b, c] = corners_m.map(|[x, y]| Vector::new(x, y, 0.0));
                SharedShape::round_triangle(a, b, c, corner_radius_m)
            }
        }
    }

    /// The bumper's frame in the body frame.
    #[must_use]
    pub fn pose_in_body(&self) -> Pose {
        let [x, y, z] = self.centre_in_body_m;
        Pose::from_translation(Vector::new(x, y, z))
    }

    /// The angle (degrees) between `normal_in_body` and the nearest of the
    /// triangle's outward edge normals reversed, i.e. how far the wall is from
    /// meeting a whole edge; `None` for the ball, which has no edges.
    #[must_use]
    pub fn edge_margin_deg(&self, normal_in_body: [f64; 2]) -> Option<f64> {
        let Outline::RoundedTriangle { corners_m, .. } = self.outline else {
            return None;
        };
        let towards_wall = [-normal_in_body[0], -normal_in_body[1]];
        (0..CHAINS)
            .map(|k| {
                let [ax, ay] = corners_m[k];
                let [bx, by] = corners_m[(k + 1) % CHAINS];
                // Counter-clockwise corners: the outward normal is the edge turned clockwise.
                let outward = [by - ay, ax - bx];
                angle_between_deg(outward, towards_wall)
            })
            .reduce(f64::min)
    }

    /// Where a wall with inward normal `normal_in_body` (from the wall into
    /// the robot) first touches the bumper: parry's contact query between
    /// the bumper and the wall's half-space placed behind it.
    ///
    /// # Errors
    /// The wall would meet a whole edge ([`TouchError::EdgeOn`]), or the
    /// query found no contact.
    pub fn wall_touch(&self, normal_in_body: [f64; 2]) -> Result<WallTouch, TouchError> {
        if let Some(margin_deg) = self.edge_margin_deg(normal_in_body)
            && margin_deg < EDGE_ON_MARGIN_DEG
        {
            return Err(TouchError::EdgeOn { margin_deg });
        }
        let n = Vector::new(normal_in_body[0], normal_in_body[1], 0.0).normalize();
        // The half-space's plane well behind the bumper: the deepest point
        // of the bumper along −n is then its first contact.
        let behind_m = 2.0 * self.outer_radius_m() + 1.0;
        let bumper = self.pose_in_body();
        let wall = Pose::from_translation(bumper.translation - n * behind_m);
        let contact = query::contact(
            &bumper,
            self.shape().as_ref(),
            &wall,
            &HalfSpace::new(n),
            2.0 * behind_m,
        )
        .ok()
        .flatten()
        .ok_or(TouchError::NoContact)?;
        let point = contact.point1;
        let [cx, cy, _] = self.centre_in_body_m;
        Ok(WallTouch {
            point_in_body_m: [point.x, point.y],
            reach_m: -((point.x - cx) * n.x + (point.y - cy) * n.y),
        })
    }

    /// The farthest the outline reaches from its centre (m): the radius
    /// for the ball, a corner's distance plus the corner radius otherwise.
    #[must_use]
    pub fn outer_radius_m(&self) -> f64 {
        match self.outline {
            Outline::Ball => self.radius_m,
            Outline::RoundedTriangle {
                corners_m,
                corner_radius_m,
            } => corners_m[0][0].hypot(corners_m[0][1]) + corner_radius_m,
        }
    }
}

/// An equilateral triangle of inradius `inradius_m` about the origin, its
/// corners counter-clockwise from `first_corner_deg` (a corner's distance
/// from the centre is twice the inradius).
fn triangle(inradius_m: f64, first_corner_deg: f64) -> [[f64; 2]; CHAINS] {
    [0.0, 120.0, 240.0].map(|turn: f64| {
        let (s, c) = (first_corner_deg + turn).to_radians().sin_cos();
        [2.0 * inradius_m * c, 2.0 * inradius_m * s]
    })
}

/// The angle between two plane vectors (degrees, in `[0, 180]`).
fn angle_between_deg(a: [f64; 2], b: [f64; 2]) -> f64 {
    let cross = a[0] * b[1] - a[1] * b[0];
    let dot = a[0] * b[0] + a[1] * b[1];
    cross.abs().atan2(dot).to_degrees()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bumper(shape: BumperShape) -> Bumper {
        let settings = EngineSettings {
            bumper: shape,
            ..EngineSettings::default()
        };
        Bumper::new(&RobotParams::default(), &settings, [0.0, 0.0]).expect("a valid bumper")
    }

    const TRIANGLE: BumperShape = BumperShape::RoundedTriangle {
        corner_radius_m: 0.03,
        first_corner_deg: 90.0,
    };

    /// Rounding in the query (parry's support point and the half-space
    /// arithmetic) on lengths of a few decimetres.
    const GEOMETRY_TOL_M: f64 = 1e-12;

    #[test]
    fn the_ball_touches_a_wall_along_its_normal_at_its_radius() {
        let b = bumper(BumperShape::Ball);
        let n = [0.6, -0.8];
        let touch = b.wall_touch(n).expect("a ball always touches");
        assert!((touch.reach_m - b.radius_m).abs() < GEOMETRY_TOL_M);
        assert!((touch.point_in_body_m[0] + b.radius_m * n[0]).abs() < GEOMETRY_TOL_M);
        assert!((touch.point_in_body_m[1] + b.radius_m * n[1]).abs() < GEOMETRY_TOL_M);
        assert_eq!(b.edge_margin_deg(n), None);
    }

    #[test]
    fn a_corner_reaches_twice_the_inradius_plus_the_corner_radius() {
        let b = bumper(TRIANGLE);
        // A wall ahead along +y meets the first corner head-on.
        let touch = b.wall_touch([0.0, -1.0]).expect("a corner");
        let expected = 2.0 * (b.radius_m - 0.03) + 0.03;
        assert!((touch.reach_m - expected).abs() < GEOMETRY_TOL_M);
        assert!(touch.point_in_body_m[0].abs() < GEOMETRY_TOL_M);
        assert!((b.edge_margin_deg([0.0, -1.0]).unwrap() - 60.0).abs() < 1e-9);
    }

    #[test]
    fn off_the_corner_the_contact_is_on_its_arc_off_the_line_of_travel() {
        let b = bumper(TRIANGLE);
        // Towards the wall at 60° from x: still the first corner's arc
        // (its normal cone spans 30°..150°), the point at V + ρ d.
        let d = [60f64.to_radians().cos(), 60f64.to_radians().sin()];
        let touch = b.wall_touch([-d[0], -d[1]]).expect("a corner");
        let corner_y = 2.0 * (b.radius_m - 0.03);
        assert!((touch.point_in_body_m[0] - 0.03 * d[0]).abs() < GEOMETRY_TOL_M);
        assert!((touch.point_in_body_m[1] - corner_y - 0.03 * d[1]).abs() < GEOMETRY_TOL_M);
        assert!((touch.reach_m - (corner_y * d[1] + 0.03)).abs() < GEOMETRY_TOL_M);
    }

    #[test]
    fn the_triangle_contains_the_ball_and_its_inscribed_circle_is_the_balls() {
        let b = bumper(TRIANGLE);
        for k in 0..360 {
            let a = f64::from(k).to_radians();
            let touch = b.wall_touch([a.cos(), a.sin()]);
            match touch {
                Ok(t) => assert!(t.reach_m >= b.radius_m - GEOMETRY_TOL_M),
                Err(TouchError::EdgeOn { margin_deg }) => {
                    assert!(margin_deg < EDGE_ON_MARGIN_DEG);
                }
                Err(e) => panic!("{e}"),
            }
        }
        // Face-on (towards an edge's normal, at −90°): refused.
        assert!(matches!(
            b.wall_touch([0.0, 1.0]),
            Err(TouchError::EdgeOn { .. })
        ));
    }

    #[test]
    fn a_corner_radius_at_the_balls_radius_is_refused_by_name() {
        let settings = EngineSettings {
            bumper: BumperShape::RoundedTriangle {
                corner_radius_m: 10.0,
                first_corner_deg: 90.0,
            },
            ..EngineSettings::default()
        };
        let err = Bumper::new(&RobotParams::default(), &settings, [0.0, 0.0]).unwrap_err();
        assert_eq!(err.field, "bumper.corner_radius_m");
    }
}
