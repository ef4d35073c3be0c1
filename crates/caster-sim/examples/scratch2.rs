use caster_model::*;
use nalgebra::Vector3;
fn steady(params: &RobotParams, icr: [f64;2], omega: f64) -> [f64;3] {
    std::array::from_fn(|i| {
        let [ax, ay] = params.steering_axis_in_body(i);
        let (dx, dy) = (ax - icr[0], ay - icr[1]);
        let dn = dx.hypot(dy); let delta = dy.atan2(dx);
        let alpha = (-params.d_m / dn).acos();
        let va = [-omega * dy, omega * dx];
        let cands = [delta + alpha, delta - alpha];
        let psi = cands.into_iter().find(|p| p.cos()*va[0] + p.sin()*va[1] < 0.0).unwrap();
        -psi
    })
}
fn main() {
    let p = RobotParams::default();
    for icr in [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [0.3, 0.2]] {
        let omega = 1.0;
        let phi = steady(&p, icr, omega);
        let u = Vector3::new(omega * icr[1], -omega * icr[0], omega);
        let rates = kinematics::chain_rates(&p, &phi, &u);
        let f = operational::operational_force(&p, &phi, &u, &Vector3::zeros(), WheelDynamics::Included, ChainPower::Corrected);
        // free motion accel: I udot = -quad
        let i = operational::operational_inertia(&p, &phi, WheelDynamics::Included);
        let udot = -i.try_inverse().unwrap() * f;
        println!("icr {icr:?} phi {:?} phidot {:?} T_u {:?} free udot {:?}", phi.map(|x| x.to_degrees()), rates.map(|r| r[2]), f.as_slice(), udot.as_slice());
    }
}
