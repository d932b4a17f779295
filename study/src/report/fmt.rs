//! Number and flag formatting the report's tables share.

pub(super) fn secs(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.2} s")
    } else {
        "> 20 s (not settled)".into()
    }
}

pub(super) fn opt_secs(v: Option<f64>) -> String {
    v.map_or_else(|| "> 20 s (not settled)".into(), |v| format!("{v:.2} s"))
}

pub(super) fn yes(b: bool) -> &'static str {
    if b {
        "yes"
    } else {
        "**no**"
    }
}

pub(super) fn num(v: Option<f64>, digits: usize) -> String {
    v.map_or_else(|| "—".into(), |v| format!("{v:.digits$}"))
}

/// A number with up to five significant digits, no trailing zeros.
pub(super) fn short(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    if v.abs() >= 1e-3 && v.abs() < 1e5 {
        let digits = (4 - v.abs().log10().floor() as i32).max(0) as usize;
        let s = format!("{v:.digits$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        format!("{v:.3e}")
    }
}
