//! Membership functions of MATLAB's Fuzzy Logic Toolbox, with MATLAB's parameter order and
//! its evaluation rules at breakpoints and degenerate parameters (the toolbox's C
//! evaluator, which `evalfis` uses):
//!
//! | type | params | μ(x) |
//! |---|---|---|
//! | gbellmf | [a b c] | 1/(1 + (((x−c)/a)²)^b) |
//! | gaussmf | [σ c] | exp(−(x−c)²/(2σ²)) |
//! | gauss2mf | [σ₁ c₁ σ₂ c₂] | left Gaussian for x < c₁ (else 1) × right Gaussian for x > c₂ (else 1) |
//! | trimf | [a b c] | max(min((x−a)/(b−a), (c−x)/(c−b)), 0); shoulders when a = b or b = c |
//! | trapmf | [a b c d] | min(rise, 1, fall) with vertical edges when a = b or c = d |
//! | sigmf | [a c] | 1/(1 + exp(−a(x−c))) |
//! | dsigmf | [a₁ c₁ a₂ c₂] | \|sig₁ − sig₂\| |
//! | psigmf | [a₁ c₁ a₂ c₂] | sig₁ · sig₂ |
//! | smf | [a b] | spline 0→1 between a and b (step at (a+b)/2 when a ≥ b) |
//! | zmf | [a b] | spline 1→0 between a and b (step at (a+b)/2 when a ≥ b) |
//! | pimf | [a b c d] | smf(x, [a b]) · zmf(x, [c d]) |
//!
//! Derivatives with respect to the parameters are analytic (piecewise functions take the
//! derivative of the piece that evaluates x); tests check them against finite differences.

use serde::{Deserialize, Serialize};

/// A membership-function family. The discriminants are the family codes the generated
/// firmware's tables use (`anfis_codegen::Family` has the same values; a test of the
/// bridge in `anfis-study` checks every family through both runtimes).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[repr(u8)]
pub enum MfKind {
    /// Generalized bell, [a b c].
    #[serde(rename = "gbellmf")]
    GBell = 0,
    /// Gaussian, [σ c].
    #[serde(rename = "gaussmf")]
    Gauss = 1,
    /// Two-sided Gaussian, [σ₁ c₁ σ₂ c₂].
    #[serde(rename = "gauss2mf")]
    Gauss2 = 2,
    /// Triangle, [a b c].
    #[serde(rename = "trimf")]
    Tri = 3,
    /// Trapezoid, [a b c d].
    #[serde(rename = "trapmf")]
    Trap = 4,
    /// Sigmoid, [a c].
    #[serde(rename = "sigmf")]
    Sig = 5,
    /// Difference of sigmoids, [a₁ c₁ a₂ c₂].
    #[serde(rename = "dsigmf")]
    DSig = 6,
    /// Product of sigmoids, [a₁ c₁ a₂ c₂].
    #[serde(rename = "psigmf")]
    PSig = 7,
    /// Pi-shaped, [a b c d].
    #[serde(rename = "pimf")]
    Pi = 8,
    /// S-shaped, [a b].
    #[serde(rename = "smf")]
    S = 9,
    /// Z-shaped, [a b].
    #[serde(rename = "zmf")]
    Z = 10,
}

impl MfKind {
    /// All families.
    pub const ALL: [MfKind; 11] = [
        MfKind::GBell,
        MfKind::Gauss,
        MfKind::Gauss2,
        MfKind::Tri,
        MfKind::Trap,
        MfKind::Sig,
        MfKind::DSig,
        MfKind::PSig,
        MfKind::Pi,
        MfKind::S,
        MfKind::Z,
    ];

    /// MATLAB's name (`gbellmf`, …).
    pub fn name(self) -> &'static str {
        match self {
            MfKind::GBell => "gbellmf",
            MfKind::Gauss => "gaussmf",
            MfKind::Gauss2 => "gauss2mf",
            MfKind::Tri => "trimf",
            MfKind::Trap => "trapmf",
            MfKind::Sig => "sigmf",
            MfKind::DSig => "dsigmf",
            MfKind::PSig => "psigmf",
            MfKind::Pi => "pimf",
            MfKind::S => "smf",
            MfKind::Z => "zmf",
        }
    }

    /// Parses MATLAB's name, with or without the `mf` suffix (`gbell`, `gbellmf`).
    pub fn parse(s: &str) -> Option<MfKind> {
        let s = s.trim();
        MfKind::ALL
            .into_iter()
            .find(|k| k.name() == s || k.name().strip_suffix("mf") == Some(s))
    }

    /// Number of parameters.
    pub fn n_params(self) -> usize {
        match self {
            MfKind::Gauss | MfKind::Sig | MfKind::S | MfKind::Z => 2,
            MfKind::GBell | MfKind::Tri => 3,
            MfKind::Gauss2 | MfKind::Trap | MfKind::DSig | MfKind::PSig | MfKind::Pi => 4,
        }
    }
}

/// A membership function: family and parameters (only the first `kind.n_params()` used).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mf {
    /// Family.
    pub kind: MfKind,
    /// Parameters in MATLAB's order; unused slots are 0.
    pub p: [f64; 4],
}

#[inline]
fn sig(a: f64, c: f64, x: f64) -> f64 {
    1.0 / (1.0 + (-a * (x - c)).exp())
}

/// gbellmf's ∂μ/∂(a, b, c) at x, given t² = ((x − c)/a)² ≠ 0, μ and tb = (t²)ᵇ: with
/// ∂μ/∂tb = −μ², ∂tb/∂a = −2b·tb/a, ∂tb/∂b = tb·ln t², ∂tb/∂c = −2b·tb/(x − c).
#[inline]
fn gbell_grad(p: &[f64], x: f64, t2: f64, mu: f64, tb: f64, out: &mut [f64; 4]) {
    let (a, b, c) = (p[0], p[1], p[2]);
    let dy_dtb = -mu * mu;
    out[0] = dy_dtb * (-2.0 * b * tb / a);
    out[1] = dy_dtb * (tb * t2.ln());
    out[2] = dy_dtb * (-2.0 * b * tb / (x - c));
}

/// gaussmf's ∂μ/∂(σ, c) at x given μ: μ·d²/σ³ and μ·d/σ², d = x − c.
#[inline]
fn gauss_grad(s: f64, c: f64, x: f64, mu: f64, out: &mut [f64; 4]) {
    let d = x - c;
    out[0] = mu * d * d / (s * s * s);
    out[1] = mu * d / (s * s);
}

#[inline]
fn gauss(s: f64, c: f64, x: f64) -> f64 {
    let t = (x - c) / s;
    (-t * t / 2.0).exp()
}

#[inline]
fn smf(a: f64, b: f64, x: f64) -> f64 {
    if a >= b {
        return if x >= (a + b) / 2.0 { 1.0 } else { 0.0 };
    }
    if x <= a {
        0.0
    } else if x <= (a + b) / 2.0 {
        let t = (x - a) / (b - a);
        2.0 * t * t
    } else if x <= b {
        let t = (b - x) / (b - a);
        1.0 - 2.0 * t * t
    } else {
        1.0
    }
}

#[inline]
fn zmf(a: f64, b: f64, x: f64) -> f64 {
    if a >= b {
        return if x <= (a + b) / 2.0 { 1.0 } else { 0.0 };
    }
    if x <= a {
        1.0
    } else if x <= (a + b) / 2.0 {
        let t = (x - a) / (b - a);
        1.0 - 2.0 * t * t
    } else if x <= b {
        let t = (b - x) / (b - a);
        2.0 * t * t
    } else {
        0.0
    }
}

/// d smf / d(a, b) at x (0 on the flat parts and for the step form).
fn smf_d(a: f64, b: f64, x: f64) -> [f64; 2] {
    if a >= b || x <= a || x > b {
        return [0.0; 2];
    }
    let w = b - a;
    if x <= (a + b) / 2.0 {
        // 2((x−a)/w)²
        let t = (x - a) / w;
        let dt_da = (-(w) + (x - a)) / (w * w); // d/da of (x−a)/(b−a)
        let dt_db = -(x - a) / (w * w);
        [4.0 * t * dt_da, 4.0 * t * dt_db]
    } else {
        // 1 − 2((b−x)/w)²
        let t = (b - x) / w;
        let dt_da = (b - x) / (w * w);
        let dt_db = (w - (b - x)) / (w * w);
        [-4.0 * t * dt_da, -4.0 * t * dt_db]
    }
}

fn zmf_d(a: f64, b: f64, x: f64) -> [f64; 2] {
    // zmf = 1 − smf on the spline part (same breakpoints, mirrored pieces).
    let d = smf_d(a, b, x);
    [-d[0], -d[1]]
}

impl Mf {
    /// A membership function from a parameter slice (length must be `kind.n_params()`).
    pub fn new(kind: MfKind, params: &[f64]) -> Mf {
        let mut p = [0.0; 4];
        p[..params.len().min(4)].copy_from_slice(&params[..params.len().min(4)]);
        Mf { kind, p }
    }

    /// The parameters in use.
    pub fn params(&self) -> &[f64] {
        &self.p[..self.kind.n_params()]
    }

    /// μ(x).
    #[inline]
    pub fn eval(&self, x: f64) -> f64 {
        let p = &self.p;
        match self.kind {
            MfKind::GBell => {
                let t = (x - p[2]) / p[0];
                let t2 = t * t;
                if t2 == 0.0 && p[1] == 0.0 {
                    0.5
                } else if t2 == 0.0 && p[1] < 0.0 {
                    0.0
                } else if p[1] == 2.0 {
                    1.0 / (1.0 + t2 * t2)
                } else {
                    1.0 / (1.0 + t2.powf(p[1]))
                }
            }
            MfKind::Gauss => gauss(p[0], p[1], x),
            MfKind::Gauss2 => {
                let l = if x >= p[1] { 1.0 } else { gauss(p[0], p[1], x) };
                let r = if x <= p[3] { 1.0 } else { gauss(p[2], p[3], x) };
                l * r
            }
            MfKind::Tri => {
                let (a, b, c) = (p[0], p[1], p[2]);
                if a == b && b == c {
                    (x == a) as u8 as f64
                } else if a == b {
                    if b <= x && x <= c {
                        (c - x) / (c - b)
                    } else {
                        0.0
                    }
                } else if b == c {
                    if a <= x && x <= b {
                        (x - a) / (b - a)
                    } else {
                        0.0
                    }
                } else {
                    ((x - a) / (b - a)).min((c - x) / (c - b)).max(0.0)
                }
            }
            MfKind::Trap => {
                let (a, b, c, d) = (p[0], p[1], p[2], p[3]);
                let y1 = if b <= x {
                    1.0
                } else if x < a {
                    0.0
                } else if a != b {
                    (x - a) / (b - a)
                } else {
                    0.0
                };
                let y2 = if x <= c {
                    1.0
                } else if d < x {
                    0.0
                } else if c != d {
                    (d - x) / (d - c)
                } else {
                    0.0
                };
                y1.min(y2)
            }
            MfKind::Sig => sig(p[0], p[1], x),
            MfKind::DSig => (sig(p[0], p[1], x) - sig(p[2], p[3], x)).abs(),
            MfKind::PSig => sig(p[0], p[1], x) * sig(p[2], p[3], x),
            MfKind::Pi => smf(p[0], p[1], x) * zmf(p[2], p[3], x),
            MfKind::S => smf(p[0], p[1], x),
            MfKind::Z => zmf(p[0], p[1], x),
        }
    }

    /// μ(x) and an auxiliary value that [`Mf::grad_aux`] reuses to avoid recomputing a
    /// power: for gbellmf ((x−c)/a)²ᵇ, otherwise unused.
    #[inline]
    pub fn eval_aux(&self, x: f64) -> (f64, f64) {
        if self.kind == MfKind::GBell {
            let p = &self.p;
            let t = (x - p[2]) / p[0];
            let t2 = t * t;
            if t2 == 0.0 {
                return (self.eval(x), 0.0);
            }
            let tb = if p[1] == 2.0 { t2 * t2 } else { t2.powf(p[1]) };
            (1.0 / (1.0 + tb), tb)
        } else {
            (self.eval(x), 0.0)
        }
    }

    /// [`Mf::grad`] given μ(x) and the auxiliary value from [`Mf::eval_aux`] at the same x
    /// (μ is exactly what [`Mf::grad`] would recompute).
    #[inline]
    pub fn grad_aux(&self, x: f64, mu: f64, aux: f64, out: &mut [f64; 4]) {
        *out = [0.0; 4];
        let p = &self.p;
        match self.kind {
            MfKind::Gauss => gauss_grad(p[0], p[1], x, mu, out),
            MfKind::GBell => {
                let t = (x - p[2]) / p[0];
                if t * t != 0.0 {
                    gbell_grad(p, x, t * t, mu, aux, out);
                }
            }
            _ => self.grad(x, out),
        }
    }

    /// ∂μ/∂pₖ at x for each parameter, written to `out[..n_params]`.
    pub fn grad(&self, x: f64, out: &mut [f64; 4]) {
        *out = [0.0; 4];
        let p = &self.p;
        match self.kind {
            MfKind::GBell => {
                let t = (x - p[2]) / p[0];
                let t2 = t * t;
                if t2 == 0.0 {
                    return; // flat top: every derivative is 0 (b > 0)
                }
                let tb = if p[1] == 2.0 { t2 * t2 } else { t2.powf(p[1]) };
                gbell_grad(p, x, t2, 1.0 / (1.0 + tb), tb, out);
            }
            MfKind::Gauss => gauss_grad(p[0], p[1], x, gauss(p[0], p[1], x), out),
            MfKind::Gauss2 => {
                let l = if x >= p[1] { 1.0 } else { gauss(p[0], p[1], x) };
                let r = if x <= p[3] { 1.0 } else { gauss(p[2], p[3], x) };
                if x < p[1] {
                    let d = x - p[1];
                    out[0] = r * l * d * d / p[0].powi(3);
                    out[1] = r * l * d / (p[0] * p[0]);
                }
                if x > p[3] {
                    let d = x - p[3];
                    out[2] = l * r * d * d / p[2].powi(3);
                    out[3] = l * r * d / (p[2] * p[2]);
                }
            }
            MfKind::Tri => {
                let (a, b, c) = (p[0], p[1], p[2]);
                if a < x && x < b && a != b {
                    // (x−a)/(b−a)
                    let w = b - a;
                    let rising = (x - a) / w;
                    let falling = if c != b {
                        (c - x) / (c - b)
                    } else {
                        f64::INFINITY
                    };
                    if rising <= falling {
                        out[0] = (x - b) / (w * w);
                        out[1] = -(x - a) / (w * w);
                    }
                }
                if b < x && x < c && b != c {
                    let w = c - b;
                    let falling = (c - x) / w;
                    let rising = if a != b {
                        (x - a) / (b - a)
                    } else {
                        f64::INFINITY
                    };
                    if falling < rising {
                        out[1] = (c - x) / (w * w);
                        out[2] = (x - b) / (w * w);
                    }
                }
            }
            MfKind::Trap => {
                let (a, b, c, d) = (p[0], p[1], p[2], p[3]);
                let y1 = if b <= x {
                    1.0
                } else if x < a || a == b {
                    0.0
                } else {
                    (x - a) / (b - a)
                };
                let y2 = if x <= c {
                    1.0
                } else if d < x || c == d {
                    0.0
                } else {
                    (d - x) / (d - c)
                };
                if y1 <= y2 && a <= x && x < b && a != b {
                    let w = b - a;
                    out[0] = (x - b) / (w * w);
                    out[1] = -(x - a) / (w * w);
                } else if y2 < y1 && c < x && x <= d && c != d {
                    let w = d - c;
                    out[2] = (d - x) / (w * w);
                    out[3] = (x - c) / (w * w);
                }
            }
            MfKind::Sig => {
                let y = sig(p[0], p[1], x);
                let g = y * (1.0 - y);
                out[0] = g * (x - p[1]);
                out[1] = -g * p[0];
            }
            MfKind::DSig | MfKind::PSig => {
                let y1 = sig(p[0], p[1], x);
                let y2 = sig(p[2], p[3], x);
                let g1 = [y1 * (1.0 - y1) * (x - p[1]), -y1 * (1.0 - y1) * p[0]];
                let g2 = [y2 * (1.0 - y2) * (x - p[3]), -y2 * (1.0 - y2) * p[2]];
                if self.kind == MfKind::DSig {
                    let s = if y1 >= y2 { 1.0 } else { -1.0 };
                    *out = [s * g1[0], s * g1[1], -s * g2[0], -s * g2[1]];
                } else {
                    *out = [y2 * g1[0], y2 * g1[1], y1 * g2[0], y1 * g2[1]];
                }
            }
            MfKind::Pi => {
                let s = smf(p[0], p[1], x);
                let z = zmf(p[2], p[3], x);
                let ds = smf_d(p[0], p[1], x);
                let dz = zmf_d(p[2], p[3], x);
                *out = [z * ds[0], z * ds[1], s * dz[0], s * dz[1]];
            }
            MfKind::S => {
                let d = smf_d(p[0], p[1], x);
                out[0] = d[0];
                out[1] = d[1];
            }
            MfKind::Z => {
                let d = zmf_d(p[0], p[1], x);
                out[0] = d[0];
                out[1] = d[1];
            }
        }
    }

    /// Why the parameters are invalid for evaluation, if they are (MATLAB's evaluator
    /// rejects the same cases).
    pub fn invalid(&self) -> Option<String> {
        let p = self.params();
        if p.iter().any(|v| !v.is_finite()) {
            return Some("parameters must be finite".into());
        }
        match self.kind {
            MfKind::GBell if p[0] == 0.0 => Some("gbellmf width a must not be 0".into()),
            MfKind::Gauss if p[0] == 0.0 => Some("gaussmf sigma must not be 0".into()),
            MfKind::Gauss2 if p[0] == 0.0 || p[2] == 0.0 => {
                Some("gauss2mf sigmas must not be 0".into())
            }
            MfKind::Tri if !(p[0] <= p[1] && p[1] <= p[2]) => {
                Some("trimf needs a <= b <= c".into())
            }
            MfKind::Trap if !(p[0] <= p[1] && p[1] <= p[2] && p[2] <= p[3]) => {
                Some("trapmf needs a <= b <= c <= d".into())
            }
            _ => None,
        }
    }

    /// Restores validity after a gradient step without changing μ where possible: widths
    /// that are sign-symmetric (gbell a, Gaussian σ) are made positive and kept away from
    /// 0; ordered breakpoints (trimf, trapmf, pimf) are sorted.
    pub fn repair(&mut self, min_width: f64) {
        let n = self.kind.n_params();
        match self.kind {
            MfKind::GBell | MfKind::Gauss => self.p[0] = self.p[0].abs().max(min_width),
            MfKind::Gauss2 => {
                self.p[0] = self.p[0].abs().max(min_width);
                self.p[2] = self.p[2].abs().max(min_width);
            }
            MfKind::Tri | MfKind::Trap | MfKind::Pi => self.p[..n].sort_by(f64::total_cmp),
            _ => {}
        }
    }
}
