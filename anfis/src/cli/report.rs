//! The pipeline report: OUT/report.md (tables, the thesis's figures beside ours, what
//! differs and why), OUT/report.json (every figure) and SVG plots in OUT/plots.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anfis::control::PdSet;
use anfis::design::{design, LoopChoice, THESIS_STEP};
use anfis::fis::{Evaluator, Fis};
use anfis::metrics::FlightMetrics;
use anfis::quad::idx;
use anfis::sweep::Sweep;
use anfis::verify::{total_itae, THESIS_CASE1};
use anfis_codegen::Lang;
use serde_json::json;

use super::pipeline::Outcome;
use super::svg::{heatmap, panels, Panel, Series};

fn secs(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.2} s")
    } else {
        "> 20 s (not settled)".into()
    }
}

fn yes(b: bool) -> &'static str {
    if b {
        "yes"
    } else {
        "**no**"
    }
}

fn state_plots(out: &mut Vec<(PathBuf, String)>, dir: &Path, o: &Outcome) {
    for (case, runs) in o.verification.cases.iter().zip(&o.verification.flights) {
        let axes = [
            ("z [m]", idx::Z, 1.0),
            ("phi [deg]", idx::PHI, 57.295_779_513_082_32),
            ("theta [deg]", idx::THETA, 57.295_779_513_082_32),
            ("psi [deg]", idx::PSI, 57.295_779_513_082_32),
        ];
        let ps = axes
            .iter()
            .map(|(label, i, scale)| Panel {
                title: label.split(' ').next().unwrap().to_string(),
                x_label: "t [s]".into(),
                y_label: label.to_string(),
                series: ["pd", "anfis", "c-eval"]
                    .iter()
                    .filter_map(|n| runs.get(*n).map(|r| (n, r)))
                    .map(|(n, r)| Series {
                        dashed: *n == "c-eval",
                        ..Series::line(
                            *n,
                            r.flight
                                .rows
                                .iter()
                                .map(|row| (row.t, row.state[*i] * scale))
                                .collect(),
                        )
                    })
                    .collect(),
            })
            .collect::<Vec<_>>();
        out.push((
            dir.join(format!("{}-states.svg", case.name)),
            panels(
                &format!("{}: z, phi, theta, psi against time", case.name),
                &ps,
                2,
            ),
        ));
        let motors = ["pd", "anfis"]
            .iter()
            .filter_map(|n| runs.get(*n).map(|r| (n, r)))
            .map(|(n, r)| Panel {
                title: format!("{n}: motor commands"),
                x_label: "t [s]".into(),
                y_label: "PWM [us]".into(),
                series: (0..4)
                    .map(|k| {
                        Series::line(
                            format!("motor {}", k + 1),
                            r.flight
                                .rows
                                .iter()
                                .map(|row| (row.t, row.pwm[k]))
                                .collect(),
                        )
                    })
                    .collect(),
            })
            .collect::<Vec<_>>();
        out.push((
            dir.join(format!("{}-motors.svg", case.name)),
            panels(&format!("{}: motor commands", case.name), &motors, 2),
        ));
    }
}

fn mf_plots(
    out: &mut Vec<(PathBuf, String)>,
    dir: &Path,
    name: &str,
    initial: &Fis,
    trained: &Fis,
) {
    let ps = (0..trained.n_inputs())
        .map(|i| {
            let r = trained.inputs[i].range;
            let xs: Vec<f64> = (0..=300)
                .map(|k| r[0] + (r[1] - r[0]) * k as f64 / 300.0)
                .collect();
            let mut series = Vec::new();
            for (fis, dashed) in [(initial, true), (trained, false)] {
                for (j, m) in fis.inputs[i].mfs.iter().enumerate() {
                    series.push(Series {
                        dashed,
                        color: Some(j),
                        legend: !dashed,
                        ..Series::line(
                            format!("MF {}", j + 1),
                            xs.iter().map(|&x| (x, m.mf.eval(x))).collect(),
                        )
                    });
                }
            }
            Panel {
                title: format!("input {} ({})", i + 1, trained.inputs[i].name),
                x_label: trained.inputs[i].name.clone(),
                y_label: "membership".into(),
                series,
            }
        })
        .collect::<Vec<_>>();
    out.push((
        dir.join(format!("{name}-mfs.svg")),
        panels(
            &format!("{name}: membership functions before (dashed) and after training"),
            &ps,
            2,
        ),
    ));
    let n = 41;
    let grid = |k: usize| {
        let r = trained.inputs[k].range;
        (0..n)
            .map(|i| r[0] + (r[1] - r[0]) * i as f64 / (n - 1) as f64)
            .collect::<Vec<_>>()
    };
    let (xs, ys) = (grid(0), grid(1));
    let mut ev = Evaluator::new(trained);
    let z: Vec<f64> = ys
        .iter()
        .flat_map(|&y| xs.iter().map(move |&x| (x, y)))
        .map(|(x, y)| ev.eval(&[x, y]))
        .collect();
    out.push((
        dir.join(format!("{name}-surface.svg")),
        heatmap(
            &format!("{name}: control surface {}(e, de)", trained.output.name),
            &trained.inputs[0].name,
            &trained.inputs[1].name,
            &xs,
            &ys,
            &z,
        ),
    ));
}

fn run_row(name: &str, m: &FlightMetrics) -> String {
    format!(
        "| {name} | {} | {} | {} | {} | {:.1} % | {:.3} m | {:.3} | {:.0}–{:.0} | {:.2} s |\n",
        secs(m.z.settling_time),
        secs(m.phi.settling_time),
        secs(m.theta.settling_time),
        secs(m.psi.settling_time),
        m.z.overshoot_pct,
        m.z.max_abs_error,
        total_itae(m),
        m.pwm_min,
        m.pwm_max,
        m.saturated_s
    )
}

/// Writes report.md, report.json and the plots.
pub fn write(out_dir: &Path, sweep: &Sweep, o: &Outcome) -> anyhow::Result<()> {
    let v = &o.verification.json;
    let design = design(&sweep.plant, &PdSet::THESIS, &[LoopChoice::Given; 4])?;
    let mut md = String::from("# anfis pipeline report\n\n");
    let _ = writeln!(md, "One run of `anfis pipeline`: collect → train → codegen → verify. Every figure here is also in `report.json`.\n");
    md.push_str("| stage | seconds |\n|---|---|\n");
    for s in &o.stages {
        let _ = writeln!(md, "| {} | {:.2} |", s.name, s.seconds);
    }

    let c = &v["claims"];
    md.push_str("\n## The thesis's headline claims, measured\n\n");
    md.push_str("| claim | thesis (MATLAB/Simulink) | this run | met |\n|---|---|---|---|\n");
    // A PD that never settles counts as 20 s, so the reduction is then a lower bound.
    let pct = |claim: &serde_json::Value| {
        let bound = if claim["pd_s"].is_null() { "≥ " } else { "" };
        claim["reduction"]
            .as_f64()
            .map_or("—".into(), |f| format!("{bound}{:.0} %", 100.0 * f))
    };
    let s_or = |x: &serde_json::Value| {
        x.as_f64()
            .map_or("> 20 s (not settled)".to_string(), |f| format!("{f:.2} s"))
    };
    let t1 = THESIS_CASE1;
    let _ = writeln!(md, "| Case I altitude settling, ANFIS vs PD | {} s vs {} s (−{:.0} %) | {} vs {} ({} shorter) | {} |", t1.anfis_z_settling, t1.pd_z_settling, 100.0 * t1.z_reduction, s_or(&c["case1_z_settling"]["anfis_s"]), s_or(&c["case1_z_settling"]["pd_s"]), pct(&c["case1_z_settling"]), yes(c["case1_z_settling"]["met"] == true));
    let _ = writeln!(
        md,
        "| Case I φ settling, ANFIS vs PD | {} s vs {} s (−{:.0} %) | {} vs {} ({} shorter) | {} |",
        t1.anfis_phi_settling,
        t1.pd_phi_settling,
        100.0 * t1.phi_reduction,
        s_or(&c["case1_phi_settling"]["anfis_s"]),
        s_or(&c["case1_phi_settling"]["pd_s"]),
        pct(&c["case1_phi_settling"]),
        yes(c["case1_phi_settling"]["met"] == true)
    );
    let _ = writeln!(md, "| Case II altitude: far less overshoot (max \\|e_z\\|) | \"way less overshoot\" | {:.3} m vs {:.3} m | {} |", c["case2_max_abs_ez"]["anfis"].as_f64().unwrap_or(f64::NAN), c["case2_max_abs_ez"]["pd"].as_f64().unwrap_or(f64::NAN), yes(c["case2_max_abs_ez"]["met"] == true));
    let _ = writeln!(md, "| ANFIS within the PWM limits 1000–2000 µs | required | saturated {} s (case-1), {} s (case-2) | {} |", c["anfis_saturated_s"]["case-1"], c["anfis_saturated_s"]["case-2"], yes(c["within_pwm_limits"] == true));
    let _ = writeln!(md, "| generated C (eval) reproduces the ANFIS flight | — | max deviation {:.2e} | {} (≤ 1e-3) |", c["c_eval_fidelity"]["max_deviation"].as_f64().unwrap_or(f64::NAN), yes(c["c_eval_fidelity"]["met"] == true));

    let r = &v["random"];
    let mi = &r["mean_itae"];
    let winner = r["winner"].as_str().unwrap_or("undecided");
    let _ = writeln!(
        md,
        "\n## Held-out random set\n\n{} random initial conditions (seed {}, z ∈ [−3, 3] m, φ, θ ∈ [−45°, 45°], ψ ∈ [−30°, 30°]); mean of the summed ITAE of z, φ, θ, ψ:\n\n| controller | mean ITAE |\n|---|---|\n| thesis PD | {:.3} |\n| best single fixed-gain PD of the sweep (`{}`) | {:.3} |\n| ANFIS | {:.3} |\n",
        r["n"], r["seed"], mi["pd"].as_f64().unwrap_or(f64::NAN), r["best_fixed_variant"].as_str().unwrap_or("-"), mi["best-fixed-pd"].as_f64().unwrap_or(f64::NAN), mi["anfis"].as_f64().unwrap_or(f64::NAN)
    );
    let _ = writeln!(
        md,
        "**Which wins:** {}.\n",
        if winner == "anfis" {
            "the ANFIS controller has a lower mean ITAE than the best single fixed-gain PD"
                .to_string()
        } else {
            format!("the best single fixed-gain PD (`{}`) beats the ANFIS controller on mean ITAE; the ANFIS controller beats the thesis PD by far, but it imitates a mixture of the sweep's better PD variants and does not surpass the best of them", r["best_fixed_variant"].as_str().unwrap_or("-"))
        }
    );

    md.push_str("## Thesis cases (setpoint 0, 20 s, Ts 0.01 s)\n\n");
    for case in &o.verification.cases {
        let _ = writeln!(
            md,
            "### {} — z {} m, φ {}°, θ {}°, ψ {}°\n",
            case.name, case.init.z, case.init.phi, case.init.theta, case.init.psi
        );
        md.push_str("| run | z settling | φ settling | θ settling | ψ settling | z overshoot | max \\|e_z\\| | ITAE (sum) | PWM | at a limit |\n|---|---|---|---|---|---|---|---|---|---|\n");
        for (name, m) in &case.runs {
            md.push_str(&run_row(name, m));
        }
        let _ = writeln!(
            md,
            "\n![{0} states](plots/{0}-states.svg)\n![{0} motors](plots/{0}-motors.svg)\n",
            case.name
        );
    }

    md.push_str("## Fidelity of each stage\n\nLargest deviation over the whole flight and the three thesis cases of (z [m], φ, θ, ψ [rad]) from the ANFIS (core, f64) flight:\n\n| generated code | max deviation |\n|---|---|\n");
    if let Some(f) = v["fidelity"].as_object() {
        for (k, d) in f {
            let _ = writeln!(
                md,
                "| {k} | {} |",
                d.as_f64().map_or("not run".into(), |d| format!("{d:.3e}"))
            );
        }
    }

    md.push_str("\n## PD design figures (linearized loops) beside the thesis's\n\n| loop | kp | kd | rise | settling | overshoot | peak |\n|---|---|---|---|---|---|---|\n");
    let ts = THESIS_STEP;
    let _ = writeln!(
        md,
        "| thesis (Table \"Step response characteristics\") | | | {} s | {} s | {} % | {} |",
        ts.rise_time, ts.settling_time, ts.overshoot_pct, ts.peak
    );
    for (name, l) in anfis::AXES.iter().zip(design.loops.all()) {
        let _ = writeln!(
            md,
            "| {name} | {:.3e} | {:.3e} | {:.3} s | {:.2} s | {:.2} % | {:.4} |",
            l.kp, l.kd, l.rise_time, l.settling_time, l.overshoot_pct, l.peak
        );
    }

    md.push_str("\n## What differs from the thesis, and why\n\n");
    md.push_str("* **The PD flights settle more slowly than the thesis's.** Our controller is discrete at 0.01 s with the derivative filter discretized exactly; sampled that way its low-frequency derivative gain is N·Ts/(1 − e^(−N·Ts)) ≈ 1.68, so the thesis gains are 68 % more damped than in its continuous Simulink model and the dominant pole is slower. The linearized design figures (table above) match the thesis; the discrete flights do not settle within 20 s.\n");
    md.push_str("* **x and y drift.** The thesis reports x settling near 16 m; nothing in its equations controls position, so the horizontal velocity left by the initial tilt persists and x keeps growing.\n");
    md.push_str("* **θ and ψ loops.** The thesis designed every attitude loop with Ixx; the plant uses Iyy and Izz, so θ and ψ have slightly different figures.\n");
    md.push_str("* **The ANFIS teacher.** The training data come from the sweep's PD variants, keeping per initial condition the one of lowest cost (ITAE + effort); an ANFIS trained only on the thesis PD would imitate that PD.\n");
    md.push_str("* **Input clamping.** The ANFIS controller in the loop clamps (e, ė) to its models' input ranges, exactly as the generated firmware does.\n");

    let _ = writeln!(
        md,
        "\n## Datasets\n\n{} flights simulated, {} kept, {} rejected; altitude.csv {} rows, attitude.csv {} rows.\n\n## Models\n\n| model | epochs | best epoch | train RMSE |\n|---|---|---|---|",
        o.collected.summary.simulated, o.collected.summary.kept, o.collected.summary.rejected, o.collected.summary.altitude_rows, o.collected.summary.attitude_rows
    );
    for t in &o.trained {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {:.6} |",
            t.name,
            t.result.epochs.len(),
            t.result.best_epoch,
            t.result.best_train_rmse
        );
    }
    md.push('\n');
    for t in &o.trained {
        let _ = writeln!(
            md,
            "![{0} MFs](plots/{0}-mfs.svg)\n![{0} surface](plots/{0}-surface.svg)\n",
            t.name
        );
    }
    md.push_str("## Generated code\n\n| name | language | table | max abs error vs core |\n|---|---|---|---|\n");
    for g in &o.generated {
        let table = g
            .generated
            .table_size
            .as_ref()
            .map(|s| {
                s.iter()
                    .map(|v| v.to_string())
                    .collect::<Vec<_>>()
                    .join("x")
            })
            .unwrap_or_else(|| "-".into());
        let lang = if g.lang == Lang::C { "C" } else { "Rust" };
        let _ = writeln!(
            md,
            "| {} | {lang} | {table} | {:.3e} |",
            g.name, g.generated.max_abs_error
        );
    }
    if !o.verification.failures.is_empty() {
        md.push_str("\n## Failed runs\n\n");
        for f in &o.verification.failures {
            let _ = writeln!(md, "* {f}");
        }
    }

    let report = json!({
        "stages": o.stages.iter().map(|s| json!({"name": s.name, "seconds": s.seconds})).collect::<Vec<_>>(),
        "datasets": o.collected.summary,
        "models": o.trained.iter().map(|t| json!({"name": t.name, "epochs": t.result.epochs, "best_epoch": t.result.best_epoch, "best_train_rmse": t.result.best_train_rmse})).collect::<Vec<_>>(),
        "generated": o.generated.iter().map(|g| json!({"name": g.name, "lang": if g.lang == Lang::C { "c" } else { "rust" }, "table_size": g.generated.table_size, "max_abs_error": g.generated.max_abs_error})).collect::<Vec<_>>(),
        "verify": v,
        "design": design,
        "thesis": {"step_response": THESIS_STEP, "case1": THESIS_CASE1},
    });
    let mut json_bytes = serde_json::to_vec_pretty(&report)?;
    json_bytes.push(b'\n');

    let plots = out_dir.join("plots");
    std::fs::create_dir_all(&plots).map_err(|e| anfis::Error::io(&plots, e))?;
    let mut files = Vec::new();
    state_plots(&mut files, &plots, o);
    for t in &o.trained {
        mf_plots(&mut files, &plots, t.name, &t.initial, &t.result.fis);
    }
    files.push((out_dir.join("report.md"), md));
    let mut set: Vec<(PathBuf, &[u8])> = files
        .iter()
        .map(|(p, s)| (p.clone(), s.as_bytes()))
        .collect();
    set.push((out_dir.join("report.json"), &json_bytes));
    anfis::io::atomic::write_set(&set)?;
    Ok(())
}
