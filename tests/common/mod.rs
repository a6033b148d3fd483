//! Helpers shared by the native tests that read the reference data in `tests/data/`.
#![allow(dead_code)] // each test file uses its own subset

use serde_json::Value;

/// The text of a file of the repository (`path` relative to its root).
pub fn data(path: &str) -> String {
    let p = format!("{}/{path}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{p}: {e}"))
}

/// A JSON file of the repository. Python's json writes NaN, which is not JSON: it is read as null.
pub fn json(path: &str) -> Value {
    serde_json::from_str(&data(path).replace("NaN", "null")).unwrap()
}

/// A reference file of `tests/data/`.
pub fn load(name: &str) -> Value {
    json(&format!("tests/data/{name}"))
}

/// A JSON array of numbers.
pub fn nums(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// A JSON array of [re, im] pairs.
pub fn pairs(v: &Value) -> Vec<(f64, f64)> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|p| (p[0].as_f64().unwrap(), p[1].as_f64().unwrap()))
        .collect()
}
