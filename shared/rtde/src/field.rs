//! RTDE field types and values.
//!
//! Owns the wire encoding of every RTDE field type: its name on the wire (`DOUBLE`, `VECTOR6D`,
//! ...), its size in bytes, and big-endian packing into and out of caller-owned slices.
//! Invariant: `FieldType::wire_size` is the exact number of bytes `Value::write_to` writes and
//! `Value::read_from` reads for that type.

use crate::cursor::{Reader, Writer};
use crate::error::{DecodeError, EncodeError};

/// The type of one RTDE variable, as the controller names it on the wire.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum FieldType {
    /// `BOOL`: one byte, 0 or 1.
    Bool,
    /// `UINT8`.
    Uint8,
    /// `UINT32`.
    Uint32,
    /// `UINT64`.
    Uint64,
    /// `INT32`.
    Int32,
    /// `DOUBLE`: IEEE-754 f64.
    Double,
    /// `VECTOR3D`: three f64.
    Vector3d,
    /// `VECTOR6D`: six f64.
    Vector6d,
    /// `VECTOR6INT32`: six i32.
    Vector6Int32,
    /// `VECTOR6UINT32`: six u32.
    Vector6Uint32,
}

impl FieldType {
    /// Every type, in declaration order.
    pub const ALL: [FieldType; 10] = [
        FieldType::Bool,
        FieldType::Uint8,
        FieldType::Uint32,
        FieldType::Uint64,
        FieldType::Int32,
        FieldType::Double,
        FieldType::Vector3d,
        FieldType::Vector6d,
        FieldType::Vector6Int32,
        FieldType::Vector6Uint32,
    ];

    /// Bytes this type occupies in a data package.
    pub const fn wire_size(self) -> usize {
        match self {
            FieldType::Bool | FieldType::Uint8 => 1,
            FieldType::Uint32 | FieldType::Int32 => 4,
            FieldType::Uint64 | FieldType::Double => 8,
            FieldType::Vector3d => 24,
            FieldType::Vector6d => 48,
            FieldType::Vector6Int32 | FieldType::Vector6Uint32 => 24,
        }
    }

    /// The type's name on the wire.
    pub const fn wire_name(self) -> &'static str {
        match self {
            FieldType::Bool => "BOOL",
            FieldType::Uint8 => "UINT8",
            FieldType::Uint32 => "UINT32",
            FieldType::Uint64 => "UINT64",
            FieldType::Int32 => "INT32",
            FieldType::Double => "DOUBLE",
            FieldType::Vector3d => "VECTOR3D",
            FieldType::Vector6d => "VECTOR6D",
            FieldType::Vector6Int32 => "VECTOR6INT32",
            FieldType::Vector6Uint32 => "VECTOR6UINT32",
        }
    }

    /// Parses a wire name; `None` for anything else (including `NOT_FOUND` and `IN_USE`).
    pub fn from_wire_name(name: &str) -> Option<FieldType> {
        FieldType::ALL.into_iter().find(|t| t.wire_name() == name)
    }

    /// The zero value of this type.
    pub const fn zero(self) -> Value {
        match self {
            FieldType::Bool => Value::Bool(false),
            FieldType::Uint8 => Value::Uint8(0),
            FieldType::Uint32 => Value::Uint32(0),
            FieldType::Uint64 => Value::Uint64(0),
            FieldType::Int32 => Value::Int32(0),
            FieldType::Double => Value::Double(0.0),
            FieldType::Vector3d => Value::Vector3d([0.0; 3]),
            FieldType::Vector6d => Value::Vector6d([0.0; 6]),
            FieldType::Vector6Int32 => Value::Vector6Int32([0; 6]),
            FieldType::Vector6Uint32 => Value::Vector6Uint32([0; 6]),
        }
    }
}

/// One RTDE value. `Copy` and fixed-size: reading or writing one never allocates.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum Value {
    /// `BOOL`.
    Bool(bool),
    /// `UINT8`.
    Uint8(u8),
    /// `UINT32`.
    Uint32(u32),
    /// `UINT64`.
    Uint64(u64),
    /// `INT32`.
    Int32(i32),
    /// `DOUBLE`.
    Double(f64),
    /// `VECTOR3D`.
    Vector3d([f64; 3]),
    /// `VECTOR6D`.
    Vector6d([f64; 6]),
    /// `VECTOR6INT32`.
    Vector6Int32([i32; 6]),
    /// `VECTOR6UINT32`.
    Vector6Uint32([u32; 6]),
}

impl Value {
    /// The type of this value.
    pub const fn field_type(&self) -> FieldType {
        match self {
            Value::Bool(_) => FieldType::Bool,
            Value::Uint8(_) => FieldType::Uint8,
            Value::Uint32(_) => FieldType::Uint32,
            Value::Uint64(_) => FieldType::Uint64,
            Value::Int32(_) => FieldType::Int32,
            Value::Double(_) => FieldType::Double,
            Value::Vector3d(_) => FieldType::Vector3d,
            Value::Vector6d(_) => FieldType::Vector6d,
            Value::Vector6Int32(_) => FieldType::Vector6Int32,
            Value::Vector6Uint32(_) => FieldType::Vector6Uint32,
        }
    }

    /// Reads a value of type `ty` from the reader.
    pub(crate) fn read_from(ty: FieldType, r: &mut Reader<'_>) -> Result<Value, DecodeError> {
        Ok(match ty {
            FieldType::Bool => Value::Bool(r.u8()? != 0),
            FieldType::Uint8 => Value::Uint8(r.u8()?),
            FieldType::Uint32 => Value::Uint32(r.u32()?),
            FieldType::Uint64 => Value::Uint64(r.u64()?),
            FieldType::Int32 => Value::Int32(r.i32()?),
            FieldType::Double => Value::Double(r.f64()?),
            FieldType::Vector3d => Value::Vector3d([r.f64()?, r.f64()?, r.f64()?]),
            FieldType::Vector6d => {
                let mut v = [0.0; 6];
                for x in &mut v {
                    *x = r.f64()?;
                }
                Value::Vector6d(v)
            }
            FieldType::Vector6Int32 => {
                let mut v = [0; 6];
                for x in &mut v {
                    *x = r.i32()?;
                }
                Value::Vector6Int32(v)
            }
            FieldType::Vector6Uint32 => {
                let mut v = [0; 6];
                for x in &mut v {
                    *x = r.u32()?;
                }
                Value::Vector6Uint32(v)
            }
        })
    }

    /// Writes this value to the writer.
    pub(crate) fn write_to(&self, w: &mut Writer<'_>) -> Result<(), EncodeError> {
        match *self {
            Value::Bool(b) => w.u8(u8::from(b)),
            Value::Uint8(x) => w.u8(x),
            Value::Uint32(x) => w.u32(x),
            Value::Uint64(x) => w.u64(x),
            Value::Int32(x) => w.i32(x),
            Value::Double(x) => w.f64(x),
            Value::Vector3d(v) => v.iter().try_for_each(|x| w.f64(*x)),
            Value::Vector6d(v) => v.iter().try_for_each(|x| w.f64(*x)),
            Value::Vector6Int32(v) => v.iter().try_for_each(|x| w.i32(*x)),
            Value::Vector6Uint32(v) => v.iter().try_for_each(|x| w.u32(*x)),
        }
    }

    /// The value as f64 when it is a `DOUBLE`.
    pub const fn as_f64(&self) -> Option<f64> {
        match *self {
            Value::Double(x) => Some(x),
            _ => None,
        }
    }

    /// The value as six f64 when it is a `VECTOR6D`.
    pub const fn as_vector6d(&self) -> Option<[f64; 6]> {
        match *self {
            Value::Vector6d(v) => Some(v),
            _ => None,
        }
    }

    /// The value widened to i64 when it is an integer or a bool.
    pub const fn as_i64(&self) -> Option<i64> {
        match *self {
            Value::Bool(b) => Some(b as i64),
            Value::Uint8(x) => Some(x as i64),
            Value::Uint32(x) => Some(x as i64),
            Value::Int32(x) => Some(x as i64),
            Value::Uint64(x) => {
                if x <= i64::MAX as u64 {
                    Some(x as i64)
                } else {
                    None
                }
            }
            _ => None,
        }
    }
}
