//! Field validators for `#[serde(deserialize_with = …)]`: a value out of
//! its domain is refused with what was expected (the caller locates it).

use serde::{Deserialize, Deserializer};

/// Deserialize a finite number.
///
/// # Errors
/// The deserializer's, or a value out of range.
pub fn finite<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    let v = f64::deserialize(d)?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(serde::de::Error::custom(format!(
            "expected a finite number, got {v}"
        )))
    }
}

/// Deserialize a number > 0.
///
/// # Errors
/// The deserializer's, or a value out of range.
pub fn positive<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    let v = f64::deserialize(d)?;
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(serde::de::Error::custom(format!(
            "expected a number > 0, got {v}"
        )))
    }
}

/// Deserialize a number in [0, 1].
///
/// # Errors
/// The deserializer's, or a value out of range.
pub fn unit_interval<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    let v = f64::deserialize(d)?;
    if (0.0..=1.0).contains(&v) {
        Ok(v)
    } else {
        Err(serde::de::Error::custom(format!(
            "expected a number in [0, 1], got {v}"
        )))
    }
}

/// Deserialize a finite number >= 0.
///
/// # Errors
/// The deserializer's, or a value out of range.
pub fn nonnegative<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    let v = f64::deserialize(d)?;
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(serde::de::Error::custom(format!(
            "expected a number >= 0, got {v}"
        )))
    }
}

/// Deserialize an incidence angle in (-80, 80) degrees.
///
/// # Errors
/// The deserializer's, or a value out of range.
pub fn incidence<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    let v = f64::deserialize(d)?;
    if v.is_finite() && v.abs() < 80.0 {
        Ok(v)
    } else {
        Err(serde::de::Error::custom(format!(
            "expected an incidence angle in (-80, 80) degrees (0 = head-on; grazing impacts are not scenes), got {v}"
        )))
    }
}

/// Deserialize three finite numbers.
///
/// # Errors
/// The deserializer's, or a value out of range.
pub fn finite3<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 3], D::Error> {
    let v = <[f64; 3]>::deserialize(d)?;
    if v.iter().all(|x| x.is_finite()) {
        Ok(v)
    } else {
        Err(serde::de::Error::custom(format!(
            "expected three finite numbers, got {v:?}"
        )))
    }
}

/// Deserialize two finite numbers.
///
/// # Errors
/// The deserializer's, or a value out of range.
pub fn finite2<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 2], D::Error> {
    let v = <[f64; 2]>::deserialize(d)?;
    if v.iter().all(|x| x.is_finite()) {
        Ok(v)
    } else {
        Err(serde::de::Error::custom(format!(
            "expected two finite numbers, got {v:?}"
        )))
    }
}

/// Deserialize a present number > 0 as `Some` (with `#[serde(default)]`, a
/// key left out is `None`).
///
/// # Errors
/// As [`positive`].
pub fn optional_positive<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
    positive(d).map(Some)
}

/// Deserialize a present number >= 0 as `Some` (a key left out is `None`).
///
/// # Errors
/// As [`nonnegative`].
pub fn optional_nonnegative<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
    nonnegative(d).map(Some)
}
