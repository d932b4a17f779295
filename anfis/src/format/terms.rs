//! MATLAB's names for a system's type, methods and membership functions, shared by every
//! file format (model JSON, `.fis`, FCL, FLL): one owner of each spelling.

use crate::error::clip;
use crate::fis::{
    AggMethod, AndMethod, Consequent, Defuzz, FisType, ImpMethod, Input, Mf, MfKind, OrMethod,
    Output,
};

/// The type and methods of a system, checked against each other.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Methods {
    /// Sugeno or Mamdani.
    pub kind: FisType,
    /// AND.
    pub and: AndMethod,
    /// OR.
    pub or: OrMethod,
    /// Implication.
    pub imp: ImpMethod,
    /// Aggregation.
    pub agg: AggMethod,
    /// Defuzzification.
    pub defuzz: Defuzz,
}

/// MATLAB's name of a system type.
pub fn type_name(k: FisType) -> &'static str {
    match k {
        FisType::Sugeno => "sugeno",
        FisType::Mamdani => "mamdani",
    }
}

/// MATLAB's name of an AND method.
pub fn and_name(m: AndMethod) -> &'static str {
    match m {
        AndMethod::Prod => "prod",
        AndMethod::Min => "min",
    }
}

/// MATLAB's name of an OR method.
pub fn or_name(m: OrMethod) -> &'static str {
    match m {
        OrMethod::ProbOr => "probor",
        OrMethod::Max => "max",
    }
}

/// MATLAB's name of an implication method.
pub fn imp_name(m: ImpMethod) -> &'static str {
    match m {
        ImpMethod::Min => "min",
        ImpMethod::Prod => "prod",
    }
}

/// MATLAB's name of an aggregation method.
pub fn agg_name(m: AggMethod) -> &'static str {
    match m {
        AggMethod::Max => "max",
        AggMethod::Sum => "sum",
        AggMethod::ProbOr => "probor",
    }
}

/// MATLAB's name of a defuzzification method.
pub fn defuzz_name(m: Defuzz) -> &'static str {
    match m {
        Defuzz::WtAver => "wtaver",
        Defuzz::WtSum => "wtsum",
        Defuzz::Centroid => "centroid",
        Defuzz::Bisector => "bisector",
        Defuzz::Mom => "mom",
        Defuzz::Som => "som",
        Defuzz::Lom => "lom",
    }
}

/// A system type from MATLAB's name (`sugeno`, `mamdani`).
pub fn fis_type(s: &str) -> Option<FisType> {
    match s {
        "sugeno" => Some(FisType::Sugeno),
        "mamdani" => Some(FisType::Mamdani),
        _ => None,
    }
}

/// MATLAB's defaults for a type (`sugfis`/`mamfis`): Sugeno prod, probor, prod, sum,
/// wtaver; Mamdani min, max, min, max, centroid.
pub fn defaults(kind: FisType) -> Methods {
    match kind {
        FisType::Sugeno => Methods {
            kind,
            and: AndMethod::Prod,
            or: OrMethod::ProbOr,
            imp: ImpMethod::Prod,
            agg: AggMethod::Sum,
            defuzz: Defuzz::WtAver,
        },
        FisType::Mamdani => Methods {
            kind,
            and: AndMethod::Min,
            or: OrMethod::Max,
            imp: ImpMethod::Min,
            agg: AggMethod::Max,
            defuzz: Defuzz::Centroid,
        },
    }
}

/// Parses the methods of a system of type `kind` from their MATLAB names, in the order
/// AndMethod, OrMethod, ImpMethod, AggMethod, DefuzzMethod; `None` is the type's default.
/// Errors carry MATLAB's key name (`AndMethod`, …).
pub fn parse_methods(
    kind: FisType,
    [and, or, imp, agg, defuzz]: [Option<&str>; 5],
) -> std::result::Result<Methods, (String, String)> {
    let err = |key: &str, v: &str, allowed: &str| {
        Err((
            key.to_string(),
            format!("`{}` is not supported ({allowed})", clip(v)),
        ))
    };
    let mut m = defaults(kind);
    if let Some(v) = and {
        m.and = match v {
            "prod" => AndMethod::Prod,
            "min" => AndMethod::Min,
            o => return err("AndMethod", o, "prod or min"),
        };
    }
    if let Some(v) = or {
        m.or = match v {
            "probor" => OrMethod::ProbOr,
            "max" => OrMethod::Max,
            o => return err("OrMethod", o, "probor or max"),
        };
    }
    if let Some(v) = imp {
        m.imp = match v {
            "min" => ImpMethod::Min,
            "prod" => ImpMethod::Prod,
            o => return err("ImpMethod", o, "min or prod"),
        };
    }
    if let Some(v) = agg {
        m.agg = match v {
            "max" => AggMethod::Max,
            "sum" => AggMethod::Sum,
            "probor" => AggMethod::ProbOr,
            o => return err("AggMethod", o, "max, sum or probor"),
        };
    }
    if let Some(v) = defuzz {
        m.defuzz = match (kind, v) {
            (FisType::Sugeno, "wtaver") => Defuzz::WtAver,
            (FisType::Sugeno, "wtsum") => Defuzz::WtSum,
            (FisType::Mamdani, "centroid") => Defuzz::Centroid,
            (FisType::Mamdani, "bisector") => Defuzz::Bisector,
            (FisType::Mamdani, "mom") => Defuzz::Mom,
            (FisType::Mamdani, "som") => Defuzz::Som,
            (FisType::Mamdani, "lom") => Defuzz::Lom,
            (FisType::Sugeno, o) => {
                return err(
                    "DefuzzMethod",
                    o,
                    "a Sugeno system is defuzzified by wtaver or wtsum",
                )
            }
            (FisType::Mamdani, o) => {
                return err(
                    "DefuzzMethod",
                    o,
                    "a Mamdani system is defuzzified by centroid, bisector, mom, som or lom",
                )
            }
        };
    }
    Ok(m)
}

/// Builds a membership function, checking the family and the parameter count.
pub fn make_mf(kind: &str, params: &[f64]) -> std::result::Result<Mf, String> {
    let k = MfKind::parse(kind)
        .filter(|k| k.name() == kind)
        .ok_or_else(|| format!("unknown membership function type `{}`", clip(kind)))?;
    if params.len() != k.n_params() {
        return Err(format!(
            "{} takes {} parameters, got {}",
            k.name(),
            k.n_params(),
            params.len()
        ));
    }
    Ok(Mf::new(k, params))
}

/// Builds an output MF of a system of type `fis_type` from a MATLAB type name: a
/// Sugeno consequent (`linear`, `constant`) or a Mamdani set (`trimf`, …).
pub fn make_consequent(
    fis_type: FisType,
    kind: &str,
    params: &[f64],
    n_inputs: usize,
) -> std::result::Result<Consequent, String> {
    if fis_type == FisType::Mamdani {
        if matches!(kind, "linear" | "constant") {
            return Err(format!(
                "output MF type `{kind}` is a Sugeno consequent; a Mamdani output MF is a membership function (trimf, gaussmf, …)"
            ));
        }
        return make_mf(kind, params).map(Consequent::Set);
    }
    match kind {
        "linear" if params.len() == n_inputs + 1 => Ok(Consequent::Linear(params.to_vec())),
        "linear" => Err(format!(
            "linear takes {} parameters (one per input and a constant), got {}",
            n_inputs + 1,
            params.len()
        )),
        "constant" if params.len() == 1 => Ok(Consequent::Constant(params[0])),
        "constant" => Err(format!("constant takes 1 parameter, got {}", params.len())),
        other => Err(format!(
            "output MF type `{}` is not a Sugeno consequent (linear or constant)",
            clip(other)
        )),
    }
}

/// Refuses, naming its line, a term whose name an earlier term of the same variable
/// `var` has: the text formats' rules name terms, and a repeated name would bind to
/// whichever came first.
pub fn unique_terms<'a>(
    path: &std::path::Path,
    var: &str,
    terms: impl IntoIterator<Item = (usize, &'a str)>,
) -> crate::error::Result<()> {
    let mut seen: Vec<&str> = Vec::new();
    for (line, name) in terms {
        if let Some(k) = seen.iter().position(|n| *n == name) {
            return Err(crate::error::Error::file(
                path,
                Some(line),
                format!(
                    "term `{}` is also the name of term {} of `{}`: names must be unique (a rule naming it would bind to either)",
                    crate::error::clip(name),
                    k + 1,
                    crate::error::clip(var)
                ),
            ));
        }
        seen.push(name);
    }
    Ok(())
}

/// One side of a system's rules for the text formats: each variable's name and its MFs'
/// names, in order, to turn clauses `variable is [not] term` into MATLAB's signed 1-based
/// MF indices and back.
pub struct Vars<'a> {
    what: &'static str,
    vars: Vec<(&'a str, Vec<&'a str>)>,
}

impl<'a> Vars<'a> {
    /// The inputs.
    pub fn inputs(inputs: &'a [Input]) -> Vars<'a> {
        Vars {
            what: "input",
            vars: inputs
                .iter()
                .map(|i| {
                    (
                        i.name.as_str(),
                        i.mfs.iter().map(|m| m.name.as_str()).collect(),
                    )
                })
                .collect(),
        }
    }

    /// The outputs.
    pub fn outputs(outputs: &'a [Output]) -> Vars<'a> {
        Vars {
            what: "output",
            vars: outputs
                .iter()
                .map(|o| {
                    (
                        o.name.as_str(),
                        o.mfs.iter().map(|m| m.name.as_str()).collect(),
                    )
                })
                .collect(),
        }
    }

    /// Clauses (variable, term, NOT) as one index per variable, 0 where a variable is not
    /// named; an unknown name or a variable named twice is an error naming it.
    pub fn indices<'b>(
        &self,
        clauses: impl IntoIterator<Item = (&'b str, &'b str, bool)>,
    ) -> std::result::Result<Vec<i32>, String> {
        let mut idx = vec![0i32; self.vars.len()];
        for (v, t, not) in clauses {
            let i = self
                .vars
                .iter()
                .position(|(n, _)| *n == v)
                .ok_or_else(|| format!("no variable `{}`", clip(v)))?;
            let k = self.vars[i]
                .1
                .iter()
                .position(|n| *n == t)
                .ok_or_else(|| format!("`{}` has no term `{}`", clip(v), clip(t)))?
                as i32
                + 1;
            if idx[i] != 0 {
                return Err(format!("{} `{}` appears twice", self.what, clip(v)));
            }
            idx[i] = if not { -k } else { k };
        }
        Ok(idx)
    }

    /// The clauses (variable, term, NOT) of an index list, the variables it names.
    pub fn clauses(&self, idx: &[i32]) -> Vec<(&'a str, &'a str, bool)> {
        self.vars
            .iter()
            .zip(idx)
            .filter(|(_, k)| **k != 0)
            .map(|((v, terms), &k)| (*v, terms[k.unsigned_abs() as usize - 1], k < 0))
            .collect()
    }
}
