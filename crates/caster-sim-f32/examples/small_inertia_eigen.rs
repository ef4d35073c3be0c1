//! The smallest reproduction of a Rapier/parry behaviour the harness found
//! (`docs/upstream/parry-small-inertia-eigenvectors.md`): an inertia tensor
//! given as a matrix (`MassProperties::with_inertia_matrix`, what
//! `rapier3d-urdf` does with every `<inertia>`) loses its principal axes
//! when its moments are small. The same diagonal tensor, scaled from 1 down
//! to 1e-7 kg·m², is decomposed and rebuilt; below about 1e-5 kg·m² the
//! rebuilt tensor is a permutation of the one given. Needs only rapier3d.
//!
//! `cargo run -p caster-sim-f32 --example small_inertia_eigen`

use rapier3d::math::{Matrix, Vector};
use rapier3d::prelude::MassProperties;

fn main() {
    // Table 1's steering link (along, across, vertical), normalized.
    let shape = [8.438, 11.042, 2.604];
    println!("scale (kg·m²)  given (along, across, vertical)  rebuilt by parry  ok");
    for k in 0..=7 {
        let scale = 10f32.powi(-k);
        let given = Vector::new(shape[0], shape[1], shape[2]) * scale;
        let mp =
            MassProperties::with_inertia_matrix(Vector::ZERO, 1.0, Matrix::from_diagonal(given));
        let rebuilt = mp.reconstruct_inertia_matrix();
        let diag = Vector::new(rebuilt.x_axis.x, rebuilt.y_axis.y, rebuilt.z_axis.z);
        let ok = (diag - given).abs().max_element() <= 1e-5 * given.max_element();
        println!(
            "1e-{k}          ({:.4e}, {:.4e}, {:.4e})  ({:.4e}, {:.4e}, {:.4e})  {}",
            given.x,
            given.y,
            given.z,
            diag.x,
            diag.y,
            diag.z,
            if ok { "yes" } else { "NO: axes permuted" }
        );
    }
}
