//! The reproduction of Section 5 as a recording: the operational forces,
//! the impulse geometry and the tracking runs as plots.

use caster_reproduce::{FORCE_MODELS, Reproduction};

use crate::{Recorder, Sink, ViewerError};

/// Record the series of `rp` into `sink`.
///
/// # Errors
/// [`ViewerError::Rerun`] if the recording cannot be made.
pub fn record_reproduction(rp: &Reproduction, sink: &Sink) -> Result<(), ViewerError> {
    let rec = Recorder::open("reproduce", "", sink)?;
    for model in FORCE_MODELS {
        for comp in ["fx", "fy", "mz"] {
            rec.name_series(
                &format!("plots/forces/{comp}/{model}"),
                &format!("{comp} {model}"),
            )?;
        }
    }
    for (k, r) in rp.forces.iter().enumerate() {
        rec.set_time(k as u64, r.t_s);
        for (m, model) in FORCE_MODELS.iter().enumerate() {
            for (c, comp) in ["fx", "fy", "mz"].iter().enumerate() {
                rec.scalar(&format!("plots/forces/{comp}/{model}"), r.forces[m][c])?;
            }
        }
    }
    for g in &rp.geometry {
        let path = format!(
            "plots/impulse_geometry/phi_{}_{}_{}",
            g.phi_deg[0], g.phi_deg[1], g.phi_deg[2]
        );
        // directions are whole degrees in [0, 360): the cast is exact
        rec.set_time(g.direction_deg as u64, g.direction_deg);
        rec.scalar(&format!("{path}/exact"), g.exact_n_s)?;
        rec.scalar(&format!("{path}/incomplete"), g.incomplete_n_s)?;
        rec.scalar(&format!("{path}/rapier"), g.rapier_n_s)?;
    }
    if let Some(rows) = &rp.tracking {
        for (k, r) in rows.iter().enumerate() {
            rec.set_time(k as u64, r.t_s);
            for (name, p) in [
                ("desired", r.desired),
                ("exact_ff", r.exact_ff),
                ("incomplete_ff", r.incomplete_ff),
            ] {
                rec.scalar(&format!("plots/tracking/{name}/x"), p[0])?;
                rec.scalar(&format!("plots/tracking/{name}/y"), p[1])?;
                rec.point(&format!("world/tracking/{name}"), [p[0], p[1], 0.0], 0.01)?;
            }
        }
    }
    rec.flush()
}
