//! `anfis verify`.

use std::collections::BTreeMap;
use std::path::Path;

use anfis::control::{ErrorSignals, PdController, PdSet};
use anfis::metrics::FlightMetrics;
use anfis::quad::{Plant, SimConfig};
use anfis::sweep::SweepConfig;
use anfis::verify::{
    deviation, fly, load_models, random_cases, thesis_cases, total_itae, AnfisController,
    AxisSteps, CaseReport, FilterSettings, Run, StepController, THESIS_CASE1,
};
use anfis::Error;
use serde_json::json;

use super::args::VerifyArgs;
use super::native;

/// Everything `verify` measured; serialized as the `--json` object.
pub struct Verification {
    pub json: serde_json::Value,
    pub cases: Vec<CaseReport>,
    /// Per case, controller → run (for plots).
    pub flights: Vec<BTreeMap<String, Run>>,
    pub failures: Vec<String>,
}

/// The generated controllers that could be built, by run name.
struct Native {
    c: Option<libloading::Library>,
    rs: Option<libloading::Library>,
}

fn build_native(gen: &Path, scratch: &Path, failures: &mut Vec<String>, quiet: bool) -> Native {
    let mut c = None;
    let mut rs = None;
    match native::build_c(gen, scratch).and_then(|p| native::load(&p)) {
        Ok(l) => c = Some(l),
        Err(e) => failures.push(format!("c-eval, c-lut: {e:#}")),
    }
    if !quiet {
        eprintln!("verify: building the generated Rust (cargo, release)…");
    }
    match native::build_rust(gen, scratch).and_then(|p| native::load(&p)) {
        Ok(l) => rs = Some(l),
        Err(e) => failures.push(format!("rust-eval, rust-lut: {e:#}")),
    }
    Native { c, rs }
}

fn signals(f: &FilterSettings) -> ErrorSignals {
    ErrorSignals::new([f.n; 4], f.sample_time, f.init, [0.0; 4])
}

/// Flies everything; failures (a diverged flight, code that does not build) are recorded
/// and returned, never hidden.
pub fn verify(
    models: &Path,
    generated: &Path,
    sweep_path: &Path,
    random: usize,
    build_dir: &Path,
    quiet: bool,
) -> anyhow::Result<Verification> {
    let (alt, att, f) = load_models(models)?;
    let sweep = SweepConfig::load(sweep_path)?;
    let plant: &Plant = &sweep.plant;
    let cfg = SimConfig {
        sample_time: f.sample_time,
        duration: 20.0,
        ..SimConfig::default()
    };
    let mut failures = Vec::new();
    let native = build_native(generated, build_dir, &mut failures, quiet);
    let mut generated_sets: Vec<(&str, Box<dyn AxisSteps>)> = Vec::new();
    if let Some(l) = &native.c {
        generated_sets.push((
            "c-eval",
            Box::new(native::CPair::new(l, "altitude_eval", "attitude_eval")?),
        ));
        generated_sets.push((
            "c-lut",
            Box::new(native::CPair::new(l, "altitude_lut", "attitude_lut")?),
        ));
    }
    if let Some(l) = &native.rs {
        generated_sets.push((
            "rust-eval",
            Box::new(native::RsPair::new(l, "altitude_eval", "attitude_eval")?),
        ));
        generated_sets.push((
            "rust-lut",
            Box::new(native::RsPair::new(l, "altitude_lut", "attitude_lut")?),
        ));
    }

    let pd = |gains: &PdSet| PdController::new(plant, gains, cfg.sample_time, f.init, [0.0; 4]);
    let mut cases = Vec::new();
    let mut flights = Vec::new();
    for case in thesis_cases() {
        let mut runs: BTreeMap<String, Run> = BTreeMap::new();
        let mut diverged = BTreeMap::new();
        let mut record = |name: &str, r: anfis::Result<Run>, failures: &mut Vec<String>| match r {
            Ok(run) => {
                if let Some((t, why)) = &run.flight.diverged {
                    failures.push(format!(
                        "{} / {name}: flight diverged at t = {t:.2} s ({why})",
                        case.name
                    ));
                    diverged.insert(name.to_string(), why.clone());
                }
                runs.insert(name.to_string(), run);
            }
            Err(e) => failures.push(format!("{} / {name}: {e}", case.name)),
        };
        record(
            "pd",
            fly(plant, &cfg, &case, &mut pd(&PdSet::THESIS)),
            &mut failures,
        );
        let mut a = AnfisController::new(&alt.fis, &att.fis, f, 0.0, [0.0; 4])?;
        record("anfis", fly(plant, &cfg, &case, &mut a), &mut failures);
        for (name, steps) in generated_sets.iter_mut() {
            let mut c = StepController::new(steps.as_mut(), signals(&f));
            record(name, fly(plant, &cfg, &case, &mut c), &mut failures);
        }
        cases.push(CaseReport {
            name: case.name.clone(),
            init: case.init,
            runs: runs.iter().map(|(k, r)| (k.clone(), r.metrics)).collect(),
            diverged,
        });
        flights.push(runs);
    }

    // Fidelity: generated code against the ANFIS run, worst over the thesis cases.
    let mut fidelity = serde_json::Map::new();
    for name in ["c-eval", "c-lut", "rust-eval", "rust-lut"] {
        let d = flights
            .iter()
            .filter_map(|runs| {
                Some(deviation(
                    &runs.get(name)?.flight,
                    &runs.get("anfis")?.flight,
                ))
            })
            .fold(None, |m: Option<f64>, d| Some(m.map_or(d, |m| m.max(d))));
        fidelity.insert(name.into(), d.map_or(serde_json::Value::Null, |d| json!(d)));
    }
    // The ANFIS run against its teacher, when the teacher is a single PD.
    if sweep.variants.len() == 1 {
        let g = sweep.variants[0].gains;
        let d = thesis_cases()
            .iter()
            .zip(&flights)
            .filter_map(|(case, runs)| {
                Some(deviation(
                    &fly(plant, &cfg, case, &mut pd(&g)).ok()?.flight,
                    &runs.get("anfis")?.flight,
                ))
            })
            .fold(0.0, f64::max);
        fidelity.insert("anfis-vs-teacher".into(), json!(d));
    }

    // Random set: thesis PD, ANFIS and every fixed-gain variant of the sweep.
    let set = random_cases(random, sweep.raw.seed);
    let mut itae: BTreeMap<String, Vec<f64>> = BTreeMap::new();
    for case in &set {
        let mut push = |name: &str, r: anfis::Result<Run>, failures: &mut Vec<String>| match r {
            Ok(run) if run.flight.diverged.is_none() => itae
                .entry(name.into())
                .or_default()
                .push(total_itae(&run.metrics)),
            Ok(run) => failures.push(format!(
                "{} / {name}: flight diverged ({})",
                case.name,
                run.flight.diverged.unwrap().1
            )),
            Err(e) => failures.push(format!("{} / {name}: {e}", case.name)),
        };
        push(
            "pd",
            fly(plant, &cfg, case, &mut pd(&PdSet::THESIS)),
            &mut failures,
        );
        let mut a = AnfisController::new(&alt.fis, &att.fis, f, 0.0, [0.0; 4])?;
        push("anfis", fly(plant, &cfg, case, &mut a), &mut failures);
        for v in &sweep.variants {
            push(
                &format!("variant:{}", v.name),
                fly(plant, &cfg, case, &mut pd(&v.gains)),
                &mut failures,
            );
        }
    }
    let mean = |v: &Vec<f64>| v.iter().sum::<f64>() / v.len().max(1) as f64;
    let complete: Vec<(&String, f64)> = itae
        .iter()
        .filter(|(k, v)| k.starts_with("variant:") && v.len() == set.len())
        .map(|(k, v)| (k, mean(v)))
        .collect();
    let best = complete.iter().min_by(|a, b| a.1.total_cmp(&b.1));
    let mut mean_itae = serde_json::Map::new();
    mean_itae.insert(
        "pd".into(),
        itae.get("pd")
            .map_or(serde_json::Value::Null, |v| json!(mean(v))),
    );
    mean_itae.insert(
        "anfis".into(),
        itae.get("anfis")
            .map_or(serde_json::Value::Null, |v| json!(mean(v))),
    );
    mean_itae.insert(
        "best-fixed-pd".into(),
        best.map_or(serde_json::Value::Null, |b| json!(b.1)),
    );
    let winner = match (itae.get("anfis").map(mean), best.map(|b| b.1)) {
        (Some(a), Some(b)) if a < b => "anfis",
        (Some(_), Some(_)) => "best-fixed-pd",
        _ => "undecided",
    };

    let claims = thesis_claims(&cases, &fidelity);
    let json = json!({
        "cases": cases,
        "fidelity": fidelity,
        "random": {
            "n": set.len(),
            "seed": sweep.raw.seed ^ anfis::verify::cases::RANDOM_SEED_SALT,
            "ranges_deg": {"z_m": [-3.0, 3.0], "phi": [-45.0, 45.0], "theta": [-45.0, 45.0], "psi": [-30.0, 30.0]},
            "mean_itae": mean_itae,
            "best_fixed_variant": best.map(|b| b.0.trim_start_matches("variant:").to_string()),
            "variants_mean_itae": complete.iter().map(|(k, v)| (k.trim_start_matches("variant:").to_string(), json!(v))).collect::<serde_json::Map<_, _>>(),
            "winner": winner,
        },
        "claims": claims,
        "failures": failures,
    });
    Ok(Verification {
        json,
        cases,
        flights,
        failures,
    })
}

/// Settling time for comparisons: a flight that never settles counts as the full 20 s.
fn settle(m: &FlightMetrics, axis: usize) -> f64 {
    let s = m.axes()[axis].settling_time;
    if s.is_finite() {
        s
    } else {
        20.0
    }
}

/// The thesis's headline claims, measured (chapter "Closed-loop response"): in Case I the
/// fuzzy controller settles z 43 % and φ 58 % faster than the PD (8 s vs 14 s, 5 s vs 12 s);
/// in Case II it has far less altitude overshoot (here: smaller max |e_z|); all within the
/// PWM limits; the generated C (eval) reproduces the ANFIS flight within 1e-3.
fn thesis_claims(
    cases: &[CaseReport],
    fidelity: &serde_json::Map<String, serde_json::Value>,
) -> serde_json::Value {
    let get = |case: &str, run: &str| {
        cases
            .iter()
            .find(|c| c.name == case)
            .and_then(|c| c.runs.get(run))
            .copied()
    };
    let (Some(pd1), Some(an1), Some(pd2), Some(an2)) = (
        get("case-1", "pd"),
        get("case-1", "anfis"),
        get("case-2", "pd"),
        get("case-2", "anfis"),
    ) else {
        return serde_json::Value::Null;
    };
    let t = THESIS_CASE1;
    let z_red = 1.0 - settle(&an1, 0) / settle(&pd1, 0);
    let phi_red = 1.0 - settle(&an1, 1) / settle(&pd1, 1);
    let c_fid = fidelity.get("c-eval").and_then(|v| v.as_f64());
    let within = |m: &FlightMetrics| m.pwm_min >= 1000.0 && m.pwm_max <= 2000.0;
    json!({
        "case1_z_settling": {"pd_s": pd1.z.settling_time, "anfis_s": an1.z.settling_time, "reduction": z_red, "thesis_reduction": t.z_reduction, "met": z_red >= t.z_reduction},
        "case1_phi_settling": {"pd_s": pd1.phi.settling_time, "anfis_s": an1.phi.settling_time, "reduction": phi_red, "thesis_reduction": t.phi_reduction, "met": phi_red >= t.phi_reduction},
        "case2_max_abs_ez": {"pd": pd2.z.max_abs_error, "anfis": an2.z.max_abs_error, "met": an2.z.max_abs_error < pd2.z.max_abs_error},
        "within_pwm_limits": within(&an1) && within(&an2),
        "anfis_saturated_s": {"case-1": an1.saturated_s, "case-2": an2.saturated_s},
        "c_eval_fidelity": {"max_deviation": c_fid, "bound": 1e-3, "met": c_fid.is_some_and(|d| d <= 1e-3)},
    })
}

pub fn run(a: VerifyArgs) -> anyhow::Result<()> {
    let scratch = a.build_dir.clone().unwrap_or_else(|| {
        std::env::temp_dir().join(format!("anfis-verify-{}", std::process::id()))
    });
    let v = verify(
        &a.models,
        &a.generated,
        &a.sweep,
        a.random,
        &scratch,
        a.quiet || a.json,
    )?;
    if a.build_dir.is_none() {
        let _ = std::fs::remove_dir_all(&scratch);
    }
    if a.json {
        println!("{}", serde_json::to_string_pretty(&v.json)?);
    } else {
        print!("{}", human(&v));
    }
    if !v.failures.is_empty() {
        return Err(Error::Numeric(format!(
            "{} run(s) failed: {}",
            v.failures.len(),
            v.failures.join("; ")
        ))
        .into());
    }
    Ok(())
}

/// The per-case table in text.
pub fn human(v: &Verification) -> String {
    let mut s = String::new();
    for c in &v.cases {
        s.push_str(&format!(
            "{} (z {} m, phi {}°, theta {}°, psi {}°)\n",
            c.name, c.init.z, c.init.phi, c.init.theta, c.init.psi
        ));
        s.push_str(
            "  run        z settle  phi settle  theta settle  max|ez|   ITAE(sum)  PWM range\n",
        );
        for (name, m) in &c.runs {
            let f = |x: f64| {
                if x.is_finite() {
                    format!("{x:.2} s")
                } else {
                    "> 20 s".into()
                }
            };
            s.push_str(&format!(
                "  {name:<10} {:>8}  {:>10}  {:>12}  {:>7.3}  {:>9.3}  {:.0}–{:.0}\n",
                f(m.z.settling_time),
                f(m.phi.settling_time),
                f(m.theta.settling_time),
                m.z.max_abs_error,
                total_itae(m),
                m.pwm_min,
                m.pwm_max
            ));
        }
    }
    s.push_str(&format!(
        "fidelity (max deviation from the ANFIS flight): {}\n",
        v.json["fidelity"]
    ));
    s.push_str(&format!("random set: {}\n", v.json["random"]));
    s.push_str(&format!("claims: {}\n", v.json["claims"]));
    s
}
