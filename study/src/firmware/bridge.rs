//! The bridge to the code generator: the core's system as the generator's plain
//! [`anfis_codegen::SystemSpec`], with the core's f64 evaluator as the reference.

use anfis::fis::{AndMethod, Connective, Consequent, Defuzz, Evaluator, Fis, MfKind, OrMethod};
use anfis_codegen::{ConsequentSpec, Family, InputSpec, MfSpec, RuleSpec, SystemSpec};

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

/// The generator's description of `fis`.
pub fn spec(fis: &Fis) -> SystemSpec {
    SystemSpec {
        name: fis.name.clone(),
        inputs: fis
            .inputs
            .iter()
            .map(|i| InputSpec {
                name: i.name.clone(),
                range: i.range,
                mfs: i
                    .mfs
                    .iter()
                    .map(|m| MfSpec {
                        family: family(m.mf.kind),
                        params: m.mf.params().to_vec(),
                    })
                    .collect(),
            })
            .collect(),
        output_name: fis.output.name.clone(),
        output_range: fis.output.range,
        consequents: fis
            .output
            .mfs
            .iter()
            .map(|m| match &m.consequent {
                Consequent::Linear(p) => ConsequentSpec::Linear(p.clone()),
                Consequent::Constant(c) => ConsequentSpec::Constant(*c),
            })
            .collect(),
        rules: fis
            .rules
            .iter()
            .map(|r| RuleSpec {
                antecedent: r.antecedent.clone(),
                consequent: r.consequent,
                weight: r.weight,
                or: r.connective == Connective::Or,
            })
            .collect(),
        and_min: fis.and_method == AndMethod::Min,
        or_max: fis.or_method == OrMethod::Max,
        wtsum: fis.defuzz == Defuzz::WtSum,
    }
}

/// Generates firmware sources for `fis`, measured against the core's evaluator.
pub fn generate(
    fis: &Fis,
    src: &anfis_codegen::Source,
    opts: &anfis_codegen::Options,
) -> Result<anfis_codegen::Generated, anfis_codegen::CodegenError> {
    let mut ev = Evaluator::new(fis);
    let mut reference = |x: &[f64]| ev.eval(x);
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
