//! `KEY=VALUE,KEY=VALUE` lists of numbers, the text of `--init`, `--setpoint`,
//! `--perturb` and `--spec`: each key once, each value a finite number. Errors name the
//! key as their field (an empty field for text that is not a list at all), for the caller
//! to anchor to its flag.

use crate::error::{clip, Error, Result};

/// The pairs of `text`, in order.
pub fn parse(text: &str) -> Result<Vec<(String, f64)>> {
    let mut out: Vec<(String, f64)> = Vec::new();
    for part in text.split(',').map(str::trim).filter(|p| !p.is_empty()) {
        let (k, v) = part
            .split_once('=')
            .ok_or_else(|| Error::at("", format!("`{}` is not KEY=VALUE", clip(part))))?;
        let k = k.trim().to_string();
        let v: f64 = v
            .trim()
            .parse()
            .map_err(|_| Error::at(k.as_str(), format!("`{}` is not a number", clip(v.trim()))))?;
        if !v.is_finite() {
            return Err(Error::at(k.as_str(), "value must be finite"));
        }
        if out.iter().any(|(o, _)| *o == k) {
            return Err(Error::at(k.as_str(), "given twice"));
        }
        out.push((k, v));
    }
    Ok(out)
}

/// `flag` followed by the field an error of [`parse`] (or of what reads its pairs) names:
/// `--init phi`, or `--init` alone.
pub fn flag_of(flag: &str, field: &str) -> String {
    if field.is_empty() {
        flag.to_string()
    } else {
        format!("{flag} {field}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pairs_and_errors_by_key() {
        assert_eq!(
            parse("z=2, phi=15").unwrap(),
            vec![("z".to_string(), 2.0), ("phi".to_string(), 15.0)]
        );
        let e = |t: &str| {
            parse(t)
                .unwrap_err()
                .as_flag(|f| Some(flag_of("--init", f)))
                .to_string()
        };
        assert_eq!(e("z"), "--init: `z` is not KEY=VALUE");
        assert_eq!(e("z=x"), "--init z: `x` is not a number");
        assert_eq!(e("z=1,z=2"), "--init z: given twice");
        assert_eq!(e("z=inf"), "--init z: value must be finite");
    }
}
