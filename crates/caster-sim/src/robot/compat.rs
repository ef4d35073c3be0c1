//! What differs between the `rapier3d-f64` releases this source builds
//! against (`adapters/rapier`, `scripts/install-rapier.sh`): each read or
//! write that changed, in one module per release range chosen by a cfg
//! that only the adapter's build script sets (`rapier_before_0_34`,
//! `rapier_before_0_35`). In
//! this workspace no cfg is set: every function is the linked release's
//! own field or method.
//!
//! Before 0.35 Rapier has one contact softness for every contact (0.35
//! split off `static_contact_softness` for contacts with fixed bodies, all
//! of this robot's), and neither contact recycling, nor clustering, nor
//! friction in the bias pass: those read as `None` (not in the release),
//! and setting recycling changes nothing there.

pub(super) use multibody::*;
pub(super) use release::*;

/// The multibody's DoF index and armature: from 0.34.
#[cfg(not(rapier_before_0_34))]
mod multibody {
    use rapier3d_f64::prelude::*;

    /// Where link `link`'s DoFs start in the multibody's generalized
    /// velocity (its assembly id).
    pub(in crate::robot) fn assembly_id(mb: &Multibody, link: usize) -> Option<usize> {
        mb.link(link).map(MultibodyLink::assembly_id)
    }

    /// The armature Rapier adds to DoF `i`'s diagonal.
    pub(in crate::robot) fn armature(mb: &Multibody, i: usize) -> f64 {
        mb.armature()[i]
    }
}

/// Before 0.34: the assembly id is not public (it is the DoFs of the links
/// before, in link order: `Multibody`'s own numbering), and there is no
/// armature.
#[cfg(rapier_before_0_34)]
mod multibody {
    use rapier3d_f64::prelude::*;

    /// Where link `link`'s DoFs start: the DoFs of every link before it.
    pub(in crate::robot) fn assembly_id(mb: &Multibody, link: usize) -> Option<usize> {
        mb.link(link)?;
        (0..link)
            .map(|j| mb.link(j).map(|l| l.joint().ndofs()))
            .sum()
    }

    /// No armature before 0.34.
    pub(in crate::robot) fn armature(_mb: &Multibody, _i: usize) -> f64 {
        0.0
    }
}

/// 0.35.0-beta.0 and later.
#[cfg(not(rapier_before_0_35))]
mod release {
    use rapier3d_f64::prelude::*;

    /// The softness of a contact with a fixed body (the ground, a wall).
    pub(in crate::robot) fn static_softness(
        ip: &IntegrationParameters,
    ) -> &SpringCoefficients<f64> {
        &ip.static_contact_softness
    }

    /// [`static_softness`], to set.
    pub(in crate::robot) fn static_softness_mut(
        ip: &mut IntegrationParameters,
    ) -> &mut SpringCoefficients<f64> {
        &mut ip.static_contact_softness
    }

    /// `static_contact_softness` as recorded (natural frequency, damping
    /// ratio).
    pub(in crate::robot) fn static_softness_record(ip: &IntegrationParameters) -> Option<[f64; 2]> {
        let s = &ip.static_contact_softness;
        Some([s.natural_frequency, s.damping_ratio])
    }

    /// Contact recycling, contact clustering and friction in the bias pass.
    pub(in crate::robot) fn contact_switches(ip: &IntegrationParameters) -> [Option<bool>; 3] {
        [
            Some(ip.contact_recycling),
            Some(ip.contact_clustering),
            Some(ip.friction_in_bias_pass),
        ]
    }

    /// Rapier's default contact recycling.
    pub(in crate::robot) fn default_contact_recycling(_scene: bool) -> bool {
        IntegrationParameters::default().contact_recycling
    }

    /// Set contact recycling.
    pub(in crate::robot) fn set_contact_recycling(ip: &mut IntegrationParameters, on: bool) {
        ip.contact_recycling = on;
    }

    /// The manifolds the constraint solver saw (the contact clusters where
    /// clustering applied).
    pub(in crate::robot) fn solver_manifolds(pair: &ContactPair) -> &[ContactManifold] {
        pair.solver_manifolds()
    }

    /// The pose of the manifold's sub-shape on collider 1 or 2, if any.
    pub(in crate::robot) fn subshape_pos(m: &ContactManifold, first: bool) -> Option<&Pose> {
        if first {
            m.subshape_pos1()
        } else {
            m.subshape_pos2()
        }
    }
}

/// Releases before 0.35.
#[cfg(rapier_before_0_35)]
mod release {
    use rapier3d_f64::prelude::*;

    /// The softness of every contact, a fixed body's included.
    pub(in crate::robot) fn static_softness(
        ip: &IntegrationParameters,
    ) -> &SpringCoefficients<f64> {
        &ip.contact_softness
    }

    /// [`static_softness`], to set.
    pub(in crate::robot) fn static_softness_mut(
        ip: &mut IntegrationParameters,
    ) -> &mut SpringCoefficients<f64> {
        &mut ip.contact_softness
    }

    /// Not in the release: `contact_softness`, recorded beside it, is in force.
    pub(in crate::robot) fn static_softness_record(
        _ip: &IntegrationParameters,
    ) -> Option<[f64; 2]> {
        None
    }

    /// None of the three is in the release.
    pub(in crate::robot) fn contact_switches(_ip: &IntegrationParameters) -> [Option<bool>; 3] {
        [None; 3]
    }

    /// Not in the release: the scene's value, which changes nothing.
    pub(in crate::robot) fn default_contact_recycling(scene: bool) -> bool {
        scene
    }

    /// Not in the release: nothing to set.
    pub(in crate::robot) fn set_contact_recycling(_ip: &mut IntegrationParameters, _on: bool) {}

    /// Every manifold (no clustering before 0.35).
    pub(in crate::robot) fn solver_manifolds(pair: &ContactPair) -> &[ContactManifold] {
        &pair.manifolds
    }

    /// The pose of the manifold's sub-shape on collider 1 or 2, if any.
    pub(in crate::robot) fn subshape_pos(m: &ContactManifold, first: bool) -> Option<&Pose> {
        if first {
            m.subshape_pos1.as_ref()
        } else {
            m.subshape_pos2.as_ref()
        }
    }
}
