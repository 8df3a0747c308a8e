//! Numbers that survive a unit file exactly, non-finite ones included.
//!
//! serde_json (with `float_roundtrip`) writes and reads finite `f64`s bit for bit, but writes
//! NaN and ±∞ as `null`, which does not read back as a number. A unit's outcome can hold them
//! (a run whose every evaluation failed has a best cost of +∞), so its fields use these
//! helpers: finite values stay JSON numbers, the others become the strings `"NaN"`, `"inf"`,
//! `"-inf"`. Use as `#[serde(with = "crate::batch::exact")]` on an `f64` and
//! `#[serde(with = "crate::batch::exact::vec")]` on a `Vec<f64>`.

use serde::de::Error as _;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// An `f64` written exactly (see the module docs).
#[derive(Clone, Copy, Debug)]
struct Exact(f64);

impl Serialize for Exact {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let x = self.0;
        if x.is_finite() {
            s.serialize_f64(x)
        } else if x.is_nan() {
            s.serialize_str("NaN")
        } else if x > 0.0 {
            s.serialize_str("inf")
        } else {
            s.serialize_str("-inf")
        }
    }
}

impl<'de> Deserialize<'de> for Exact {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Repr {
            Number(f64),
            Text(String),
        }
        match Repr::deserialize(d)? {
            Repr::Number(x) => Ok(Exact(x)),
            Repr::Text(t) => match t.as_str() {
                "NaN" => Ok(Exact(f64::NAN)),
                "inf" => Ok(Exact(f64::INFINITY)),
                "-inf" => Ok(Exact(f64::NEG_INFINITY)),
                _ => Err(D::Error::custom(format!("`{t}` is not a number (nor NaN, inf, -inf)"))),
            },
        }
    }
}

/// Serialises an `f64` exactly.
pub fn serialize<S: Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
    Exact(*x).serialize(s)
}

/// Reads an `f64` written by [`serialize`].
pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Exact::deserialize(d).map(|e| e.0)
}

/// The same for `Vec<f64>`.
pub mod vec {
    use super::*;

    /// Serialises a vector of `f64` exactly.
    pub fn serialize<S: Serializer>(v: &[f64], s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(v.iter().map(|&x| Exact(x)))
    }

    /// Reads a vector written by [`serialize`].
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
        Ok(Vec::<Exact>::deserialize(d)?.into_iter().map(|e| e.0).collect())
    }
}

#[cfg(test)]
mod tests {
    use serde::{Deserialize, Serialize};

    #[derive(Debug, Serialize, Deserialize)]
    struct T {
        #[serde(with = "super")]
        x: f64,
        #[serde(with = "super::vec")]
        v: Vec<f64>,
    }

    #[test]
    fn every_value_round_trips_bit_for_bit() {
        let values = [0.1, -0.0, 1e-310, f64::MAX, 1.0 / 3.0, f64::INFINITY, f64::NEG_INFINITY, f64::NAN];
        let t = T { x: f64::INFINITY, v: values.to_vec() };
        let text = serde_json::to_string(&t).unwrap();
        assert!(text.contains(r#""x":"inf""#) && text.contains(r#""NaN""#), "{text}");
        let back: T = serde_json::from_str(&text).unwrap();
        assert_eq!(back.x, f64::INFINITY);
        for (a, b) in values.iter().zip(&back.v) {
            assert!(a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()), "{a} → {b}");
        }
        assert!(serde_json::from_str::<T>(r#"{"x":"lots","v":[]}"#).unwrap_err().to_string().contains("lots"));
    }
}
