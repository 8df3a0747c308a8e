//! Snapshot helper shared by the snapshot tests.

use serde_json::Value;

/// Rounds every float of `v` to 6 significant digits, so snapshots hold across libm versions
/// while any change of behaviour shows up.
pub fn round(v: Value) -> Value {
    match v {
        Value::Number(n) => match n.as_f64() {
            Some(x) if n.is_f64() && x != 0.0 && x.is_finite() => {
                let digits = 6 - 1 - x.abs().log10().floor() as i32;
                let scale = 10f64.powi(digits);
                serde_json::json!((x * scale).round() / scale)
            }
            _ => Value::Number(n),
        },
        Value::Array(a) => Value::Array(a.into_iter().map(round).collect()),
        Value::Object(o) => Value::Object(o.into_iter().map(|(k, v)| (k, round(v))).collect()),
        other => other,
    }
}
