//! MATLAB's names for a system's type, methods and membership functions, shared by every
//! file format (model JSON, `.fis`, FCL, FLL): one owner of each spelling.

use crate::error::clip;
use crate::fis::{
    AggMethod, AndMethod, Consequent, Defuzz, FisType, ImpMethod, Mf, MfKind, OrMethod,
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

/// MATLAB's defaults for a type (`sugfis`/`mamfis`): Sugeno prod, probor, prod, sum,
/// wtaver; Mamdani min, max, min, max, centroid.
pub fn defaults(kind: FisType) -> [&'static str; 5] {
    match kind {
        FisType::Sugeno => ["prod", "probor", "prod", "sum", "wtaver"],
        FisType::Mamdani => ["min", "max", "min", "max", "centroid"],
    }
}

/// Parses a type and its methods (MATLAB's key names in errors: `Type`, `AndMethod`, …).
pub fn parse_methods(
    kind: &str,
    and: &str,
    or: &str,
    imp: &str,
    agg: &str,
    defuzz: &str,
) -> std::result::Result<Methods, (String, String)> {
    let err = |key: &str, v: &str, allowed: &str| {
        Err((
            key.to_string(),
            format!("`{}` is not supported ({allowed})", clip(v)),
        ))
    };
    let kind = match kind {
        "sugeno" => FisType::Sugeno,
        "mamdani" => FisType::Mamdani,
        o => return err("Type", o, "sugeno or mamdani"),
    };
    let and = match and {
        "prod" => AndMethod::Prod,
        "min" => AndMethod::Min,
        o => return err("AndMethod", o, "prod or min"),
    };
    let or = match or {
        "probor" => OrMethod::ProbOr,
        "max" => OrMethod::Max,
        o => return err("OrMethod", o, "probor or max"),
    };
    let imp = match imp {
        "min" => ImpMethod::Min,
        "prod" => ImpMethod::Prod,
        o => return err("ImpMethod", o, "min or prod"),
    };
    let agg = match agg {
        "max" => AggMethod::Max,
        "sum" => AggMethod::Sum,
        "probor" => AggMethod::ProbOr,
        o => return err("AggMethod", o, "max, sum or probor"),
    };
    let defuzz = match (kind, defuzz) {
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
    Ok(Methods {
        kind,
        and,
        or,
        imp,
        agg,
        defuzz,
    })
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
