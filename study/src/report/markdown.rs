//! `report.md`: the thesis's tables beside ours, what differs and why.

use std::fmt::Write as _;

use anfis_flight::design::THESIS_STEP;
use anfis_flight::metrics::FlightMetrics;

use crate::cases::THESIS_CASE1;
use crate::flight::total_itae;
use crate::pipeline::Outcome;
use anfis_firmware::Lang;

use super::fmt::{num, opt_secs, secs, short, yes};

fn figure(f: &crate::thesis::Figure, unit: &str) -> String {
    match f {
        crate::thesis::Figure::Number(v) if v.is_finite() => {
            format!("{} {unit}", short(*v)).trim_end().to_string()
        }
        crate::thesis::Figure::Number(_) => "not settled / none".into(),
        crate::thesis::Figure::Text(t) => t.replace('|', "\\|"),
    }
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

/// The stage-time table (kept apart: it is the only part of the report that changes
/// from run to run).
pub fn timings(o: &Outcome) -> String {
    let mut md = String::from("| stage | seconds |\n|---|---|\n");
    for s in &o.stages {
        let _ = writeln!(md, "| {} | {:.2} |", s.name, s.seconds);
    }
    md
}

/// The report; with `with_timings` false the stage-time table is left out (what the
/// golden test compares).
pub fn render(o: &Outcome, with_timings: bool) -> String {
    let v = &o.verification;
    let mut md = String::from("# anfis pipeline report\n\n");
    md.push_str("One run of `anfis pipeline`: collect → train → tune → codegen → verify. Every figure here is also in `report.json`. The verdict first, then the controllers compared, then the thesis claim by claim; stage timings last.\n");
    md.push_str(&verdict(&crate::verdict::Verdict::of(v)));
    md.push_str(&headline(v));
    md.push_str(&super::compared::render(o));

    let c = &v.claims;
    md.push_str("\n## The thesis's headline claims, measured\n\n");
    md.push_str("| claim | thesis (MATLAB/Simulink) | this run | met |\n|---|---|---|---|\n");
    let t1 = THESIS_CASE1;
    for (label, claim, thesis_an, thesis_pd, red) in [
        (
            "Case I altitude settling, ANFIS vs PD",
            &c.case1_z_settling,
            t1.anfis_z_settling,
            t1.pd_z_settling,
            t1.z_reduction,
        ),
        (
            "Case I φ settling, ANFIS vs PD",
            &c.case1_phi_settling,
            t1.anfis_phi_settling,
            t1.pd_phi_settling,
            t1.phi_reduction,
        ),
    ] {
        let (measured, met) = match claim {
            Some(s) => {
                // A PD that never settles counts as the full flight: the reduction is then a lower bound.
                let bound = if s.pd_s.is_none() { "≥ " } else { "" };
                (
                    format!(
                        "{} vs {} ({bound}{:.0} % shorter)",
                        opt_secs(s.anfis_s),
                        opt_secs(s.pd_s),
                        100.0 * s.reduction
                    ),
                    s.met,
                )
            }
            None => ("not flown".into(), false),
        };
        let _ = writeln!(
            md,
            "| {label} | {thesis_an} s vs {thesis_pd} s (−{:.0} %) | {measured} | {} |",
            100.0 * red,
            yes(met)
        );
    }
    let (measured, met) = match &c.case2_max_abs_ez {
        Some(x) => (format!("{:.3} m vs {:.3} m", x.anfis, x.pd), x.met),
        None => ("not flown".into(), false),
    };
    let _ = writeln!(md, "| Case II altitude: far less overshoot (max \\|e_z\\|) | \"way less overshoot\" | {measured} | {} |", yes(met));
    let sat = |k: &str| num(c.anfis_saturated_s.get(k).copied(), 2);
    let _ = writeln!(md, "| ANFIS within the PWM limits 1000–2000 µs (at a limit ≤ 0.5 s) | required | saturated {} s (case-1), {} s (case-2) | {} |", sat("case-1"), sat("case-2"), yes(c.within_pwm_limits));
    for (label, f) in [("C", &c.c_eval_fidelity), ("Rust", &c.rust_eval_fidelity)] {
        let Some(f) = f else { continue };
        let d = f
            .max_deviation
            .map_or_else(|| "not flown".into(), |d| format!("max deviation {d:.2e}"));
        let _ = writeln!(
            md,
            "| generated {label} (eval) reproduces the ANFIS flight | — | {d} | {} (≤ {:e}) |",
            yes(f.met),
            f.bound
        );
    }

    md.push_str("\n## The thesis, claim by claim\n\nEvery checkable claim of the thesis against this run (`thesis_fidelity` in report.json). Printed values must match to their printed digits; values the text gives as \"about\" or that come off a figure have the looser tolerance shown.\n\n| section | claim | thesis | measured | tolerance | met |\n|---|---|---|---|---|---|\n");
    for r in &v.thesis_fidelity {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} |",
            r.section,
            r.claim.replace('|', "\\|"),
            figure(&r.thesis, &r.unit),
            figure(&r.measured, &r.unit),
            r.tolerance
                .map_or_else(|| "—".into(), |t| format!("± {} {}", short(t), r.unit)),
            yes(r.met)
        );
    }
    let unmet: Vec<_> = v.thesis_fidelity.iter().filter(|r| !r.met).collect();
    let _ = writeln!(
        md,
        "\n{} of {} claims met. Why the others are not:\n",
        v.thesis_fidelity.len() - unmet.len(),
        v.thesis_fidelity.len()
    );
    for r in unmet {
        let _ = writeln!(md, "* *{}* — {}", r.claim, r.why.as_deref().unwrap_or(""));
    }
    md.push_str("\n### The thesis PD under each reading of its Simulink model\n\n| reading (derivative, filter initial states) | 15°: x(20 s) | y(20 s) | slowest attitude settling | peak rpm | Case I: z settling | φ settling | ψ peak | Case II: max \\|e_z\\| |\n|---|---|---|---|---|---|---|---|---|\n");
    md.push_str("| the thesis | ≈ 16 m | ≈ −10 m | ≈ 12 s | ≈ 8000 | 14 s | 12 s | 3.7° | \"large overshoot\" |\n");
    for r in &v.readings {
        let _ = writeln!(
            md,
            "| {} | {:.2} m | {:.2} m | {} | {:.0} | {} | {} | {:.2}° | {:.3} m |",
            r.name,
            r.x_20,
            r.y_20,
            opt_secs(r.attitude_settling),
            r.peak_rpm,
            opt_secs(r.case1_z_settling),
            opt_secs(r.case1_phi_settling),
            r.case1_psi_peak_deg,
            r.case2_max_abs_ez
        );
    }

    md.push_str("\n## Thesis cases (setpoint 0, 20 s, Ts 0.01 s)\n\n");
    for case in &v.cases {
        let i = case.init;
        let _ = writeln!(
            md,
            "### {} — z {} m, φ {}°, θ {}°, ψ {}°\n",
            case.name, i.z, i.phi, i.theta, i.psi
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

    if !v.excursions.is_empty() {
        md.push_str("**Excursions** — axes whose error grew beyond where it started (|e| above |e(0)| plus the 2 % band), which a settling time alone does not show:\n\n| case | run | axis | max \\|e\\| | at |\n|---|---|---|---|---|\n");
        for x in &v.excursions {
            let (val, unit) = if x.axis == anfis::Axis::Z {
                (x.max_abs_error, "m")
            } else {
                (x.max_abs_error.to_degrees(), "°")
            };
            let _ = writeln!(
                md,
                "| {} | {} | {} | {val:.3} {unit} | {:.2} s |",
                x.case, x.run, x.axis, x.t
            );
        }
        md.push('\n');
    }
    md.push_str("## Fidelity of each stage\n\nLargest deviation over the whole flight and the three thesis cases of (z [m], φ, θ, ψ [rad]) from the ANFIS (core, f64) flight:\n\n| generated code | max deviation |\n|---|---|\n");
    for (k, d) in &v.fidelity {
        let _ = writeln!(
            md,
            "| {k} | {} |",
            d.map_or_else(|| "not run".into(), |d| format!("{d:.3e}"))
        );
    }

    md.push_str("\n## PD design figures (linearized loops) beside the thesis's\n\n| loop | kp | kd | rise | settling | overshoot | peak |\n|---|---|---|---|---|---|---|\n");
    let ts = THESIS_STEP;
    let _ = writeln!(
        md,
        "| thesis (Table \"Step response characteristics\") | | | {} s | {} s | {} % | {} |",
        ts.rise_time, ts.settling_time, ts.overshoot_pct, ts.peak
    );
    for (name, l) in anfis::Axis::ALL.iter().zip(o.design.loops.all()) {
        let _ = writeln!(
            md,
            "| {name} | {:.3e} | {:.3e} | {:.3} s | {:.2} s | {:.2} % | {:.4} |",
            l.kp, l.kd, l.rise_time, l.settling_time, l.overshoot_pct, l.peak
        );
    }

    md.push_str("\n![root locus of the open loops](plots/root-locus-open.svg)\n![root locus with the PD](plots/root-locus-pd.svg)\n");
    md.push_str("\n## Open loop, both readings\n\nThe printed equations (2-s stages, sin πt) and the text's 0.5-s stages (sin 4πt); the claim table above compares both with the text.\n\n![open loop, 2-s stages](plots/open-loop-2s.svg)\n![open loop, 0.5-s stages](plots/open-loop-0.5s.svg)\n");

    md.push_str("\n## What differs from the thesis, and why\n\n");
    md.push_str("* **The PD is the thesis's Simulink PD.** Its derivative filter N/(1 + N/s) is discretized by Simulink's trapezoidal method at 0.01 s (ė_k = N(e_k − x_k)/(1 + N·Ts/2), x_{k+1} = x_k + Ts·ė_k), the attitude filters start at 0 (Simulink's default) and the altitude filter at its error. Under that reading the 15° case's x settles near 16 m and y near −9 m, as the thesis reports; the table of readings above shows the others, including the zero-order hold this project used before (68 % more derivative action, x drifting to 311 m).\n");
    md.push_str("* **Claims not met** are listed with their reason in the claim table: the thesis is inconsistent in places (Izz from its own bifilar timings, the arm length), some figures are read off its plots at a looser band (z \"≈ 6 s\"), and its ANFIS is trained on its PD while ours learns from the sweep's faster PD variants.\n");
    md.push_str("* **θ and ψ loops.** The thesis designed every attitude loop with Ixx; the plant uses Iyy and Izz, so θ and ψ have slightly different figures.\n");
    md.push_str("* **The ANFIS teacher.** The training data come from the sweep's PD variants, keeping per initial condition the one of lowest cost (ITAE + effort); an ANFIS trained only on the thesis PD would imitate that PD.\n");
    md.push_str("* **Input clamping.** The ANFIS controller in the loop clamps (e, ė) to its models' input ranges and U to their output ranges, exactly as the generated firmware does.\n");

    let s = &o.collected;
    let _ = writeln!(md, "\n## Datasets\n\n{} flights simulated, {} kept, {} rejected; altitude.csv {} rows, attitude.csv {} rows.\n\n## Models\n\n| model | epochs | best epoch | train RMSE |\n|---|---|---|---|", s.simulated, s.kept, s.rejected, s.altitude_rows, s.attitude_rows);
    for t in &o.trained {
        let r = &t.trained.result;
        let _ = writeln!(
            md,
            "| {} | {} | {} | {:.6} |",
            t.name,
            r.epochs.len(),
            r.best_epoch,
            r.best_train_rmse
        );
    }
    md.push('\n');
    for t in &o.trained {
        let _ = writeln!(
            md,
            "![{0} MFs](plots/{0}-mfs.svg)\n![{0} surface](plots/{0}-surface.svg)\n![{0} surface, 3-D](plots/{0}-surface3d.svg)\n",
            t.name
        );
    }
    md.push_str("## Generated code\n\n| name | language | table | max abs error vs core |\n|---|---|---|---|\n");
    for g in &o.generated {
        let table = g.table_size.as_ref().map_or_else(
            || "-".into(),
            |s| {
                s.iter()
                    .map(|v| v.to_string())
                    .collect::<Vec<_>>()
                    .join("x")
            },
        );
        let lang = if g.lang == Lang::C { "C" } else { "Rust" };
        let _ = writeln!(
            md,
            "| {} | {lang} | {table} | {:.3e} |",
            g.name, g.max_abs_error
        );
    }
    if !v.lost_flights.is_empty() {
        md.push_str("\n## Flights lost\n\n");
        for f in &v.lost_flights {
            let _ = writeln!(md, "* {f}");
        }
    }
    if !v.failures.is_empty() {
        md.push_str("\n## Runs that could not be done\n\n");
        for f in &v.failures {
            let _ = writeln!(md, "* {f}");
        }
    }
    if with_timings {
        md.push_str("\n## Stage timings\n\n");
        md.push_str(&timings(o));
    }
    md
}

/// The verdict's table: the shipped ANFIS against the PID tuned the same way, per
/// flight set — the mean-ITAE ratio and the flights each lost.
fn headline(v: &crate::verify::VerifyReport) -> String {
    let g = &v.goal;
    let mut md = String::from("\n| flight set (held out) | mean ITAE, ANFIS ÷ tuned PID | ANFIS lost | tuned PID lost | ANFIS worst within the PID's |\n|---|---|---|---|---|\n");
    let n = |c: Option<usize>| c.map_or_else(|| "—".to_string(), |c| c.to_string());
    for (name, ratio, s) in [
        ("random", g.random_itae_ratio, &g.random),
        ("robustness", g.robust_itae_ratio, &g.robust),
        ("envelope", g.envelope_itae_ratio, &g.envelope),
    ] {
        let _ = writeln!(
            md,
            "| {name} | {} | {} | {} | {} |",
            ratio.map_or_else(|| "—".to_string(), |r| format!("{r:.3}")),
            n(s.anfis_lost),
            n(s.tuned_pd_lost),
            if s.worst_within_pid { "yes" } else { "no" }
        );
    }
    let _ = writeln!(
        md,
        "\nFlights lost in all, by any controller: {}.",
        v.lost_flights.len()
    );
    md
}

/// The verdict section: every verdict the report holds, and what the exit code says.
pub fn verdict(v: &crate::verdict::Verdict) -> String {
    let mut md = String::from("\n## Verdict\n\n");
    let _ = writeln!(
        md,
        "{}\n",
        if v.exit_code == 0
            && v.claims.all_met()
            && v.thesis_fidelity.all_met()
            && v.tuning_goal.all_met()
        {
            "Everything this report checks is met."
        } else {
            "Not everything this report checks is met; each part below says what is not."
        }
    );
    let part = |md: &mut String, name: &str, p: &crate::verdict::Part| {
        let _ = writeln!(
            md,
            "* **{name}:** {} of {} met{}",
            p.met,
            p.checked,
            if p.all_met() { "." } else { "; not met:" }
        );
        for u in &p.not_met {
            let _ = writeln!(md, "  * {u}");
        }
    };
    part(&mut md, "The thesis's headline claims, the generated code's fidelity and our flights flown to the end", &v.claims);
    part(&mut md, "The thesis, claim by claim", &v.thesis_fidelity);
    part(&mut md, "The tuning goal", &v.tuning_goal);
    if !v.not_done.is_empty() {
        let _ = writeln!(
            md,
            "* **Runs that could not be done:** {} (listed above); their claims are not verified.",
            v.not_done.len()
        );
    }
    let _ = writeln!(
        md,
        "\nExit code {}: {}. The exit code stands for the first verdict only (0 all met, 1 a claim not met, 2 a run could not be done); the thesis table and the tuning goal are measurements reported here, not verification failures.",
        v.exit_code,
        match v.exit_code {
            0 => "every headline claim and fidelity bound is met",
            1 => "a headline claim or fidelity bound is not met",
            _ => "a run could not be done",
        }
    );
    md
}
