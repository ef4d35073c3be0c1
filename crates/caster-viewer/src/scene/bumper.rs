//! The bumper drawn in 3D: a ball, or a rounded triangle's outline.

#[allow(clippy::wildcard_imports)]
use super::*;

/// The bumper in the platform's frame: the ball as a translucent ball, the
/// rounded triangle as its outline at the bumper's height.
pub(super) fn log_bumper(rec: &rerun::RecordingStream, bumper: &Bumper) -> Result<(), ViewerError> {
    let f = |x: f64| x as f32;
    let [bx, by, bz] = bumper.centre_in_body_m;
    let colour = rerun::Color::from_unmultiplied_rgba(80, 140, 220, 60);
    match bumper.outline {
        Outline::Ball => rec.log_static(
            "world/robot/platform/bumper",
            &rerun::Ellipsoids3D::from_centers_and_radii(
                [[f(bx), f(by), 0.0]],
                [f(bumper.radius_m)],
            )
            .with_colors([colour]),
        )?,
        Outline::RoundedTriangle {
            corners_m,
            corner_radius_m,
        } => {
            let outline = rounded_triangle_outline(&corners_m, corner_radius_m)
                .into_iter()
                .map(|[x, y]| [f(bx + x), f(by + y), f(bz)]);
            rec.log_static(
                "world/robot/platform/bumper",
                &rerun::LineStrips3D::new([outline.collect::<Vec<_>>()])
                    .with_colors([rerun::Color::from_rgb(80, 140, 220)]),
            )?;
        }
    }
    Ok(())
}

/// Points around a rounded triangle, closed: each corner's arc (over its
/// normal cone, between its two edges' normals) then the straight edge to
/// the next arc.
fn rounded_triangle_outline(corners_m: &[[f64; 2]; 3], corner_radius_m: f64) -> Vec<[f64; 2]> {
    const ARC_POINTS: usize = 12;
    let mut points = Vec::with_capacity(3 * ARC_POINTS + 1);
    for k in 0..3 {
        let [cx, cy] = corners_m[k];
        let [px, py] = corners_m[(k + 2) % 3];
        let [nx, ny] = corners_m[(k + 1) % 3];
        // Outward normals of the incoming and outgoing edges (counter-clockwise corners).
        let start = (-(cx - px)).atan2(cy - py);
        let end = (-(nx - cx)).atan2(ny - cy);
        let sweep = (end - start).rem_euclid(std::f64::consts::TAU);
        for j in 0..ARC_POINTS {
            let a = start + sweep * j as f64 / (ARC_POINTS - 1) as f64;
            points.push([
                cx + corner_radius_m * a.cos(),
                cy + corner_radius_m * a.sin(),
            ]);
        }
    }
    points.push(points[0]);
    points
}
