//! FLL's terms as MATLAB's membership functions and consequents, both ways, with
//! fuzzylite's parameter orders (Gaussian mean σ → gaussmf [σ mean]; Bell centre width
//! slope → gbellmf [width slope centre]; Sigmoid inflection slope → sigmf [slope
//! inflection]).

use std::path::Path;

use super::lines::numbers;
use crate::error::{clip, Error, Result};
use crate::fis::{Consequent, Mf, MfKind};

/// An FLL term as a MATLAB output MF or input MF: (name, consequent).
pub(super) fn term(
    path: &Path,
    line: usize,
    value: &str,
    n_inputs: usize,
) -> Result<(String, Consequent)> {
    let words: Vec<&str> = value.split_whitespace().collect();
    let bad = |m: String| Error::file(path, Some(line), m);
    if words.len() < 2 {
        return Err(bad(format!(
            "expected `term: name Type parameters`, got `{}`",
            clip(value)
        )));
    }
    let (name, ty, rest) = (words[0], words[1], &words[2..]);
    let p = numbers(path, line, rest)?;
    let want = |n: usize| -> Result<&[f64]> {
        match p.len() {
            k if k == n => Ok(&p[..]),
            // fuzzylite's optional last parameter is the term's height.
            k if k == n + 1 && p[n] == 1.0 => Ok(&p[..n]),
            k if k == n + 1 => Err(bad(format!(
                "term `{}` has height {}: MATLAB's membership functions reach 1",
                clip(name),
                p[n]
            ))),
            _ => Err(bad(format!("{ty} takes {n} parameters, got {}", p.len()))),
        }
    };
    let mf = |kind: MfKind, q: &[f64]| Consequent::Set(Mf::new(kind, q));
    let c = match ty {
        "Triangle" => mf(MfKind::Tri, want(3)?),
        "Trapezoid" => mf(MfKind::Trap, want(4)?),
        "Gaussian" => {
            let q = want(2)?;
            mf(MfKind::Gauss, &[q[1], q[0]])
        }
        "GaussianProduct" => {
            let q = want(4)?;
            mf(MfKind::Gauss2, &[q[1], q[0], q[3], q[2]])
        }
        "Bell" => {
            let q = want(3)?;
            mf(MfKind::GBell, &[q[1], q[2], q[0]])
        }
        "Sigmoid" => {
            let q = want(2)?;
            mf(MfKind::Sig, &[q[1], q[0]])
        }
        "SigmoidDifference" => {
            let q = want(4)?;
            mf(MfKind::DSig, &[q[1], q[0], q[2], q[3]])
        }
        "SigmoidProduct" => {
            let q = want(4)?;
            mf(MfKind::PSig, &[q[1], q[0], q[2], q[3]])
        }
        "PiShape" => mf(MfKind::Pi, want(4)?),
        "SShape" => mf(MfKind::S, want(2)?),
        "ZShape" => mf(MfKind::Z, want(2)?),
        "Constant" => Consequent::Constant(want(1)?[0]),
        "Linear" => {
            if p.len() != n_inputs + 1 {
                return Err(bad(format!(
                    "Linear takes {} coefficients (one per input and a constant), got {}",
                    n_inputs + 1,
                    p.len()
                )));
            }
            Consequent::Linear(p.clone())
        }
        other => {
            return Err(bad(format!(
                "term type `{}` has no MATLAB membership function (Triangle, Trapezoid, Gaussian, GaussianProduct, Bell, Sigmoid, SigmoidDifference, SigmoidProduct, PiShape, SShape, ZShape, Constant, Linear)",
                clip(other)
            )))
        }
    };
    Ok((name.to_string(), c))
}

pub(super) fn num(v: f64) -> String {
    crate::io::float_text(v)
}

pub(super) fn term_text(c: &Consequent) -> String {
    let l = |v: &[f64]| v.iter().map(|x| num(*x)).collect::<Vec<_>>().join(" ");
    match c {
        Consequent::Constant(v) => format!("Constant {}", num(*v)),
        Consequent::Linear(p) => format!("Linear {}", l(p)),
        Consequent::Set(m) => {
            let p = m.params();
            match m.kind {
                MfKind::Tri => format!("Triangle {}", l(p)),
                MfKind::Trap => format!("Trapezoid {}", l(p)),
                MfKind::Gauss => format!("Gaussian {}", l(&[p[1], p[0]])),
                MfKind::Gauss2 => format!("GaussianProduct {}", l(&[p[1], p[0], p[3], p[2]])),
                MfKind::GBell => format!("Bell {}", l(&[p[2], p[0], p[1]])),
                MfKind::Sig => format!("Sigmoid {}", l(&[p[1], p[0]])),
                MfKind::DSig => format!("SigmoidDifference {}", l(&[p[1], p[0], p[2], p[3]])),
                MfKind::PSig => format!("SigmoidProduct {}", l(&[p[1], p[0], p[2], p[3]])),
                MfKind::Pi => format!("PiShape {}", l(p)),
                MfKind::S => format!("SShape {}", l(p)),
                MfKind::Z => format!("ZShape {}", l(p)),
            }
        }
    }
}
