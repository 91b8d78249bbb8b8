//! Helpers shared by the integration tests that compare run outputs (each test file is its own
//! crate; this module is included with `mod common;`).

/// summary.json (or report.json) without its timings: every `seconds` object and every
/// `…_seconds` value dropped, the only thing allowed to differ between two runs.
pub fn without_timings(bytes: &[u8]) -> Vec<u8> {
    fn drop_seconds(v: &mut serde_json::Value) {
        match v {
            serde_json::Value::Object(map) => {
                map.retain(|key, _| key != "seconds" && !key.ends_with("_seconds"));
                map.values_mut().for_each(drop_seconds);
            }
            serde_json::Value::Array(items) => items.iter_mut().for_each(drop_seconds),
            _ => {}
        }
    }
    let mut json: serde_json::Value = serde_json::from_slice(bytes).expect("the file is JSON");
    drop_seconds(&mut json);
    serde_json::to_vec_pretty(&json).unwrap()
}
