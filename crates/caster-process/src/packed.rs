//! Packed readings: the same numbers as the `readings` object, as one
//! base64 string of little-endian `f64`s in a fixed order
//! (`docs/subject-protocol.md`, "Packed readings"). Exact like the JSON
//! form (the bits travel, not a decimal text), and far cheaper for an
//! adapter whose language writes decimal floats slowly: a Bullet reply's
//! `json.dumps` took 131 µs with the readings as an object and 15 µs
//! packed (measured in PyBullet's Python 3.11, 126 numbers).

use base64::Engine;
use base64::engine::general_purpose::STANDARD;

use caster_subject::MAX_WALLS;

use crate::error::{ProcessError, field};
use crate::wire::{BodyReading, ImpulseReading, Readings};

/// The reply key of packed readings.
pub const PACKED_KEY: &str = "readings_packed";

/// Numbers per body: position 3, orientation 4, velocity 3, angular velocity 3.
const PER_BODY: usize = 13;

/// Numbers per pair impulse: normal, tangential, points, normal on the
/// first body 3, tangential on the first body 3, their moment 3.
const PER_IMPULSE: usize = 12;

/// How many numbers packed readings of `bodies` bodies and `chains` chains
/// hold (with [`MAX_WALLS`] wall impulses).
#[must_use]
pub const fn packed_len(bodies: usize, chains: usize) -> usize {
    1 + PER_BODY * bodies + 3 * chains + 1 + PER_IMPULSE * (MAX_WALLS + chains)
}

/// A reply's readings, packed (`readings_packed`) or not (`readings`), for
/// a robot of `bodies` bodies and `chains` chains; `None` if it has none.
///
/// # Errors
/// [`ProcessError::BadReply`] naming the key and what is wrong with it.
pub(crate) fn readings_of(
    reply: &serde_json::Value,
    op: &'static str,
    bodies: usize,
    chains: usize,
) -> Result<Option<Readings>, ProcessError> {
    if let Some(text) = reply.get(PACKED_KEY) {
        let readings = text
            .as_str()
            .ok_or_else(|| "not a string".to_owned())
            .and_then(|t| unpack(t, bodies, chains))
            .map_err(|e| ProcessError::BadReply {
                op,
                detail: format!("the packed readings (`{PACKED_KEY}`): {e}"),
            })?;
        return Ok(Some(readings));
    }
    if reply.get("readings").is_some() {
        return field(reply, Some("readings"), op, "the readings").map(Some);
    }
    Ok(None)
}

/// The readings packed, in the protocol's order.
#[must_use]
pub fn pack(r: &Readings) -> String {
    let mut v = vec![r.time_s];
    for b in &r.bodies {
        v.extend(b.position_m);
        v.extend(b.orientation_xyzw);
        v.extend(b.velocity_m_per_s);
        v.extend(b.angular_velocity_rad_per_s);
    }
    v.extend(&r.steering_rad);
    v.extend(&r.steering_rate_rad_per_s);
    v.extend(&r.wheel_rate_rad_per_s);
    v.push(r.kinetic_energy_j);
    let none = ImpulseReading::default();
    let walls = (0..MAX_WALLS).map(|k| r.walls.get(k).unwrap_or(&none));
    for i in walls.chain(&r.wheels) {
        v.extend([i.normal_n_s, i.tangential_n_s, i.points as f64]);
        v.extend(i.normal_on_first_in_world);
        v.extend(i.tangential_on_first_in_world);
        v.extend(i.moment_on_first_about_origin_in_world);
    }
    let bytes: Vec<u8> = v.iter().flat_map(|x| x.to_le_bytes()).collect();
    STANDARD.encode(bytes)
}

/// Packed readings of `bodies` bodies and `chains` chains back to
/// [`Readings`]; the error says what is wrong with the text.
///
/// # Errors
/// Not base64, not a whole number of `f64`s, the wrong count of them, or a
/// contact point count that is not a whole number.
pub fn unpack(text: &str, bodies: usize, chains: usize) -> Result<Readings, String> {
    let bytes = STANDARD
        .decode(text)
        .map_err(|e| format!("not base64: {e}"))?;
    let expected = packed_len(bodies, chains);
    if bytes.len() != 8 * expected {
        return Err(format!(
            "{} bytes, expected {} ({expected} f64s for {bodies} bodies and {chains} chains)",
            bytes.len(),
            8 * expected
        ));
    }
    let numbers: Vec<f64> = bytes
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(std::array::from_fn(|k| c[k])))
        .collect();
    let mut at = Cursor(&numbers);
    let time_s = at.one();
    let bodies = (0..bodies)
        .map(|_| BodyReading {
            position_m: at.array(),
            orientation_xyzw: at.array(),
            velocity_m_per_s: at.array(),
            angular_velocity_rad_per_s: at.array(),
        })
        .collect();
    let steering_rad = at.vec(chains);
    let steering_rate_rad_per_s = at.vec(chains);
    let wheel_rate_rad_per_s = at.vec(chains);
    let kinetic_energy_j = at.one();
    let walls = (0..MAX_WALLS)
        .map(|_| at.impulse())
        .collect::<Result<_, _>>()?;
    let wheels = (0..chains)
        .map(|_| at.impulse())
        .collect::<Result<_, _>>()?;
    Ok(Readings {
        time_s,
        bodies,
        steering_rad,
        steering_rate_rad_per_s,
        wheel_rate_rad_per_s,
        kinetic_energy_j,
        walls,
        wheels,
    })
}

/// Reads numbers in order (the count was checked before).
struct Cursor<'a>(&'a [f64]);

impl Cursor<'_> {
    fn one(&mut self) -> f64 {
        let (first, rest) = self
            .0
            .split_first()
            .map_or((f64::NAN, &[][..]), |(f, r)| (*f, r));
        self.0 = rest;
        first
    }

    fn array<const N: usize>(&mut self) -> [f64; N] {
        std::array::from_fn(|_| self.one())
    }

    fn vec(&mut self, n: usize) -> Vec<f64> {
        (0..n).map(|_| self.one()).collect()
    }

    fn impulse(&mut self) -> Result<ImpulseReading, String> {
        let [normal_n_s, tangential_n_s, points] = self.array();
        if !(points >= 0.0 && points.fract() == 0.0 && points < 1e9) {
            return Err(format!("a contact point count of {points}"));
        }
        Ok(ImpulseReading {
            normal_n_s,
            tangential_n_s,
            #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
            points: points as usize,
            normal_on_first_in_world: self.array(),
            tangential_on_first_in_world: self.array(),
            moment_on_first_about_origin_in_world: self.array(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(bodies: usize, chains: usize) -> Readings {
        let mut x = 0.1f64;
        let mut next = || {
            x = (x * 7.3 + 0.123_456_789).fract() - 0.5;
            x
        };
        let impulse = |next: &mut dyn FnMut() -> f64, points| ImpulseReading {
            normal_n_s: next(),
            tangential_n_s: next(),
            points,
            normal_on_first_in_world: [next(), next(), next()],
            tangential_on_first_in_world: [next(), next(), next()],
            moment_on_first_about_origin_in_world: [next(), next(), next()],
        };
        Readings {
            time_s: next(),
            bodies: (0..bodies)
                .map(|_| BodyReading {
                    position_m: [next(), next(), next()],
                    orientation_xyzw: [next(), next(), next(), next()],
                    velocity_m_per_s: [next(), next(), next()],
                    angular_velocity_rad_per_s: [next(), next(), -0.0],
                })
                .collect(),
            steering_rad: (0..chains).map(|_| next()).collect(),
            steering_rate_rad_per_s: (0..chains).map(|_| next()).collect(),
            wheel_rate_rad_per_s: (0..chains).map(|_| next()).collect(),
            kinetic_energy_j: 1e-300,
            walls: vec![impulse(&mut next, 2), impulse(&mut next, 1)],
            wheels: (0..chains).map(|k| impulse(&mut next, k)).collect(),
        }
    }

    /// Packing is exact: every number comes back bit for bit (a negative
    /// zero and a subnormal-scale value included).
    #[test]
    fn packed_readings_come_back_bit_for_bit() {
        let r = sample(7, 3);
        let back = unpack(&pack(&r), 7, 3).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(format!("{back:?}"), format!("{r:?}"));
        assert!(back.bodies[6].angular_velocity_rad_per_s[2].is_sign_negative());
    }

    /// The wrong count, text that is not base64 and a fractional point
    /// count are each refused with what was wrong.
    #[test]
    fn malformed_packed_readings_say_what_is_wrong() {
        let text = pack(&sample(7, 3));
        let count = unpack(&text, 6, 3).err().unwrap_or_default();
        assert!(count.contains("expected"), "{count}");
        let garbage = unpack("not base64!", 7, 3).err().unwrap_or_default();
        assert!(garbage.contains("not base64"), "{garbage}");
        let mut r = sample(1, 1);
        r.walls[0].points = 0;
        let mut numbers: Vec<f64> = STANDARD
            .decode(pack(&r))
            .unwrap_or_default()
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(std::array::from_fn(|k| c[k])))
            .collect();
        let points_at = packed_len(1, 1) - (MAX_WALLS + 1) * PER_IMPULSE + 2;
        numbers[points_at] = 0.5;
        let bytes: Vec<u8> = numbers.iter().flat_map(|x| x.to_le_bytes()).collect();
        let half = unpack(&STANDARD.encode(bytes), 1, 1)
            .err()
            .unwrap_or_default();
        assert!(half.contains("point count of 0.5"), "{half}");
    }
}
