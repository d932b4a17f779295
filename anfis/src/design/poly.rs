//! Real polynomials (coefficients highest power first, as MATLAB's `tf`) and their roots.

/// A complex number, just enough for polynomial roots.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct C64 {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

impl C64 {
    fn new(re: f64, im: f64) -> C64 {
        C64 { re, im }
    }
    fn add(self, o: C64) -> C64 {
        C64::new(self.re + o.re, self.im + o.im)
    }
    fn sub(self, o: C64) -> C64 {
        C64::new(self.re - o.re, self.im - o.im)
    }
    fn mul(self, o: C64) -> C64 {
        C64::new(
            self.re * o.re - self.im * o.im,
            self.re * o.im + self.im * o.re,
        )
    }
    fn div(self, o: C64) -> C64 {
        let d = o.re * o.re + o.im * o.im;
        C64::new(
            (self.re * o.re + self.im * o.im) / d,
            (self.im * o.re - self.re * o.im) / d,
        )
    }
    fn abs(self) -> f64 {
        self.re.hypot(self.im)
    }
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

fn eval_c(p: &[f64], z: C64) -> (C64, C64) {
    // Value and derivative together.
    let mut v = C64::new(0.0, 0.0);
    let mut d = C64::new(0.0, 0.0);
    for c in p {
        d = d.mul(z).add(v);
        v = v.mul(z).add(C64::new(*c, 0.0));
    }
    (v, d)
}

/// Roots of a polynomial by the Aberth–Ehrlich iteration, sorted by real part then
/// imaginary part; conjugate pairs are made exact. Leading zeros are dropped.
pub fn roots(p: &[f64]) -> Vec<C64> {
    let first = p.iter().position(|c| *c != 0.0).unwrap_or(p.len());
    let p: Vec<f64> = p[first..].iter().map(|c| c / p[first]).collect();
    let n = p.len().saturating_sub(1);
    if n == 0 {
        return vec![];
    }
    // Start on a circle of the Cauchy bound radius, off the real axis.
    let radius = 1.0 + p[1..].iter().fold(0.0f64, |m, c| m.max(c.abs()));
    let mut z: Vec<C64> = (0..n)
        .map(|k| {
            let a = 2.0 * std::f64::consts::PI * k as f64 / n as f64 + 0.4;
            C64::new(radius * a.cos(), radius * a.sin())
        })
        .collect();
    for _ in 0..500 {
        let mut moved = 0.0f64;
        for i in 0..n {
            let (v, d) = eval_c(&p, z[i]);
            if v.abs() == 0.0 {
                continue;
            }
            let ratio = v.div(d);
            let mut s = C64::new(0.0, 0.0);
            for j in 0..n {
                if j != i {
                    s = s.add(C64::new(1.0, 0.0).div(z[i].sub(z[j])));
                }
            }
            let w = ratio.div(C64::new(1.0, 0.0).sub(ratio.mul(s)));
            z[i] = z[i].sub(w);
            moved = moved.max(w.abs() / (1.0 + z[i].abs()));
        }
        if moved < 1e-16 {
            break;
        }
    }
    for r in &mut z {
        if r.im.abs() <= 1e-12 * (1.0 + r.re.abs()) {
            r.im = 0.0;
        }
    }
    z.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
    z
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cubic_roots() {
        // (s + 4)(s² + 2s + 6) = s³ + 6s² + 14s + 24: roots −4, −1 ± j√5.
        let r = roots(&[1.0, 6.0, 14.0, 24.0]);
        assert!((r[0].re + 4.0).abs() < 1e-12 && r[0].im == 0.0);
        assert!((r[1].re + 1.0).abs() < 1e-12 && (r[1].im + 5f64.sqrt()).abs() < 1e-12);
        assert!((r[2].re + 1.0).abs() < 1e-12 && (r[2].im - 5f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn poly_ops() {
        assert_eq!(mul(&[1.0, 1.0], &[1.0, -1.0]), vec![1.0, 0.0, -1.0]);
        assert_eq!(add(&[1.0, 0.0, 0.0], &[2.0, 3.0]), vec![1.0, 2.0, 3.0]);
        assert_eq!(eval(&[1.0, 2.0, 3.0], 2.0), 11.0);
    }
}
