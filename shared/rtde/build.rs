//! Generates the controller's variable name -> type table from `rtde-variable-types.json`.
//!
//! The JSON file (copied from `shared/reference/rtde-variable-types.json`, which was extracted
//! from Universal Robots' client library) is the single source of truth. The generated table is
//! sorted by name so that look-ups are a binary search with no allocation.

// A build script reports a broken input by failing the build: panicking is its error channel.
#![allow(clippy::panic)]

use std::{env, fs, path::PathBuf};

/// The controller's input variables that are not input registers (RTDE guide, "Controller
/// inputs"). Note `standard_analog_output_0` (input) versus `standard_analog_output0` (output).
const WRITABLE: &[&str] = &[
    "speed_slider_mask",
    "speed_slider_fraction",
    "standard_digital_output_mask",
    "standard_digital_output",
    "configurable_digital_output_mask",
    "configurable_digital_output",
    "standard_analog_output_mask",
    "standard_analog_output_type",
    "standard_analog_output_0",
    "standard_analog_output_1",
    "external_force_torque",
    "tool_digital_output_mask",
    "tool_digital_output",
];

fn main() {
    let src = "rtde-variable-types.json";
    println!("cargo:rerun-if-changed={src}");
    let text = fs::read_to_string(src).unwrap_or_else(|e| panic!("read {src}: {e}"));
    let map: serde_json::Map<String, serde_json::Value> =
        serde_json::from_str(&text).unwrap_or_else(|e| panic!("parse {src}: {e}"));
    let mut rows = Vec::new();
    for (name, ty) in &map {
        let ty = ty
            .as_str()
            .unwrap_or_else(|| panic!("{src}: type of {name} is not a string"));
        let is_input = name.starts_with("input_") || WRITABLE.contains(&name.as_str());
        let variant = match ty {
            "BOOL" => "Bool",
            "UINT8" => "Uint8",
            "UINT32" => "Uint32",
            "UINT64" => "Uint64",
            "INT32" => "Int32",
            "DOUBLE" => "Double",
            "VECTOR3D" => "Vector3d",
            "VECTOR6D" => "Vector6d",
            "VECTOR6INT32" => "Vector6Int32",
            "VECTOR6UINT32" => "Vector6Uint32",
            other => panic!("{src}: unknown type {other} for {name}"),
        };
        rows.push((name.clone(), variant, is_input));
    }
    rows.sort();
    let mut out = String::from(
        "/// Every variable the controller knows, sorted by name: (name, type, writable as input).\n\
         pub(crate) static VARIABLES: &[(&str, FieldType, bool)] = &[\n",
    );
    for (name, variant, is_input) in rows {
        out.push_str(&format!(
            "    ({name:?}, FieldType::{variant}, {is_input}),\n"
        ));
    }
    out.push_str("];\n");
    let dest = PathBuf::from(env::var("OUT_DIR").unwrap_or_else(|e| panic!("OUT_DIR: {e}")));
    fs::write(dest.join("variables_table.rs"), out).unwrap_or_else(|e| panic!("write table: {e}"));
}
