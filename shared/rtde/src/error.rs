//! Errors of the RTDE codec, one enum per direction.

use thiserror::Error;

/// A byte sequence that is not a valid RTDE package.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Error)]
pub enum DecodeError {
    /// Fewer bytes than a field needs.
    #[error("package truncated: wanted {wanted} more bytes, {left} left")]
    Truncated {
        /// Bytes the field needed.
        wanted: usize,
        /// Bytes that were left.
        left: usize,
    },
    /// The header's size field is below the 3-byte header itself.
    #[error("package size {size} is smaller than the 3-byte header")]
    SizeBelowHeader {
        /// The declared size.
        size: u16,
    },
    /// The header's size field is above what this endpoint accepts.
    #[error("package size {size} exceeds the limit of {limit} bytes")]
    SizeAboveLimit {
        /// The declared size.
        size: u16,
        /// The limit.
        limit: usize,
    },
    /// The header's type byte names no RTDE package.
    #[error("unknown package type {kind:#04x} ({})", printable(*kind))]
    UnknownType {
        /// The type byte.
        kind: u8,
    },
    /// A package has bytes after its last field.
    #[error("{package} package has {extra} unexpected trailing bytes")]
    TrailingBytes {
        /// Which package.
        package: &'static str,
        /// How many extra bytes.
        extra: usize,
    },
    /// A text field is not UTF-8.
    #[error("{package} package: {field} is not valid UTF-8")]
    NotUtf8 {
        /// Which package.
        package: &'static str,
        /// Which field.
        field: &'static str,
    },
    /// A text message with a warning level outside 0..=3.
    #[error(
        "text message level {0} is not one of 0 (exception), 1 (error), 2 (warning), 3 (info)"
    )]
    BadLevel(u8),
    /// A data package whose length differs from its recipe's.
    #[error("data package for recipe {recipe_id:?} has {got} payload bytes, the recipe needs {expected}")]
    DataLength {
        /// The recipe id, if the package carries one.
        recipe_id: Option<u8>,
        /// Bytes the recipe needs.
        expected: usize,
        /// Bytes the package has.
        got: usize,
    },
    /// A field index beyond the recipe.
    #[error("recipe has {fields} fields, index {index} asked for")]
    NoSuchField {
        /// The index asked for.
        index: usize,
        /// The recipe's field count.
        fields: usize,
    },
    /// A variable name list longer than the controller accepts.
    #[error("{package} package: variable list is {len} bytes, above the limit of 2048")]
    NameListTooLong {
        /// Which package.
        package: &'static str,
        /// Its length.
        len: usize,
    },
}

fn printable(kind: u8) -> char {
    if kind.is_ascii_graphic() {
        kind as char
    } else {
        '?'
    }
}

/// A package that cannot be written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Error)]
pub enum EncodeError {
    /// The caller's buffer is too small.
    #[error("output buffer too small: need {needed} bytes, have {capacity}")]
    BufferTooSmall {
        /// Bytes needed so far.
        needed: usize,
        /// The buffer's length.
        capacity: usize,
    },
    /// The package would exceed the 16-bit size field or the endpoint's limit.
    #[error("package of {len} bytes exceeds the limit of {limit}")]
    TooLarge {
        /// The package length.
        len: usize,
        /// The limit.
        limit: usize,
    },
    /// A text field longer than its one-byte length prefix allows.
    #[error("text field {field} is {len} bytes, above 255")]
    TextTooLong {
        /// Which field.
        field: &'static str,
        /// Its length.
        len: usize,
    },
    /// A value's type differs from the recipe's type at that position.
    #[error("recipe field {index}: expected {expected}, got {got}")]
    TypeMismatch {
        /// Field index in the recipe.
        index: usize,
        /// The recipe's type.
        expected: &'static str,
        /// The value's type.
        got: &'static str,
    },
    /// The number of values differs from the recipe's field count.
    #[error("recipe has {expected} fields, got {got} values")]
    FieldCount {
        /// The recipe's count.
        expected: usize,
        /// Values given.
        got: usize,
    },
}

/// A recipe reply that cannot be used.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum RecipeError {
    /// The controller does not know a variable.
    #[error("variable {name:?} is not known to the controller (NOT_FOUND)")]
    NotFound {
        /// The variable's name.
        name: String,
    },
    /// Another client already writes an input variable.
    #[error("input variable {name:?} is already in use by another client (IN_USE)")]
    InUse {
        /// The variable's name.
        name: String,
    },
    /// The reply names a type this codec does not know.
    #[error("variable {name:?} has unknown type {ty:?}")]
    UnknownType {
        /// The variable's name.
        name: String,
        /// The type text.
        ty: String,
    },
    /// The reply lists a different number of types than names were asked for.
    #[error("asked for {asked} variables, the reply lists {got} types")]
    CountMismatch {
        /// Names asked for.
        asked: usize,
        /// Types in the reply.
        got: usize,
    },
}
