//! Range checks used by validation: each returns a [`FieldError`] naming the field, the value
//! and the limit.

use crate::error::FieldError;

/// `value` must be finite and within `[min, max]`.
pub fn in_range(field: &str, value: f64, min: f64, max: f64) -> Result<f64, FieldError> {
    if value.is_finite() && value >= min && value <= max {
        Ok(value)
    } else {
        Err(FieldError {
            field: field.to_owned(),
            value: value.to_string(),
            limit: format!("a finite number in [{min}, {max}]"),
        })
    }
}

/// An integer `value` must be within `[min, max]`.
pub fn int_in_range(field: &str, value: i64, min: i64, max: i64) -> Result<i64, FieldError> {
    if (min..=max).contains(&value) {
        Ok(value)
    } else {
        Err(FieldError {
            field: field.to_owned(),
            value: value.to_string(),
            limit: format!("an integer in [{min}, {max}]"),
        })
    }
}

/// Every element of a joint vector must be finite and within `[-limit, limit]`.
pub fn joints(field: &str, q: [f64; 6], limit: f64) -> Result<[f64; 6], FieldError> {
    for (i, x) in q.iter().enumerate() {
        in_range(&format!("{field}[{i}]"), *x, -limit, limit)?;
    }
    Ok(q)
}

/// A host that must be a loopback or literal IPv4 address.
pub fn ipv4(field: &str, text: &str) -> Result<std::net::Ipv4Addr, FieldError> {
    text.parse().map_err(|_| FieldError {
        field: field.to_owned(),
        value: format!("{text:?}"),
        limit: "an IPv4 address such as 127.0.0.1".to_owned(),
    })
}
