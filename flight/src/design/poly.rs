//! Real polynomials (coefficients highest power first, as MATLAB's `tf`) and their roots.

use anfis::error::{Error, Result};

/// A root of a real polynomial.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Root {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

/// Sum of two polynomials (aligned at the constant term).
pub fn add(a: &[f64], b: &[f64]) -> Vec<f64> {
    let n = a.len().max(b.len());
    let mut out = vec![0.0; n];
    for (i, v) in a.iter().rev().enumerate() {
        out[n - 1 - i] += v;
    }
    for (i, v) in b.iter().rev().enumerate() {
        out[n - 1 - i] += v;
    }
    out
}

/// Product of two polynomials.
pub fn mul(a: &[f64], b: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; a.len() + b.len() - 1];
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            out[i + j] += x * y;
        }
    }
    out
}

/// Value at a real point (Horner).
pub fn eval(p: &[f64], x: f64) -> f64 {
    p.iter().fold(0.0, |acc, c| acc * x + c)
}

/// Roots of a polynomial: the eigenvalues of its companion matrix (faer's real
/// eigensolver, which returns complex roots as exact conjugate pairs), sorted by real part
/// then imaginary part; imaginary parts below 1e-12·(1 + |re|) are set to 0. Leading zeros
/// are dropped.
pub fn roots(p: &[f64]) -> Result<Vec<Root>> {
    let first = p.iter().position(|c| *c != 0.0).unwrap_or(p.len());
    let p: Vec<f64> = p[first..].iter().map(|c| c / p[first]).collect();
    let n = p.len().saturating_sub(1);
    if n == 0 {
        return Ok(vec![]);
    }
    if p.iter().any(|c| !c.is_finite()) {
        return Err(Error::Numeric(format!(
            "polynomial {p:?} has non-finite coefficients"
        )));
    }
    // Companion matrix of the monic s^n + p1 s^(n−1) + … + pn: first row −p, ones below.
    let m = faer::Mat::<f64>::from_fn(n, n, |i, j| {
        if i == 0 {
            -p[j + 1]
        } else if i == j + 1 {
            1.0
        } else {
            0.0
        }
    });
    let ev = m.eigenvalues().map_err(|e| {
        Error::Numeric(format!(
            "the roots of the polynomial {p:?} did not converge ({e:?})"
        ))
    })?;
    let mut z: Vec<Root> = ev
        .iter()
        .map(|c| Root {
            re: c.re,
            im: if c.im.abs() <= 1e-12 * (1.0 + c.re.abs()) {
                0.0
            } else {
                c.im
            },
        })
        .collect();
    z.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
    Ok(z)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cubic_roots() {
        // (s + 4)(s² + 2s + 6) = s³ + 6s² + 14s + 24: roots −4, −1 ± j√5.
        let r = roots(&[1.0, 6.0, 14.0, 24.0]).unwrap();
        assert!((r[0].re + 4.0).abs() < 1e-12 && r[0].im == 0.0);
        assert!((r[1].re + 1.0).abs() < 1e-12 && (r[1].im + 5f64.sqrt()).abs() < 1e-12);
        assert!((r[2].re + 1.0).abs() < 1e-12 && (r[2].im - 5f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn real_roots_and_leading_zeros() {
        // 0·s³ + (s − 1)(s − 2)(s + 3) = s³ − 7s + 6.
        let r = roots(&[0.0, 1.0, 0.0, -7.0, 6.0]).unwrap();
        let re: Vec<f64> = r.iter().map(|z| z.re).collect();
        assert_eq!(r.len(), 3);
        for (got, want) in re.iter().zip([-3.0, 1.0, 2.0]) {
            assert!((got - want).abs() < 1e-12, "{re:?}");
        }
        assert!(r.iter().all(|z| z.im == 0.0));
        assert!(roots(&[1.0, f64::NAN]).is_err());
    }

    #[test]
    fn poly_ops() {
        assert_eq!(mul(&[1.0, 1.0], &[1.0, -1.0]), vec![1.0, 0.0, -1.0]);
        assert_eq!(add(&[1.0, 0.0, 0.0], &[2.0, 3.0]), vec![1.0, 2.0, 3.0]);
        assert_eq!(eval(&[1.0, 2.0, 3.0], 2.0), 11.0);
    }
}
