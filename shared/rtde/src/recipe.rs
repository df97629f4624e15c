//! Recipes: the ordered field types of one output or input data package.
//!
//! A recipe is built once, at set-up (that allocates); after that, reading a field of a data
//! package or packing a data package works in caller-owned buffers and allocates nothing.
//! Invariant: `offsets[i]` is the byte offset of field `i` in the payload after the recipe id,
//! and `payload_len` is the sum of all field sizes.

use crate::cursor::{Reader, Writer};
use crate::error::{DecodeError, EncodeError, RecipeError};
use crate::field::{FieldType, Value};
use crate::header::PackageType;
use crate::package::{split_names, write_package};

/// The layout of one data package.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Recipe {
    id: Option<u8>,
    fields: Vec<FieldType>,
    offsets: Vec<usize>,
    payload_len: usize,
}

impl Recipe {
    /// A recipe with these field types. `id` is absent for protocol v1 outputs; when present,
    /// every data package of the recipe starts with it.
    pub fn new(id: Option<u8>, fields: Vec<FieldType>) -> Recipe {
        let mut offsets = Vec::with_capacity(fields.len());
        let mut at = 0;
        for f in &fields {
            offsets.push(at);
            at += f.wire_size();
        }
        Recipe {
            id,
            fields,
            offsets,
            payload_len: at,
        }
    }

    /// Builds the recipe the controller answered to a set-up of `names` (comma-joined, as sent).
    /// `NOT_FOUND` and `IN_USE` become errors naming the variable.
    pub fn from_reply(id: Option<u8>, names: &str, types: &str) -> Result<Recipe, RecipeError> {
        let names: Vec<&str> = split_names(names).collect();
        let types: Vec<&str> = split_names(types).collect();
        if names.len() != types.len() {
            return Err(RecipeError::CountMismatch {
                asked: names.len(),
                got: types.len(),
            });
        }
        let mut fields = Vec::with_capacity(types.len());
        for (name, ty) in names.iter().zip(&types) {
            let field = match *ty {
                "NOT_FOUND" => {
                    return Err(RecipeError::NotFound {
                        name: (*name).to_owned(),
                    })
                }
                "IN_USE" => {
                    return Err(RecipeError::InUse {
                        name: (*name).to_owned(),
                    })
                }
                other => {
                    FieldType::from_wire_name(other).ok_or_else(|| RecipeError::UnknownType {
                        name: (*name).to_owned(),
                        ty: other.to_owned(),
                    })?
                }
            };
            fields.push(field);
        }
        Ok(Recipe::new(id, fields))
    }

    /// The recipe id (absent for protocol v1 outputs).
    pub fn id(&self) -> Option<u8> {
        self.id
    }

    /// The field types in order.
    pub fn fields(&self) -> &[FieldType] {
        &self.fields
    }

    /// Bytes of the payload after the recipe id.
    pub fn payload_len(&self) -> usize {
        self.payload_len
    }

    /// Bytes of a whole data package of this recipe. Input recipes always carry their id;
    /// output recipes carry none under protocol v1 (build them with `id: None` there).
    pub fn package_len(&self) -> usize {
        let id = usize::from(self.id.is_some());
        crate::header::HEADER_LEN + id + self.payload_len
    }

    /// Checks that a data payload (after the recipe id) has exactly this recipe's length.
    pub fn check(&self, payload: &[u8]) -> Result<(), DecodeError> {
        if payload.len() == self.payload_len {
            Ok(())
        } else {
            Err(DecodeError::DataLength {
                recipe_id: self.id,
                expected: self.payload_len,
                got: payload.len(),
            })
        }
    }

    /// Reads field `index` out of a data payload (after the recipe id).
    pub fn read(&self, payload: &[u8], index: usize) -> Result<Value, DecodeError> {
        let (ty, at) = self.field(index)?;
        let bytes = payload.get(at..).ok_or(DecodeError::Truncated {
            wanted: at,
            left: payload.len(),
        })?;
        Value::read_from(ty, &mut Reader::new(bytes))
    }

    /// Writes field `index` of a data payload (after the recipe id); the value's type must be
    /// the recipe's.
    pub fn write(&self, payload: &mut [u8], index: usize, value: Value) -> Result<(), EncodeError> {
        let (ty, at) = self.field(index).map_err(|_| EncodeError::FieldCount {
            expected: self.fields.len(),
            got: index + 1,
        })?;
        check_type(index, ty, &value)?;
        let capacity = payload.len();
        let dst = payload
            .get_mut(at..at + ty.wire_size())
            .ok_or(EncodeError::BufferTooSmall {
                needed: at + ty.wire_size(),
                capacity,
            })?;
        value.write_to(&mut Writer::new(dst))
    }

    /// Encodes a whole data package with these values (one per field, in order) into `out`.
    pub fn encode(&self, values: &[Value], out: &mut [u8]) -> Result<usize, EncodeError> {
        if values.len() != self.fields.len() {
            return Err(EncodeError::FieldCount {
                expected: self.fields.len(),
                got: values.len(),
            });
        }
        write_package(out, PackageType::DataPackage, |w| {
            if let Some(id) = self.id {
                w.u8(id)?;
            }
            for (index, (ty, value)) in self.fields.iter().zip(values).enumerate() {
                check_type(index, *ty, value)?;
                value.write_to(w)?;
            }
            Ok(())
        })
    }

    /// Encodes a whole data package from an already packed payload (after the recipe id).
    pub fn encode_payload(&self, payload: &[u8], out: &mut [u8]) -> Result<usize, EncodeError> {
        write_package(out, PackageType::DataPackage, |w| {
            if let Some(id) = self.id {
                w.u8(id)?;
            }
            w.bytes(payload)
        })
    }

    fn field(&self, index: usize) -> Result<(FieldType, usize), DecodeError> {
        match (self.fields.get(index), self.offsets.get(index)) {
            (Some(ty), Some(at)) => Ok((*ty, *at)),
            _ => Err(DecodeError::NoSuchField {
                index,
                fields: self.fields.len(),
            }),
        }
    }
}

fn check_type(index: usize, ty: FieldType, value: &Value) -> Result<(), EncodeError> {
    if value.field_type() == ty {
        Ok(())
    } else {
        Err(EncodeError::TypeMismatch {
            index,
            expected: ty.wire_name(),
            got: value.field_type().wire_name(),
        })
    }
}
