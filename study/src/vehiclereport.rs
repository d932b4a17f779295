//! The vehicle pipeline's report: the verdict, the model, its closed-loop validation, the
//! gains, the held-out flights, step responses and the module.

use std::path::Path;

use anfis_flight::ratemodel::validate::from_files;
use anfis_plot::{Figure, ImageFormat, Panel, Series};

use crate::rate::flights::step_flight;
use crate::rate::job::px4_gains;
use crate::rate::laws::Contender;
use crate::rate::search::trace;
use crate::vehiclepipeline::{CheckedVehiclePipeline, VehicleOutcome};

fn ratio(a: f64, b: f64) -> String {
    if b > 0.0 && a.is_finite() {
        format!("{:.2}×", a / b)
    } else {
        "—".into()
    }
}

fn verdict(o: &VehicleOutcome) -> String {
    let (ok, bad): (Vec<_>, Vec<_>) = o.trust.iter().partition(|(_, t)| t.trusted);
    let mut s = String::from("## Verdict\n\n");
    s += &format!(
        "* **Model validated in closed loop** on {}{}.\n",
        if ok.is_empty() {
            "no axis".to_string()
        } else {
            ok.iter()
                .map(|(a, _)| a.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        },
        if bad.is_empty() {
            String::new()
        } else {
            format!(
                "; **not** on {} — its tuned gains are shown below but not trusted, and the module flies the vehicle's own PID there",
                bad.iter().map(|(a, t)| format!("{a} ({})", t.why_not.join("; "))).collect::<Vec<_>>().join(", ")
            )
        }
    );
    let c = &o.comparison;
    if let (Some(an), Some(v), Some(pd)) = (c.get("anfis"), c.get("vehicle"), c.get("pd")) {
        let met_v = an.mean_itae <= 0.7 * v.mean_itae;
        let met_p = an.mean_itae <= 0.8 * pd.mean_itae;
        s += &format!(
            "* On the validated axes' held-out flights ({} pooled), the tuned ANFIS's mean rate ITAE is {:.4}: {} the vehicle's own gains ({:.4}; goal ≤ 0.70×: **{}**), {} the tuned PID ({:.4}; goal ≤ 0.80×: **{}**){}; lost: ANFIS {}, PID {}, vehicle {} (goal 0: **{}**).\n",
            an.flights,
            an.mean_itae,
            ratio(an.mean_itae, v.mean_itae),
            v.mean_itae,
            if met_v { "met" } else { "not met" },
            ratio(an.mean_itae, pd.mean_itae),
            pd.mean_itae,
            if met_p { "met" } else { "not met" },
            c.get("px4_autotune").map_or(String::new(), |x| format!(", {} PX4 autotune's ({:.4})", ratio(an.mean_itae, x.mean_itae), x.mean_itae)),
            an.diverged,
            pd.diverged,
            v.diverged,
            if an.diverged == 0 { "met" } else { "not met" }
        );
    } else {
        s += "* No axis was validated, so no tuned controller is compared or shipped.\n";
    }
    s += &format!(
        "* The PX4 module (`px4/anfis_rate_control`) flies: {}.\n\n",
        o.module
            .iter()
            .map(|(a, m)| format!("{a} — {m}"))
            .collect::<Vec<_>>()
            .join("; ")
    );
    s
}

/// The vehicle pipeline's `report.md`.
pub fn pipeline_markdown(o: &VehicleOutcome, cfg: &CheckedVehiclePipeline) -> String {
    let p = &o.plant;
    let mut s = format!(
        "# A rate controller for your own vehicle\n\n`{}` (SHA-256 `{}`): {:.1}–{:.1} s airborne ({}); the first {:.0} % (to {:.1} s) identified and tuned on, the rest held out. Identification: {}.\n\n",
        p.log, &p.sha256[..16], p.segment.t0, p.segment.t1, p.segment.rule, cfg.split * 100.0, p.segment.t_split, p.method
    );
    s += &verdict(o);
    s += "## The identified model\n\nω̇ = b·x − a·ω + c, τ·ẋ = u(t − d), per axis; ± one σ (Gauss–Newton, inflated for the coloured residual).\n\n| axis | b [rad/s²] | a [1/s] | c [rad/s²] | τ [ms] | d [ms] | at a bound | absent | disturbance rms [rad/s²] / corner [Hz] |\n|---|---|---|---|---|---|---|---|---|\n";
    for (axis, a) in &p.axes {
        let (m, sd) = (&a.model, &a.sigma);
        let dist = o
            .tuned
            .axes
            .get(axis)
            .map_or(a.disturbance.rms, |t| t.disturbance.rms);
        s += &format!(
            "| {axis} | {:.1} ± {:.1} | {:.2} ± {:.2} | {:.2} ± {:.2} | {:.1} ± {:.1} | {:.1} ± {:.1} | {} | {} | {:.2} / {:.2} |\n",
            m.b, sd.b, m.a, sd.a, m.c, sd.c, m.tau * 1e3, sd.tau * 1e3, m.delay * 1e3, sd.delay * 1e3,
            if a.at_bound.is_empty() { "—".into() } else { a.at_bound.join(", ") },
            if a.absent.is_empty() { "—".into() } else { a.absent.join(", ") },
            dist, a.disturbance.corner_hz
        );
    }
    s += "\n## Closed-loop validation (held out)\n\nThe identified plant flown under the vehicle's own PX4 rate PID, driven only by the logged rate setpoint — never one-step-ahead prediction — beside what a setpoint-driven prediction can reach.\n\n| axis | rows | R² rate | R² error | R² torque | delayed setpoint (lag) | FIR ceiling | trusted |\n|---|---|---|---|---|---|---|---|\n";
    for (axis, a) in &p.axes {
        let h = &a.held_out;
        let t = &o.trust[axis];
        s += &format!(
            "| {axis} | {} | {:.3} | {:.3} | {:.3} | {:.3} ({:.0} ms) | {:.3} | {} |\n",
            h.rows,
            h.r2,
            h.r2_error,
            h.r2_torque,
            h.r2_delayed_setpoint,
            h.delayed_setpoint_lag_s * 1e3,
            h.r2_fir,
            if t.trusted {
                "yes".into()
            } else {
                format!("**no**: {}", t.why_not.join("; "))
            }
        );
    }
    s += "\n![closed-loop replay](plots/replay.svg)\n\n## Gains\n\n| axis | vehicle P / I / D | PX4 autotune P / I / D | tuned PID P / I / D | ANFIS K_i, input box (e, de) |\n|---|---|---|---|---|\n";
    for (axis, t) in &o.tuned.axes {
        let Some(a) = p.axes.get(axis) else { continue };
        let g = |x: &anfis_flight::ratemodel::series::AxisGains| {
            format!("{:.4} / {:.4} / {:.5}", x.p, x.i, x.d)
        };
        s += &format!(
            "| {axis}{} | {} | {} | {} | {} |\n",
            if o.trust[axis].trusted {
                ""
            } else {
                " (not trusted)"
            },
            g(&a.vehicle),
            a.px4_autotune.map_or("—".into(), |x| format!(
                "{:.4} / {:.4} / {:.5}",
                x.p, x.i, x.d
            )),
            g(&t.pd),
            t.anfis.as_ref().map_or("—".into(), |x| format!(
                "{:.4}, ±{:.3} rad/s, ±{:.2} rad/s²",
                x.ki, x.ranges[0][1], x.ranges[1][1]
            ))
        );
    }
    s += "\n## Held-out flights\n\nEach axis's held-out 5-s setpoint windows on the nominal plant and on three draws from the fit's covariance, and ±A steps, with the identified disturbance. ITAE of the rate error (a lost flight's rest counted at the losing error).\n\n";
    for (axis, t) in &o.tuned.axes {
        s += &format!(
            "### {axis}{}\n\n| contender | mean ITAE | worst ITAE (flight) | mean effort | saturated | lost |\n|---|---|---|---|---|---|\n",
            if o.trust[axis].trusted { "" } else { " — model not validated: shown, not trusted" }
        );
        for (who, j) in &t.comparison {
            s += &format!(
                "| {who} | {:.4} | {:.4} ({}) | {:.2e} | {:.1} % | {}/{} |\n",
                j.mean_itae,
                j.worst_itae,
                j.worst_flight,
                j.mean_effort,
                j.saturated * 100.0,
                j.diverged,
                j.flights
            );
        }
        s.push('\n');
    }
    s += "## Step responses on the identified plant\n\n![step responses](plots/steps.svg)\n\n## The PX4 module\n\n`px4/anfis_rate_control/` (see its README): subscribes `vehicle_angular_velocity` and `vehicle_rates_setpoint`, publishes `vehicle_torque_setpoint` while `ANFR_EN` = 1. Checked against the core on recorded inputs by the test suite; not flown on PX4 here.\n";
    s
}

/// Step responses of every contender on each axis's nominal identified plant (no
/// disturbance), a step of the sets' amplitude.
fn step_plot(o: &VehicleOutcome) -> Figure {
    let mut panels = Vec::new();
    for (axis, a) in &o.tuned.axes {
        let Some(p) = o.plant.axes.get(axis) else {
            continue;
        };
        let mut cs = vec![("vehicle", Contender::Pid(p.vehicle))];
        if let Some(g) = px4_gains(p) {
            cs.push(("PX4 autotune", Contender::Pid(g)));
        }
        cs.push(("tuned PID", Contender::Pid(a.pd)));
        if let Some(f) = &a.anfis_fis {
            cs.push(("ANFIS", Contender::Anfis(f.clone())));
        }
        let flight = step_flight(a.step_amplitude, p.model);
        let mut series = Vec::new();
        for (k, (name, c)) in cs.iter().enumerate() {
            let tr = trace(c, &flight, &o.plant.gyro);
            if k == 0 {
                let mut sp = Series::line("setpoint", tr.iter().map(|r| (r[0], r[1])).collect());
                sp.dashed = true;
                series.push(sp);
            }
            series.push(Series::line(
                *name,
                tr.iter().map(|r| (r[0], r[2])).collect(),
            ));
        }
        panels.push(Panel::new(
            format!("{axis}: step on the identified plant"),
            "t [s]",
            "rate [rad/s]",
            series,
        ));
    }
    Figure::Panels {
        title: "Rate step responses on the identified plant".into(),
        panels,
        cols: 1,
    }
}

/// The report: `report.md`, `report.html`, `report.json`, `plots/`.
pub fn report(
    o: &VehicleOutcome,
    cfg: &CheckedVehiclePipeline,
    out: &Path,
    format: ImageFormat,
) -> crate::Result<()> {
    let md = pipeline_markdown(o, cfg);
    let replay = from_files(&cfg.log, &out.join("plant.json"), None, None)?;
    let figures = vec![
        (
            "replay".to_string(),
            crate::vehicle::closed_loop_plot(&replay),
        ),
        ("steps".to_string(), step_plot(o)),
    ];
    let md = crate::report::with_format(&md, format);
    let plots = crate::report::render_all(figures, format)?;
    let json =
        serde_json::to_string_pretty(o).map_err(|e| anfis::Error::Numeric(e.to_string()))? + "\n";
    let r = crate::report::Report {
        html: crate::report::html::page(
            "anfis: a rate controller for your own vehicle",
            &md,
            &plots,
        ),
        markdown: md,
        json,
        plots,
    };
    Ok(crate::report::write(out, &r)?)
}

/// [`crate::vehiclepipeline::run_vehicle`] into `out`, then its [`report`].
pub fn run_and_report(
    cfg: &CheckedVehiclePipeline,
    out: &Path,
    format: ImageFormat,
    progress: &mut dyn FnMut(&str),
) -> crate::Result<()> {
    let o = crate::vehiclepipeline::run_vehicle(cfg, out, progress)?;
    report(&o, cfg, out, format)
}
