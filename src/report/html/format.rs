//! Formatting of report numbers: significant digits, uncertainties, durations, memory.

use super::model::Value;
use crate::figures::style::significant;

/// "1.400" → "1.4", "161.0" → "161": a table cell shows a number as written in the paper.
fn trimmed(s: String) -> String {
    if s.contains('.') && !s.contains('×') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// "30.57 ± 0.12" or "30.57" (trailing zeros dropped: "1.4 ± 0.4"); `None` if any part is
/// non-finite (the caller refuses those).
pub(crate) fn value(v: &Value) -> Option<String> {
    if !v.value.is_finite() {
        return None;
    }
    match v.plus_minus {
        None => Some(trimmed(significant(v.value, 4))),
        Some(e) if e.is_finite() => {
            // the value to the decimals of its uncertainty: "1.0 ± 0.6", "167 ± 31"
            let err = trimmed(significant(e, 2));
            let plain = !err.contains('×') && (1e-3..1e5).contains(&v.value.abs());
            let val = if plain {
                let d = err.split_once('.').map_or(0, |(_, f)| f.len());
                format!("{:.d$}", v.value)
            } else {
                trimmed(significant(v.value, 4))
            };
            Some(format!("{val} ± {err}"))
        }
        Some(_) => None,
    }
}

/// "12.3 ms", "4.56 s", "2 min 5 s".
pub(crate) fn duration(s: f64) -> Option<String> {
    if !s.is_finite() || s < 0.0 {
        return None;
    }
    Some(if s < 1e-3 {
        format!("{:.0} µs", s * 1e6)
    } else if s < 1.0 {
        format!("{:.1} ms", s * 1e3)
    } else if s < 120.0 {
        format!("{s:.2} s")
    } else {
        format!("{} min {:.0} s", (s / 60.0).floor(), s % 60.0)
    })
}

/// Binary units: "512 B", "3.4 MiB".
pub(crate) fn memory(bytes: u64) -> String {
    const UNITS: [&str; 5] = ["B", "KiB", "MiB", "GiB", "TiB"];
    let mut v = bytes as f64;
    let mut k = 0;
    while v >= 1024.0 && k < UNITS.len() - 1 {
        v /= 1024.0;
        k += 1;
    }
    if k == 0 {
        format!("{bytes} B")
    } else {
        format!("{v:.1} {}", UNITS[k])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_durations_memory() {
        assert_eq!(
            value(&Value::with_error(30.5722, 0.123)).as_deref(),
            Some("30.57 ± 0.12")
        );
        assert_eq!(
            value(&Value::with_error(1.4, 0.4)).as_deref(),
            Some("1.4 ± 0.4")
        );
        assert_eq!(
            value(&Value::with_error(1.0, 0.6)).as_deref(),
            Some("1.0 ± 0.6")
        );
        assert_eq!(
            value(&Value::with_error(166.9, 31.4)).as_deref(),
            Some("167 ± 31")
        );
        assert_eq!(value(&Value::exact(388.0)).as_deref(), Some("388"));
        assert_eq!(value(&Value::exact(6.87e-3)).as_deref(), Some("0.00687"));
        assert_eq!(value(&Value::exact(5.6e-5)).as_deref(), Some("5.6×10⁻⁵"));
        assert_eq!(value(&Value::exact(f64::NAN)), None);
        assert_eq!(value(&Value::with_error(1.0, f64::INFINITY)), None);
        assert_eq!(duration(0.0123).as_deref(), Some("12.3 ms"));
        assert_eq!(duration(125.0).as_deref(), Some("2 min 5 s"));
        assert_eq!(duration(-1.0), None);
        assert_eq!(memory(512), "512 B");
        assert_eq!(memory(3 * 1024 * 1024 + 400 * 1024), "3.4 MiB");
    }
}
