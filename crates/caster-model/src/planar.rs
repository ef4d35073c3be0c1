//! Planar rotations, written once (the wall normal, the contact point and
//! the bumper between body and world frames).

/// `v` turned counter-clockwise by `angle_rad`: `R(angle) v`, so
/// `world_from_body` at heading β is `rotate(β, ·)` and `body_from_world`
/// is `rotate(−β, ·)`.
#[must_use]
pub fn rotate(angle_rad: f64, v: [f64; 2]) -> [f64; 2] {
    let (s, c) = angle_rad.sin_cos();
    [c * v[0] - s * v[1], s * v[0] + c * v[1]]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_quarter_turn_takes_x_to_y() {
        let [x, y] = rotate(std::f64::consts::FRAC_PI_2, [1.0, 0.0]);
        assert!(x.abs() < 1e-15 && (y - 1.0).abs() < 1e-15);
    }

    #[test]
    fn turning_back_undoes_a_turn_and_keeps_the_length() {
        let v = [0.3, -1.7];
        let [x, y] = rotate(-0.9, rotate(0.9, v));
        assert!((x - v[0]).abs() < 1e-15 && (y - v[1]).abs() < 1e-15);
        let w = rotate(2.1, v);
        assert!((w[0].hypot(w[1]) - v[0].hypot(v[1])).abs() < 1e-15);
    }
}
