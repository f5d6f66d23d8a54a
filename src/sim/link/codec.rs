//! The small pieces both the link's scenario keys and its window keys are
//! written and read with: numbers as short as round-tripping allows, percent-
//! decoding, finite numbers named by their key, and values shortened for messages.

use crate::sim::FieldError;

/// A number as short as round-tripping allows: `2`, `0.1`, `1e-7`.
pub(super) fn num(v: f64) -> String {
    if v == 0.0 && v.is_sign_negative() {
        "-0".into()
    } else if v == v.trunc() && v.abs() < 1e15 {
        format!("{}", v as i64)
    } else {
        format!("{v:?}")
    }
}

pub(super) fn pairs(list: impl IntoIterator<Item = [f64; 2]>) -> String {
    list.into_iter().map(|[a, b]| format!("{}:{}", num(a), num(b))).collect::<Vec<_>>().join(",")
}

pub(super) fn decode(text: &str) -> Result<String, FieldError> {
    let plus = text.replace('+', " ");
    percent_encoding::percent_decode_str(&plus)
        .decode_utf8()
        .map(|c| c.trim().to_string())
        .map_err(|_| FieldError::new("link", "is not valid UTF-8 after percent-decoding"))
}

pub(super) fn number(key: &str, v: &str) -> Result<f64, FieldError> {
    match v.parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        _ => Err(FieldError::new(key, format!("must be a finite number, got {:?}", shorten(v)))),
    }
}

pub(super) fn shorten(v: &str) -> String {
    if v.chars().count() > 40 { format!("{}…", v.chars().take(40).collect::<String>()) } else { v.to_string() }
}
