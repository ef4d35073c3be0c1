//! The columns of a sweep's CSV, as one fixed set: the inputs, then the
//! results, each with its name. Relative errors are signed,
//! `(J − J_exact)/J_exact`; twist errors are `|(Δv_x, Δv_y, Δω·R_b)| / |v_C⁻|`
//! as in scenes.

use crate::Input;

/// One numeric column of a sweep's CSV (after `point`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Column {
    /// An input of the point.
    Input(Input),
    /// Condition number of the actuator Jacobian at the point.
    ActuatorCondition,
    /// The exact model's impulse (N·s).
    ExactImpulse,
    /// The exact model's effective mass (kg).
    ExactMass,
    /// The exact model's energy lost (J).
    ExactEnergy,
    /// The impulse without wheel dynamics (N·s).
    IncompleteImpulse,
    /// Without wheel dynamics vs exact, relative.
    IncompleteRel,
    /// Without wheel dynamics: post-impact twist error.
    IncompleteTwist,
    /// The independent Lagrangian vs exact, relative.
    LagrangianRel,
    /// The engine's impulse (N·s).
    SimImpulse,
    /// The engine vs exact, relative.
    SimRel,
    /// The engine vs the two-mass explanation, relative.
    TwoMassRel,
    /// The engine's post-impact twist error.
    SimTwist,
    /// The engine's effective restitution.
    SimRestitution,
    /// The spatial model's wall impulse (N·s), free root only.
    SpatialImpulse,
    /// The exact (planar) model vs the spatial one, relative: how far the
    /// paper's impulse is off for a free robot.
    ExactVsSpatialRel,
    /// How many wheels the spatial model lifts off the ground.
    SpatialLifted,
    /// How many wheels slip at some instant of the spatial impact.
    SpatialSlipped,
    /// The engine vs the spatial model, relative (free root).
    SimVsSpatialRel,
}

/// The results, in CSV order after the inputs.
const RESULTS: [Column; 18] = [
    Column::ActuatorCondition,
    Column::ExactImpulse,
    Column::ExactMass,
    Column::ExactEnergy,
    Column::IncompleteImpulse,
    Column::IncompleteRel,
    Column::IncompleteTwist,
    Column::LagrangianRel,
    Column::SimImpulse,
    Column::SimRel,
    Column::TwoMassRel,
    Column::SimTwist,
    Column::SimRestitution,
    Column::SpatialImpulse,
    Column::ExactVsSpatialRel,
    Column::SpatialLifted,
    Column::SpatialSlipped,
    Column::SimVsSpatialRel,
];

/// Number of numeric columns.
pub const COLUMN_COUNT: usize = Input::ALL.len() + RESULTS.len();

const fn all() -> [Column; COLUMN_COUNT] {
    let mut out = [Column::ActuatorCondition; COLUMN_COUNT];
    let mut k = 0;
    while k < Input::ALL.len() {
        out[k] = Column::Input(Input::ALL[k]);
        k += 1;
    }
    while k < COLUMN_COUNT {
        out[k] = RESULTS[k - Input::ALL.len()];
        k += 1;
    }
    out
}

const fn names() -> [&'static str; COLUMN_COUNT] {
    let mut out = [""; COLUMN_COUNT];
    let mut k = 0;
    while k < COLUMN_COUNT {
        out[k] = Column::ALL[k].name();
        k += 1;
    }
    out
}

/// The names of [`Column::ALL`], in order.
pub const COLUMNS: [&str; COLUMN_COUNT] = names();

impl Column {
    /// Every column, in CSV order.
    pub const ALL: [Self; COLUMN_COUNT] = all();

    /// Its position in [`Column::ALL`] (and in [`crate::Row::values`]).
    #[must_use]
    pub const fn index(self) -> usize {
        match self {
            Self::Input(i) => i.index(),
            Self::ActuatorCondition => 13,
            Self::ExactImpulse => 14,
            Self::ExactMass => 15,
            Self::ExactEnergy => 16,
            Self::IncompleteImpulse => 17,
            Self::IncompleteRel => 18,
            Self::IncompleteTwist => 19,
            Self::LagrangianRel => 20,
            Self::SimImpulse => 21,
            Self::SimRel => 22,
            Self::TwoMassRel => 23,
            Self::SimTwist => 24,
            Self::SimRestitution => 25,
            Self::SpatialImpulse => 26,
            Self::ExactVsSpatialRel => 27,
            Self::SpatialLifted => 28,
            Self::SpatialSlipped => 29,
            Self::SimVsSpatialRel => 30,
        }
    }

    /// Its name in the CSV header, summaries and heat-map file names.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::Input(i) => i.name(),
            Self::ActuatorCondition => "actuator_condition",
            Self::ExactImpulse => "exact_impulse_n_s",
            Self::ExactMass => "exact_effective_mass_kg",
            Self::ExactEnergy => "exact_energy_lost_j",
            Self::IncompleteImpulse => "incomplete_impulse_n_s",
            Self::IncompleteRel => "incomplete_rel_error",
            Self::IncompleteTwist => "incomplete_twist_rel_error",
            Self::LagrangianRel => "lagrangian_rel_error",
            Self::SimImpulse => "sim_impulse_n_s",
            Self::SimRel => "sim_rel_error",
            Self::TwoMassRel => "two_mass_rel_error",
            Self::SimTwist => "sim_twist_rel_error",
            Self::SimRestitution => "sim_effective_restitution",
            Self::SpatialImpulse => "spatial_impulse_n_s",
            Self::ExactVsSpatialRel => "exact_vs_spatial_rel_error",
            Self::SpatialLifted => "spatial_lifted_wheels",
            Self::SpatialSlipped => "spatial_slipped_wheels",
            Self::SimVsSpatialRel => "sim_vs_spatial_rel_error",
        }
    }

    /// The column of a name.
    #[must_use]
    pub fn by_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|c| c.name() == name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A column whose index and place in `ALL` disagree would shift every
    /// value after it in the CSV.
    #[test]
    fn every_column_sits_at_its_index_and_the_inputs_come_first() {
        for (k, c) in Column::ALL.iter().enumerate() {
            assert_eq!(c.index(), k, "{}", c.name());
            assert_eq!(Column::by_name(c.name()), Some(*c));
        }
        for (k, i) in Input::ALL.iter().enumerate() {
            assert_eq!(COLUMNS[k], i.name());
        }
        let mut names = COLUMNS.to_vec();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), COLUMN_COUNT, "names are unique");
    }
}
