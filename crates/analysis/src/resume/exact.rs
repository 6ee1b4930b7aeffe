//! Bit-exact JSON: every float of a manifest stored as its bit pattern, so that a resumed or
//! merged run compares and reads back exactly the spec it was started with.

use super::bail;
use super::ResumeError;
use crate::error::input;
use serde_json::Value;
use std::path::Path;

/// Replaces every float of a JSON value by `"f64:<16 hex digits>"` of its bits.
pub fn exact(v: Value) -> Value {
    match v {
        Value::Number(n) if n.is_f64() => {
            Value::String(format!("f64:{:016x}", n.as_f64().unwrap_or(0.0).to_bits()))
        }
        Value::Array(a) => Value::Array(a.into_iter().map(exact).collect()),
        Value::Object(o) => Value::Object(o.into_iter().map(|(k, v)| (k, exact(v))).collect()),
        other => other,
    }
}

/// Inverse of [`exact`].
pub fn inexact(v: Value) -> Result<Value, ResumeError> {
    Ok(match v {
        Value::String(s) if s.starts_with("f64:") => {
            let bits = u64::from_str_radix(&s[4..], 16)
                .map_err(|e| ResumeError::Damaged(format!("bad f64 in manifest: {e}")))?;
            let n = serde_json::Number::from_f64(f64::from_bits(bits))
                .ok_or_else(|| ResumeError::Damaged("non-finite f64 in manifest".into()))?;
            Value::Number(n)
        }
        Value::Array(a) => Value::Array(a.into_iter().map(inexact).collect::<Result<_, _>>()?),
        Value::Object(o) => Value::Object(
            o.into_iter()
                .map(|(k, v)| Ok((k, inexact(v)?)))
                .collect::<Result<_, ResumeError>>()?,
        ),
        other => other,
    })
}

/// The first path where two exact specs differ, with both values readable.
pub fn spec_difference(a: &Value, b: &Value) -> Option<String> {
    fn show(v: &Value) -> String {
        match inexact(v.clone()) {
            Ok(x) => x.to_string(),
            Err(_) => v.to_string(),
        }
    }
    fn walk(a: &Value, b: &Value, path: &str) -> Option<String> {
        match (a, b) {
            (Value::Object(x), Value::Object(y)) => {
                for (k, va) in x {
                    let p = if path.is_empty() {
                        k.clone()
                    } else {
                        format!("{path}.{k}")
                    };
                    match y.get(k) {
                        Some(vb) => {
                            if let Some(d) = walk(va, vb, &p) {
                                return Some(d);
                            }
                        }
                        None => return Some(format!("{p}: {} vs missing", show(va))),
                    }
                }
                y.keys()
                    .find(|k| !x.contains_key(*k))
                    .map(|k| format!("{path}.{k}: missing vs {}", show(&y[k])))
            }
            _ if a == b => None,
            _ => Some(format!(
                "{}: {} vs {}",
                if path.is_empty() { "spec" } else { path },
                show(a),
                show(b)
            )),
        }
    }
    walk(a, b, "")
}

/// Reads the manifest `name` of the run folder `dir` (a grid's or a map's, `what` for the
/// message) and checks its `format`; an input error naming `field` when it is missing or
/// unreadable.
pub fn read_manifest_file<M: serde::de::DeserializeOwned>(
    dir: &Path,
    name: &str,
    what: &str,
    field: &str,
    format: &str,
    format_of: impl Fn(&M) -> &String,
) -> Result<M, ResumeError> {
    let p = dir.join(name);
    let text = std::fs::read_to_string(&p)
        .map_err(|_| input(format!("{field}: {} is not {what} (no {name})", dir.display())))?;
    let m: M = serde_json::from_str(&text)
        .map_err(|e| input(format!("{field}: {}: unreadable manifest: {e}", p.display())))?;
    if format_of(&m) != format {
        bail!(
            "{}: manifest format '{}', expected '{format}'",
            p.display(),
            format_of(&m)
        );
    }
    Ok(m)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_round_trips_every_float_bit_for_bit() {
        let v = serde_json::json!({"a": 0.1, "b": [1e-300, -2.5], "c": 3, "d": "x"});
        let e = exact(v.clone());
        assert_eq!(e["a"], Value::String(format!("f64:{:016x}", 0.1f64.to_bits())));
        assert_eq!(e["c"], Value::from(3));
        assert_eq!(inexact(e).unwrap(), v);
    }

    #[test]
    fn spec_difference_names_the_first_differing_path() {
        let a = exact(serde_json::json!({"x": {"y": 1.5, "z": 2.0}}));
        let b = exact(serde_json::json!({"x": {"y": 1.5, "z": 3.0}}));
        assert_eq!(spec_difference(&a, &a), None);
        assert_eq!(spec_difference(&a, &b).as_deref(), Some("x.z: 2.0 vs 3.0"));
    }
}
