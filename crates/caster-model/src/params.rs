//! The one parameters type shared by every crate: [`RobotParams`].
//!
//! Defaults are Table 1 of the paper. Where the paper is silent the default is
//! a documented choice (see `docs/model.md`, "Choices where the paper is silent"):
//!
//! * `p_m = d/2`: the offset link's centre of mass lies half-way between the
//!   wheel axis and the steering axis (Eq. 34 names `p` but never gives it).
//! * The vertical-axis inertias of the wheel and of the link are the *third*
//!   diagonal entries of Table 1; the wheel's spin inertia is the *second*.
//! * `platform_radius_m = 0.1`: with `m_pl = 5 kg`, Eq. (47) gives the printed
//!   `½ m_pl R² = 0.025 kg·m²` of Section 5.

use std::path::Path;

use serde::{Deserialize, Serialize};

/// Geometry, masses and inertias of the robot, SI units on every field.
///
/// Body frame: origin at the platform centre `C`, `x` along `i`, `y` along `j`,
/// `z` up. The steering axes stand at `A1 = (-l/2, -a)`, `A2 = (l/2, -a)` and
/// `A3 = (0, b)` (read off the vectors `A_iC` of Eqs. 4–6).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RobotParams {
    /// `l`: distance between the steering axes of chains 1 and 2, along `x` (m).
    pub l_m: f64,
    /// `a`: distance from `C` back to the line of steering axes 1 and 2, along `-y` (m).
    pub a_m: f64,
    /// `b`: distance from `C` to steering axis 3, along `+y` (m).
    pub b_m: f64,
    /// `h`: height of the steering joint above the wheel centre (m). Unused by the planar model.
    pub h_m: f64,
    /// `d`: caster offset, horizontal distance from steering axis to wheel centre (m).
    pub d_m: f64,
    /// `r`: wheel radius (m).
    pub r_m: f64,
    /// `p`: horizontal distance from the wheel centre to the link's centre of mass,
    /// towards the steering axis (m). Not given by the paper: default `d/2`.
    pub p_m: f64,
    /// `R`: platform radius used by Eq. (47), `I_z = ½ m_pl R²` (m). Default 0.1.
    pub platform_radius_m: f64,
    /// `m_1`: mass of one wheel (kg).
    pub wheel_mass_kg: f64,
    /// `m_2`: mass of one offset (steering) link (kg).
    pub link_mass_kg: f64,
    /// `m_pl`: mass of the platform (kg); its centre of mass is at `C`.
    pub platform_mass_kg: f64,
    /// Wheel inertia tensor about its centre, principal axes
    /// `[rolling direction, axle (spin), vertical]` (kg·m²). Table 1.
    pub wheel_inertia_kg_m2: [f64; 3],
    /// Offset-link inertia tensor about its centre of mass, principal axes
    /// `[along the link, across the link, vertical]` (kg·m²). Table 1.
    pub link_inertia_kg_m2: [f64; 3],
    /// Height above the ground of the bumper's wall contact (m). Used by the
    /// spatial impact model and the simulated bumper; unused by the planar
    /// model. Left out: the platform height `r + h`, where the bumper's
    /// centre sits (see [`RobotParams::bumper_contact_height_m`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bumper_height_m: Option<f64>,
    /// Height above the ground of the platform's centre of mass (m). The
    /// planar model never sees it (it moves only horizontally); the spatial
    /// model and the simulated platform do. Left out: the platform height
    /// `r + h`, the centre of mass at `C` (see
    /// [`RobotParams::platform_com_offset_m`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub platform_com_height_m: Option<f64>,
}

impl Default for RobotParams {
    /// Table 1 of the paper, with the documented choices for `p` and `R`.
    fn default() -> Self {
        let d_m = 0.025;
        Self {
            l_m: 0.173,
            a_m: 0.05,
            b_m: 0.1,
            h_m: 0.045,
            d_m,
            r_m: 0.025,
            p_m: d_m / 2.0,
            platform_radius_m: 0.1,
            wheel_mass_kg: 0.5,
            link_mass_kg: 0.05,
            platform_mass_kg: 5.0,
            wheel_inertia_kg_m2: [0.7813e-4, 1.5625e-4, 0.7813e-4],
            link_inertia_kg_m2: [8.438e-6, 11.042e-6, 2.604e-6],
            bumper_height_m: None,
            platform_com_height_m: None,
        }
    }
}

/// What went wrong reading or checking a [`RobotParams`].
#[derive(Debug, Clone, thiserror::Error, PartialEq)]
pub enum ParamsError {
    /// A field holds a value outside its allowed range.
    #[error("robot parameter `{field}` = {value}: expected {expected}")]
    Invalid {
        /// The TOML key / struct field.
        field: String,
        /// The offending value.
        value: f64,
        /// The allowed range, in words.
        expected: &'static str,
    },
    /// The file could not be read.
    #[error("cannot read robot parameters from {path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// The operating system's message.
        message: String,
    },
    /// The TOML is malformed, has an unknown key or a wrong type.
    #[error("{path}: {message}")]
    Parse {
        /// The file (or `<string>`).
        path: String,
        /// The TOML parser's message, with line, column and key.
        message: String,
    },
}

impl RobotParams {
    /// Vertical-axis inertia of one wheel, `I_z1` of Eq. (40) (third entry of Table 1).
    #[must_use]
    pub fn wheel_inertia_vertical_kg_m2(&self) -> f64 {
        self.wheel_inertia_kg_m2[2]
    }

    /// Spin inertia of one wheel about its axle (second entry of Table 1).
    #[must_use]
    pub fn wheel_inertia_spin_kg_m2(&self) -> f64 {
        self.wheel_inertia_kg_m2[1]
    }

    /// Vertical-axis inertia of one offset link, `I_z2` of Eq. (40) (third entry of Table 1).
    #[must_use]
    pub fn link_inertia_vertical_kg_m2(&self) -> f64 {
        self.link_inertia_kg_m2[2]
    }

    /// Platform yaw inertia about `C`, `½ m_pl R²` (Eq. 47).
    #[must_use]
    pub fn platform_inertia_vertical_kg_m2(&self) -> f64 {
        0.5 * self.platform_mass_kg * self.platform_radius_m * self.platform_radius_m
    }

    /// Platform roll and pitch inertia about `C` when nothing else is given:
    /// that of a uniform disc of radius `R`, `¼ m_pl R²` (the paper gives
    /// none; the simulation's `platform_roll_pitch_inertia_kg_m2` setting
    /// overrides it, and the spatial model takes the same value).
    #[must_use]
    pub fn platform_inertia_roll_pitch_kg_m2(&self) -> f64 {
        0.25 * self.platform_mass_kg * self.platform_radius_m * self.platform_radius_m
    }

    /// The height of the platform centre `C` (the steering joints) above the
    /// ground, `r + h` (m).
    #[must_use]
    pub fn platform_height_m(&self) -> f64 {
        self.r_m + self.h_m
    }

    /// The bumper's contact height above the ground (m):
    /// [`RobotParams::bumper_height_m`], or the platform height `r + h`.
    #[must_use]
    pub fn bumper_contact_height_m(&self) -> f64 {
        self.bumper_height_m
            .unwrap_or_else(|| self.platform_height_m())
    }

    /// The platform's centre of mass above `C` (m, negative below it):
    /// [`RobotParams::platform_com_height_m`] minus the platform height, or 0.
    #[must_use]
    pub fn platform_com_offset_m(&self) -> f64 {
        self.platform_com_height_m
            .map_or(0.0, |z| z - self.platform_height_m())
    }

    /// Steering-axis position `A_i` in the body frame (m), chain `i` in `0..3`,
    /// read off the vectors `A_iC` of Eqs. (4)–(6).
    ///
    /// # Panics
    /// If `chain >= 3` (a programming error, not user input).
    #[must_use]
    pub fn steering_axis_in_body(&self, chain: usize) -> [f64; 2] {
        match chain {
            0 => [-self.l_m / 2.0, -self.a_m],
            1 => [self.l_m / 2.0, -self.a_m],
            2 => [0.0, self.b_m],
            _ => panic!("chain index {chain} out of range 0..3"),
        }
    }

    /// Check every field against its allowed range.
    ///
    /// # Errors
    /// [`ParamsError::Invalid`] naming the first field out of range.
    pub fn validate(&self) -> Result<(), ParamsError> {
        fn positive(field: &str, value: f64) -> Result<(), ParamsError> {
            if value.is_finite() && value > 0.0 {
                Ok(())
            } else {
                Err(ParamsError::Invalid {
                    field: field.to_owned(),
                    value,
                    expected: "a finite number > 0",
                })
            }
        }
        positive("l_m", self.l_m)?;
        positive("a_m", self.a_m)?;
        positive("b_m", self.b_m)?;
        if !(self.h_m.is_finite() && self.h_m >= 0.0) {
            return Err(ParamsError::Invalid {
                field: "h_m".into(),
                value: self.h_m,
                expected: "a finite number >= 0",
            });
        }
        // d = 0 or r = 0 make the chain Jacobians (Eqs. 10-12) singular: det = d·r.
        if !(self.d_m.is_finite() && self.d_m > 0.0) {
            return Err(ParamsError::Invalid {
                field: "d_m".into(),
                value: self.d_m,
                expected: "a finite number > 0 (d = 0 makes the chain Jacobian, det = d·r, singular)",
            });
        }
        if !(self.r_m.is_finite() && self.r_m > 0.0) {
            return Err(ParamsError::Invalid {
                field: "r_m".into(),
                value: self.r_m,
                expected: "a finite number > 0 (r = 0 makes the chain Jacobian, det = d·r, singular)",
            });
        }
        if !(self.p_m.is_finite() && self.p_m >= 0.0 && self.p_m <= self.d_m) {
            return Err(ParamsError::Invalid {
                field: "p_m".into(),
                value: self.p_m,
                expected: "a number in [0, d_m] (the link's centre of mass lies between wheel axis and steering axis)",
            });
        }
        positive("platform_radius_m", self.platform_radius_m)?;
        positive("wheel_mass_kg", self.wheel_mass_kg)?;
        positive("link_mass_kg", self.link_mass_kg)?;
        positive("platform_mass_kg", self.platform_mass_kg)?;
        for (k, v) in self.wheel_inertia_kg_m2.iter().enumerate() {
            positive(&format!("wheel_inertia_kg_m2[{k}]"), *v)?;
        }
        for (k, v) in self.link_inertia_kg_m2.iter().enumerate() {
            positive(&format!("link_inertia_kg_m2[{k}]"), *v)?;
        }
        if let Some(height) = self.bumper_height_m {
            positive("bumper_height_m", height)?;
        }
        if let Some(height) = self.platform_com_height_m {
            positive("platform_com_height_m", height)?;
        }
        Ok(())
    }

    /// Parse from TOML text; keys left out keep their Table 1 defaults.
    /// `origin` names the source in error messages (a path, or `<string>`).
    ///
    /// # Errors
    /// [`ParamsError::Parse`] for malformed TOML, unknown keys or wrong types
    /// (with line and column), [`ParamsError::Invalid`] for out-of-range values.
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Self, ParamsError> {
        let params: Self = toml::from_str(text).map_err(|e| ParamsError::Parse {
            path: origin.to_owned(),
            message: e.to_string().trim_end().to_owned(),
        })?;
        params.validate()?;
        Ok(params)
    }

    /// Read and validate a TOML file (see [`RobotParams::from_toml_str`]).
    ///
    /// # Errors
    /// [`ParamsError::Io`] if the file cannot be read, otherwise as
    /// [`RobotParams::from_toml_str`].
    pub fn from_toml_file(path: &Path) -> Result<Self, ParamsError> {
        let text = std::fs::read_to_string(path).map_err(|e| ParamsError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        Self::from_toml_str(&text, &path.display().to_string())
    }

    /// Serialize to TOML (every field, so a run records exactly what it used).
    ///
    /// # Panics
    /// Never in practice: every field is a plain number.
    #[must_use]
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("RobotParams is plain numbers and always serializes")
    }
}
