//! The seven bodies in 3D at the instant of impact: their Jacobians, the
//! 12×12 mass matrix and the contact Jacobians, all derived here from
//! positions and rotation axes (no formula of the paper's planar model).
//!
//! Frame: the platform's body frame at the impact instant, origin at the
//! steering-joint plane's centre `C`, `z` up; the platform is level and the
//! wheels touch the ground `z = −(r + h)`.

use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

use crate::kinematics::CHAINS;
use crate::params::RobotParams;

/// Number of generalized velocities.
pub const NV: usize = 12;
/// A generalized velocity `ν = (v_C, ω, φ̇1..3, ψ̇1..3)`.
pub type Velocity = SVector<f64, NV>;
/// The mass matrix.
pub type MassMatrix = SMatrix<f64, NV, NV>;
/// A 3×12 Jacobian (a point's velocity, a body's angular velocity, a contact's
/// velocity).
pub type Jacobian3 = SMatrix<f64, 3, NV>;

/// Index of the first component of `v_C`, the velocity of `C`.
pub const LINEAR: usize = 0;
/// Index of the first component of the platform's angular velocity `ω`.
pub const ANGULAR: usize = 3;

/// Index of the steering rate `φ̇_i`: the link turns at `ω − φ̇_i ẑ`, so the
/// link heading is `β − φ_i` as in the planar model.
#[must_use]
pub const fn steer(chain: usize) -> usize {
    6 + chain
}

/// Index of the wheel spin `ψ̇_i` about the axle `a_i = ẑ × u_i`.
#[must_use]
pub const fn spin(chain: usize) -> usize {
    9 + chain
}

/// The 3D mass properties the spatial model uses beyond [`RobotParams`]'s
/// planar ones, each a documented function of it by default.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpatialGeometry {
    /// Platform roll and pitch inertia about its centre of mass (kg·m²);
    /// default [`RobotParams::platform_inertia_roll_pitch_kg_m2`].
    pub platform_roll_pitch_inertia_kg_m2: f64,
}

impl SpatialGeometry {
    /// The defaults of `params`.
    #[must_use]
    pub fn of(params: &RobotParams) -> Self {
        Self {
            platform_roll_pitch_inertia_kg_m2: params.platform_inertia_roll_pitch_kg_m2(),
        }
    }
}

/// One rigid body: mass, centre of mass (from `C`), inertia about the centre
/// of mass in the body frame, and its Jacobians at the centre of mass.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Body {
    pub mass_kg: f64,
    pub inertia_kg_m2: Matrix3<f64>,
    pub linear: Jacobian3,
    pub angular: Jacobian3,
}

/// `[p]×`, so that `[p]× q = p × q`.
fn skew(p: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -p.z, p.y, p.z, 0.0, -p.x, -p.y, p.x, 0.0)
}

/// The chain's geometry at steering angle `φ_i`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ChainGeometry {
    /// Steering axis `A_i` in the joint plane (from `C`).
    pub axis: Vector3<f64>,
    /// Link direction `u_i = (cos φ_i, −sin φ_i, 0)`: from `A_i` towards the wheel.
    pub along: Vector3<f64>,
    /// Axle `a_i = ẑ × u_i`.
    pub axle: Vector3<f64>,
    /// Wheel centre `W_i = A_i + d u_i − h ẑ`.
    pub wheel_centre: Vector3<f64>,
    /// Link centre of mass `A_i + (d − p) u_i − (h/2) ẑ`.
    pub link_centre: Vector3<f64>,
    /// Ground contact point `W_i − r ẑ`.
    pub contact: Vector3<f64>,
}

impl ChainGeometry {
    pub fn new(params: &RobotParams, chain: usize, phi_rad: f64) -> Self {
        let [ax, ay] = params.steering_axis_in_body(chain);
        let axis = Vector3::new(ax, ay, 0.0);
        let (s, c) = phi_rad.sin_cos();
        let along = Vector3::new(c, -s, 0.0);
        let axle = Vector3::z().cross(&along);
        let wheel_centre = axis + along * params.d_m - Vector3::z() * params.h_m;
        let link_centre =
            axis + along * (params.d_m - params.p_m) - Vector3::z() * (params.h_m / 2.0);
        let contact = wheel_centre - Vector3::z() * params.r_m;
        Self {
            axis,
            along,
            axle,
            wheel_centre,
            link_centre,
            contact,
        }
    }

    /// Rotation from the chain frame (`u_i`, `a_i`, `ẑ`) to the body frame.
    fn rotation(&self) -> Matrix3<f64> {
        Matrix3::from_columns(&[self.along, self.axle, Vector3::z()])
    }
}

/// Velocity Jacobian of a point fixed on the platform, `v + ω × q`.
pub(crate) fn platform_point(q: &Vector3<f64>) -> Jacobian3 {
    let mut j = Jacobian3::zeros();
    j.fixed_view_mut::<3, 3>(0, LINEAR)
        .copy_from(&Matrix3::identity());
    j.fixed_view_mut::<3, 3>(0, ANGULAR).copy_from(&(-skew(q)));
    j
}

/// Velocity Jacobian of a point fixed on link `i`: the platform's, plus the
/// steering rotation `−φ̇_i ẑ` about the axis through `A_i`.
pub(crate) fn link_point(chain: &ChainGeometry, i: usize, q: &Vector3<f64>) -> Jacobian3 {
    let mut j = platform_point(q);
    let col = -Vector3::z().cross(&(q - chain.axis));
    j.fixed_view_mut::<3, 1>(0, steer(i)).copy_from(&col);
    j
}

/// Velocity Jacobian of a point fixed on wheel `i`: the link's, plus the spin
/// `ψ̇_i a_i` about the axle through `W_i`.
pub(crate) fn wheel_point(chain: &ChainGeometry, i: usize, q: &Vector3<f64>) -> Jacobian3 {
    let mut j = link_point(chain, i, q);
    let col = chain.axle.cross(&(q - chain.wheel_centre));
    j.fixed_view_mut::<3, 1>(0, spin(i)).copy_from(&col);
    j
}

pub(crate) fn angular_jacobian(chain: Option<(&ChainGeometry, usize)>, wheel: bool) -> Jacobian3 {
    let mut j = Jacobian3::zeros();
    j.fixed_view_mut::<3, 3>(0, ANGULAR)
        .copy_from(&Matrix3::identity());
    if let Some((geometry, i)) = chain {
        j.fixed_view_mut::<3, 1>(0, steer(i))
            .copy_from(&(-Vector3::z()));
        if wheel {
            j.fixed_view_mut::<3, 1>(0, spin(i))
                .copy_from(&geometry.axle);
        }
    }
    j
}

/// The platform's centre of mass (from `C`): on the vertical through `C`,
/// at [`RobotParams::platform_com_offset_m`].
pub(crate) fn platform_centre(params: &RobotParams) -> Vector3<f64> {
    Vector3::new(0.0, 0.0, params.platform_com_offset_m())
}

/// The seven bodies: platform, then link and wheel of each chain.
pub(crate) fn bodies(
    params: &RobotParams,
    geometry: &SpatialGeometry,
    chains: &[ChainGeometry; CHAINS],
) -> Vec<Body> {
    let i_rp = geometry.platform_roll_pitch_inertia_kg_m2;
    let mut out = vec![Body {
        mass_kg: params.platform_mass_kg,
        inertia_kg_m2: Matrix3::from_diagonal(&Vector3::new(
            i_rp,
            i_rp,
            params.platform_inertia_vertical_kg_m2(),
        )),
        linear: platform_point(&platform_centre(params)),
        angular: angular_jacobian(None, false),
    }];
    for (i, chain) in chains.iter().enumerate() {
        let rot = chain.rotation();
        let inertia = |principal: [f64; 3]| {
            rot * Matrix3::from_diagonal(&Vector3::from(principal)) * rot.transpose()
        };
        out.push(Body {
            mass_kg: params.link_mass_kg,
            inertia_kg_m2: inertia(params.link_inertia_kg_m2),
            linear: link_point(chain, i, &chain.link_centre),
            angular: angular_jacobian(Some((chain, i)), false),
        });
        out.push(Body {
            mass_kg: params.wheel_mass_kg,
            inertia_kg_m2: inertia(params.wheel_inertia_kg_m2),
            linear: wheel_point(chain, i, &chain.wheel_centre),
            angular: angular_jacobian(Some((chain, i)), true),
        });
    }
    out
}

/// `M = Σ m J_vᵀJ_v + J_ωᵀ I J_ω`: twice the kinetic energy's quadratic form.
pub(crate) fn mass_matrix(bodies: &[Body]) -> MassMatrix {
    bodies.iter().fold(MassMatrix::zeros(), |acc, b| {
        acc + b.linear.transpose() * b.linear * b.mass_kg
            + b.angular.transpose() * b.inertia_kg_m2 * b.angular
    })
}
