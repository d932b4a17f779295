//! The bridge to the code generator: the core's system as the generator's plain
//! [`anfis_codegen::SystemSpec`], with the core's f64 evaluator as the reference.

use anfis::fis::{
    AggMethod, AndMethod, Connective, Consequent, Defuzz, Evaluator, Fis, FisType, ImpMethod, Mf,
    MfKind, OrMethod,
};
use anfis_codegen::{
    Aggregation, ConsequentSpec, Defuzzification, Family, Inference, InputSpec, MfSpec, OutputSpec,
    RuleSpec, SystemSpec,
};

/// The generator's family of a core MF family: the same code (both are `#[repr(u8)]`
/// with the values the firmware tables hold).
pub fn family(k: MfKind) -> Family {
    match k {
        MfKind::GBell => Family::GBell,
        MfKind::Gauss => Family::Gauss,
        MfKind::Gauss2 => Family::Gauss2,
        MfKind::Tri => Family::Tri,
        MfKind::Trap => Family::Trap,
        MfKind::Sig => Family::Sig,
        MfKind::DSig => Family::DSig,
        MfKind::PSig => Family::PSig,
        MfKind::Pi => Family::Pi,
        MfKind::S => Family::S,
        MfKind::Z => Family::Z,
    }
}

fn mf_spec(m: &Mf) -> MfSpec {
    MfSpec {
        family: family(m.kind),
        params: m.params().to_vec(),
    }
}

/// The generator's description of `fis`. A Mamdani output set carries its membership at
/// the output's sample points, as the core evaluates it (the generator has no f64
/// membership functions).
pub fn spec(fis: &Fis) -> SystemSpec {
    let inference = match fis.kind {
        FisType::Sugeno => Inference::Sugeno {
            wtsum: fis.defuzz == Defuzz::WtSum,
        },
        FisType::Mamdani => Inference::Mamdani {
            imp_prod: fis.imp_method == ImpMethod::Prod,
            agg: match fis.agg_method {
                AggMethod::Max => Aggregation::Max,
                AggMethod::Sum => Aggregation::Sum,
                AggMethod::ProbOr => Aggregation::ProbOr,
            },
            defuzz: match fis.defuzz {
                Defuzz::Bisector => Defuzzification::Bisector,
                Defuzz::Mom => Defuzzification::Mom,
                Defuzz::Som => Defuzzification::Som,
                Defuzz::Lom => Defuzzification::Lom,
                _ => Defuzzification::Centroid,
            },
            points: fis.num_sample_points,
        },
    };
    SystemSpec {
        name: fis.name.clone(),
        inputs: fis
            .inputs
            .iter()
            .map(|i| InputSpec {
                name: i.name.clone(),
                range: i.range,
                mfs: i.mfs.iter().map(|m| mf_spec(&m.mf)).collect(),
            })
            .collect(),
        outputs: fis
            .outputs
            .iter()
            .enumerate()
            .map(|(o, out)| {
                let ys = fis.sample_points(o);
                OutputSpec {
                    name: out.name.clone(),
                    range: out.range,
                    terms: out
                        .mfs
                        .iter()
                        .map(|m| match &m.consequent {
                            Consequent::Linear(p) => ConsequentSpec::Linear(p.clone()),
                            Consequent::Constant(c) => ConsequentSpec::Constant(*c),
                            Consequent::Set(mf) => ConsequentSpec::Set {
                                mf: mf_spec(mf),
                                samples: ys.iter().map(|&y| mf.eval(y)).collect(),
                            },
                        })
                        .collect(),
                }
            })
            .collect(),
        rules: fis
            .rules
            .iter()
            .map(|r| RuleSpec {
                antecedent: r.antecedent.clone(),
                consequents: r.consequents.clone(),
                weight: r.weight,
                or: r.connective == Connective::Or,
            })
            .collect(),
        and_min: fis.and_method == AndMethod::Min,
        or_max: fis.or_method == OrMethod::Max,
        inference,
    }
}

/// Generates firmware sources for `fis`, measured against the core's evaluator.
pub fn generate(
    fis: &Fis,
    src: &anfis_codegen::Source,
    opts: &anfis_codegen::Options,
) -> Result<anfis_codegen::Generated, anfis_codegen::CodegenError> {
    let mut ev = Evaluator::new(fis);
    let mut reference = |x: &[f64], y: &mut [f64]| ev.eval_all(x, y);
    anfis_codegen::generate(&spec(fis), &mut reference, src, opts)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn family_codes_agree() {
        for k in MfKind::ALL {
            assert_eq!(family(k).code(), k as u8, "{k:?}");
        }
    }
}
