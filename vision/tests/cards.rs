//! Model cards: a good card parses into bounded types, and every bad field is refused with
//! an error that names the card, the field and the value.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use lava_vision::card::{CardError, Decode, ModelCard, NetName};
use std::path::Path;

const GOOD: &str = r#"
name = "scoopnet"
onnx = "scoopnet.onnx"
onnx_sha256 = "00112233445566778899aabbccddeeff00112233445566778899aabbccddeeff"
opset = 17
architecture = "MobileNetV2"

[input]
name = "image"
shape = [1, 3, 224, 224]
layout = "NCHW"
colour = "RGB"
resize = "area"
scale = 0.00392156862745098
mean = [0.485, 0.456, 0.406]
std = [0.229, 0.224, 0.225]

[[outputs]]
name = "p_deep"
shape = [1, 1]
meaning = "probability of deep"

[decode]
threshold = 0.5

[training]
epochs = 3

[metrics]
accuracy = 1.0
"#;

fn parse(text: &str) -> Result<ModelCard, CardError> {
    ModelCard::parse(Path::new("/models/scoopnet.card.toml"), text)
}

fn field_error(text: &str) -> (String, String) {
    match parse(text) {
        Err(CardError::Field { field, value, .. }) => (field.to_owned(), value),
        other => panic!("expected a field error, got {other:?}"),
    }
}

#[test]
fn a_good_card_parses() {
    let c = parse(GOOD).unwrap();
    assert_eq!(c.name, NetName::ScoopNet);
    assert_eq!(c.onnx, Path::new("/models/scoopnet.onnx"));
    assert_eq!((c.input.width, c.input.height), (224, 224));
    assert_eq!(c.decode, Decode::ScoopNet { threshold: 0.5 });
    assert_eq!(c.output("p_deep").unwrap().shape, vec![1, 1]);
}

#[test]
fn bad_fields_are_named() {
    let cases = [
        (
            "name = \"scoopnet\"",
            "name = \"hotdognet\"",
            "name",
            "hotdognet",
        ),
        (
            "shape = [1, 3, 224, 224]",
            "shape = [1, 3, 224]",
            "input.shape",
            "224",
        ),
        (
            "shape = [1, 3, 224, 224]",
            "shape = [2, 3, 224, 224]",
            "input.shape",
            "2",
        ),
        (
            "layout = \"NCHW\"",
            "layout = \"NHWC\"",
            "input.layout",
            "NHWC",
        ),
        (
            "colour = \"RGB\"",
            "colour = \"BGR\"",
            "input.colour",
            "BGR",
        ),
        (
            "std = [0.229, 0.224, 0.225]",
            "std = [0.229, 0.0, 0.225]",
            "input.std",
            "0.0",
        ),
        (
            "threshold = 0.5",
            "threshold = 1.5",
            "decode.threshold",
            "1.5",
        ),
        ("opset = 17", "opset = 99", "opset", "99"),
        (
            "onnx = \"scoopnet.onnx\"",
            "onnx = \"../x.onnx\"",
            "onnx",
            "../x.onnx",
        ),
    ];
    for (from, to, field, value) in cases {
        let text = GOOD.replacen(from, to, 1);
        let (f, v) = field_error(&text);
        assert_eq!(f, field, "{to}");
        assert!(v.contains(value), "{to}: value {v}");
    }
}

#[test]
fn unknown_keys_and_bad_toml_name_the_line() {
    let text = GOOD.replacen("opset = 17", "opset = 17\nbatch = 4", 1);
    match parse(&text) {
        Err(CardError::Parse { path, message }) => {
            assert!(path.ends_with("scoopnet.card.toml"));
            assert!(message.contains("batch"), "{message}");
        }
        other => panic!("{other:?}"),
    }
    assert!(matches!(parse("name = "), Err(CardError::Parse { .. })));
}

#[test]
fn decode_sections_are_checked_per_network() {
    let target = GOOD.replacen("name = \"scoopnet\"", "name = \"targetnet\"", 1);
    let (f, _) = field_error(&target);
    assert_eq!(f, "decode.classes");
    let depth = GOOD
        .replacen("name = \"scoopnet\"", "name = \"depthnet\"", 1)
        .replacen("threshold = 0.5", "unit = \"m\"\nbins = [0.04, 0.02]", 1);
    let (f, _) = field_error(&depth);
    assert_eq!(f, "decode.bins");
}

#[test]
fn a_missing_card_names_the_file() {
    let e = ModelCard::load(Path::new("/nonexistent/scoopnet.card.toml")).unwrap_err();
    assert!(
        e.to_string().contains("/nonexistent/scoopnet.card.toml"),
        "{e}"
    );
}
