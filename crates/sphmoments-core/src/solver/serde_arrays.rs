//! Serde for the particle arrays (the application's checkpoints): a list of plain numbers
//! (f64, u64, u32, u8; `Vec<T>` or `Vec<[T; D]>`, which serde's own impls do not cover for a
//! const generic D) is one byte string of the numbers' little-endian bytes, in order, so that
//! a binary format copies it in bulk instead of value by value; flags (`Vec<bool>`) are one
//! byte each, 0 or 1. [`Array`] is one array as a tuple of D values, e.g. as a map's key.
//!
//! On a field: `#[serde(with = "serde_arrays::plain")]` (`Vec<T>` or `Cow<[T]>`),
//! `"serde_arrays::points"` (`Vec<[T; D]>` or `Cow<[[T; D]]>`), `"serde_arrays::flags"`.
//! A save goes through one temporary byte string per list.

use serde::de::{Deserialize, Deserializer, Error as _, SeqAccess, Visitor};
use serde::ser::{Serialize, SerializeTuple, Serializer};
use std::fmt;
use std::marker::PhantomData;
use std::ops::Deref;

/// A number stored as its little-endian bytes.
pub trait Plain: Copy + Default {
    /// Bytes of one number.
    const SIZE: usize;
    /// Append the little-endian bytes of `values` to `out`.
    fn to_le(values: &[Self], out: &mut Vec<u8>);
    /// The numbers of `b`, `SIZE` little-endian bytes each, in groups of D (a last incomplete
    /// group is dropped).
    fn from_le<const D: usize>(b: &[u8]) -> Vec<[Self; D]>;
}

macro_rules! plain {
    ($($t:ty),*) => {$(
        impl Plain for $t {
            const SIZE: usize = std::mem::size_of::<$t>();
            #[inline]
            fn to_le(values: &[Self], out: &mut Vec<u8>) {
                out.reserve(Self::SIZE * values.len());
                for x in values {
                    out.extend_from_slice(&x.to_le_bytes());
                }
            }
            #[inline]
            fn from_le<const D: usize>(b: &[u8]) -> Vec<[Self; D]> {
                let (numbers, _) = b.as_chunks::<{ std::mem::size_of::<$t>() }>();
                let (groups, _) = numbers.as_chunks::<D>();
                groups.iter().map(|g| g.map(<$t>::from_le_bytes)).collect()
            }
        }
    )*};
}
plain!(u8, u32, u64, f64);

/// Serialise `values` as one byte string of their little-endian bytes.
pub fn serialize_le<S: Serializer, T: Plain>(values: &[T], s: S) -> Result<S::Ok, S::Error> {
    let mut b = Vec::new();
    T::to_le(values, &mut b);
    s.serialize_bytes(&b)
}

/// The numbers of a byte string written by [`serialize_le`], in groups of D (refused unless
/// the bytes are whole groups).
pub fn deserialize_le<'de, De, T, const D: usize>(d: De) -> Result<Vec<[T; D]>, De::Error>
where
    De: Deserializer<'de>,
    T: Plain,
{
    struct Bytes<T, const D: usize>(PhantomData<T>);
    impl<'de, T: Plain, const D: usize> Visitor<'de> for Bytes<T, D> {
        type Value = Vec<[T; D]>;
        fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
            let size = T::SIZE;
            write!(f, "a byte string of groups of {D} numbers of {size} bytes")
        }
        fn visit_bytes<E: serde::de::Error>(self, b: &[u8]) -> Result<Self::Value, E> {
            if D == 0 || !b.len().is_multiple_of(T::SIZE * D) {
                return Err(E::invalid_length(b.len(), &self));
            }
            Ok(T::from_le::<D>(b))
        }
        // a self-describing format may give the bytes as a list of numbers
        fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
            let mut b = Vec::new();
            while let Some(x) = seq.next_element::<u8>()? {
                b.push(x);
            }
            self.visit_bytes(&b)
        }
    }
    d.deserialize_bytes(Bytes::<T, D>(PhantomData))
}

/// A borrowed list of plain numbers, serialised by [`serialize_le`].
pub struct Le<'a, T>(pub &'a [T]);

impl<T: Plain> Serialize for Le<'_, T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        serialize_le(self.0, s)
    }
}

/// A list of plain numbers, deserialised by [`deserialize_le`].
pub struct LeVec<T>(pub Vec<T>);

impl<'de, T: Plain> Deserialize<'de> for LeVec<T> {
    fn deserialize<De: Deserializer<'de>>(d: De) -> Result<Self, De::Error> {
        let v = deserialize_le::<De, T, 1>(d)?;
        Ok(LeVec(v.into_iter().map(|[x]| x).collect()))
    }
}

/// A list of plain numbers (`Vec<T>` or `Cow<[T]>`).
pub mod plain {
    use super::{Deref, Deserializer, LeVec, Plain, Serializer, serialize_le};
    use serde::Deserialize;

    /// One byte string of the numbers' little-endian bytes.
    pub fn serialize<S, V, T>(v: &V, s: S) -> Result<S::Ok, S::Error>
    where
        S: Serializer,
        V: Deref<Target = [T]>,
        T: Plain,
    {
        serialize_le(v, s)
    }

    /// The numbers of a byte string written by [`serialize`].
    pub fn deserialize<'de, De, V, T>(d: De) -> Result<V, De::Error>
    where
        De: Deserializer<'de>,
        V: From<Vec<T>>,
        T: Plain,
    {
        LeVec::<T>::deserialize(d).map(|LeVec(v)| V::from(v))
    }
}

/// A list of points (`Vec<[T; D]>` or `Cow<[[T; D]]>`), point by point.
pub mod points {
    use super::{Deref, Deserializer, Plain, Serializer, deserialize_le, serialize_le};

    /// One byte string of the coordinates' little-endian bytes.
    pub fn serialize<S, V, T, const D: usize>(v: &V, s: S) -> Result<S::Ok, S::Error>
    where
        S: Serializer,
        V: Deref<Target = [[T; D]]>,
        T: Plain,
    {
        serialize_le(v.as_flattened(), s)
    }

    /// The points of a byte string written by [`serialize`].
    pub fn deserialize<'de, De, V, T, const D: usize>(d: De) -> Result<V, De::Error>
    where
        De: Deserializer<'de>,
        V: From<Vec<[T; D]>>,
        T: Plain,
    {
        deserialize_le::<De, T, D>(d).map(V::from)
    }
}

/// A list of flags (`Vec<bool>`), one byte each: 0 or 1.
pub mod flags {
    use super::{Deserializer, LeVec, Serializer, serialize_le};
    use serde::Deserialize;
    use serde::de::{Error, Unexpected};

    /// One byte string of 0 and 1.
    pub fn serialize<S: Serializer>(v: &[bool], s: S) -> Result<S::Ok, S::Error> {
        let bytes: Vec<u8> = v.iter().map(|&b| u8::from(b)).collect();
        serialize_le(&bytes, s)
    }

    /// The flags of a byte string written by [`serialize`].
    pub fn deserialize<'de, De: Deserializer<'de>>(d: De) -> Result<Vec<bool>, De::Error> {
        let LeVec(bytes) = LeVec::<u8>::deserialize(d)?;
        match bytes.iter().find(|&&b| b > 1) {
            Some(&b) => Err(De::Error::invalid_value(
                Unexpected::Unsigned(u64::from(b)),
                &"a flag, 0 or 1",
            )),
            None => Ok(bytes.into_iter().map(|b| b == 1).collect()),
        }
    }
}

/// One array of D values, serialised as a tuple of D.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Array<T, const D: usize>(pub [T; D]);

impl<T: Serialize, const D: usize> Serialize for Array<T, D> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut t = s.serialize_tuple(D)?;
        for x in &self.0 {
            t.serialize_element(x)?;
        }
        t.end()
    }
}

impl<'de, T: Deserialize<'de> + Copy + Default, const D: usize> Deserialize<'de> for Array<T, D> {
    fn deserialize<De: Deserializer<'de>>(d: De) -> Result<Self, De::Error> {
        struct Values<T, const D: usize>(PhantomData<T>);
        impl<'de, T: Deserialize<'de> + Copy + Default, const D: usize> Visitor<'de> for Values<T, D> {
            type Value = Array<T, D>;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                write!(f, "{D} values")
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
                let mut a = [T::default(); D];
                for (k, x) in a.iter_mut().enumerate() {
                    *x = seq
                        .next_element()?
                        .ok_or_else(|| A::Error::invalid_length(k, &self))?;
                }
                Ok(Array(a))
            }
        }
        d.deserialize_tuple(D, Values(PhantomData))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, PartialEq, serde::Serialize, serde::Deserialize)]
    struct Columns {
        #[serde(with = "points")]
        p: Vec<[f64; 3]>,
        #[serde(with = "plain")]
        ids: Vec<u32>,
        #[serde(with = "flags")]
        walls: Vec<bool>,
        key: Array<i64, 2>,
    }

    #[test]
    fn columns_round_trip_through_a_self_describing_format() {
        let c = Columns {
            p: vec![[1.0, -2.5, f64::MIN_POSITIVE], [0.0, -0.0, 1e300]],
            ids: vec![0, 7, u32::MAX],
            walls: vec![true, false, true],
            key: Array([-3, 4]),
        };
        let text = toml::to_string(&c).unwrap();
        assert_eq!(toml::from_str::<Columns>(&text).unwrap(), c);
    }
}
