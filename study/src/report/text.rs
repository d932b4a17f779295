//! The commands' text output (what they print without `--json`), as pure functions of
//! their typed results.

use std::fmt::Write as _;

use anfis_flight::design::{DesignReport, LoopReport, THESIS_STEP};
use anfis_flight::identify::BifilarReport;

use crate::flight::total_itae;
use crate::simulate::SimulateReport;
use crate::verify::VerifyReport;

/// The per-case table and the headline figures, as `anfis verify` prints them.
pub fn summary(v: &VerifyReport) -> String {
    let mut s = String::new();
    let f = |x: f64| {
        if x.is_finite() {
            format!("{x:.2} s")
        } else {
            "> 20 s".into()
        }
    };
    for c in &v.cases {
        let i = c.init;
        s.push_str(&format!(
            "{} (z {} m, phi {}°, theta {}°, psi {}°)\n  run        z settle  phi settle  theta settle  max|ez|   ITAE(sum)  PWM range\n",
            c.name, i.z, i.phi, i.theta, i.psi
        ));
        for (name, m) in &c.runs {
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
    let json = |x: serde_json::Result<String>| x.unwrap_or_default();
    s.push_str(&format!(
        "fidelity (max deviation from the ANFIS flight): {}\n",
        json(serde_json::to_string(&v.fidelity))
    ));
    s.push_str(&format!(
        "random set: {}\n",
        json(serde_json::to_string(&v.random))
    ));
    s.push_str(&format!(
        "claims: {}\n",
        json(serde_json::to_string(&v.claims))
    ));
    for d in &v.lost_flights {
        s.push_str(&format!("lost: {d}\n"));
    }
    let verdict = crate::verdict::Verdict::of(v);
    for (name, p) in [
        ("claims and fidelity", &verdict.claims),
        ("thesis claim by claim", &verdict.thesis_fidelity),
        ("tuning goal", &verdict.tuning_goal),
    ] {
        s.push_str(&format!(
            "verdict: {name}: {} of {} met\n",
            p.met, p.checked
        ));
        for u in &p.not_met {
            s.push_str(&format!("  not met: {u}\n"));
        }
    }
    s.push_str(&format!(
        "exit code {} (it stands for the claims and fidelity bounds only)\n",
        verdict.exit_code
    ));
    s
}

/// `anfis design`: hover, each loop's gains, step-response figures and poles, the thesis's
/// figures below.
pub fn design(r: &DesignReport) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "hover speed     {:.1} rpm (thesis: 6657.5 rpm), PWM {:.1} us\n",
        r.hover_rpm, r.hover_pwm
    );
    let _ = writeln!(
        s,
        "{:<6} {:>10} {:>10} {:>9} {:>10} {:>10} {:>10} {:>8}  poles",
        "loop", "kp", "kd", "n", "rise [s]", "settle [s]", "overshoot", "peak"
    );
    for (name, l) in anfis::Axis::ALL.iter().zip(r.loops.all()) {
        let _ = writeln!(
            s,
            "{:<6} {:>10.4e} {:>10.4e} {:>9.3} {:>10.3} {:>10.3} {:>9.2}% {:>8.4}  {}",
            name.name(),
            l.kp,
            l.kd,
            l.n,
            l.rise_time,
            l.settling_time,
            l.overshoot_pct,
            l.peak,
            poles(l)
        );
    }
    let t = THESIS_STEP;
    let _ = writeln!(
        s,
        "\nthesis (Table \"Step response characteristics\"): rise {} s, settling {} s, overshoot {} %, peak {}",
        t.rise_time, t.settling_time, t.overshoot_pct, t.peak
    );
    s.push_str("figures: MATLAB stepinfo definitions (10-90 % rise, 2 % settling of the largest error, overshoot vs final value).\n");
    s
}

fn poles(l: &LoopReport) -> String {
    l.poles
        .iter()
        .map(|p| {
            if p[1] == 0.0 {
                format!("{:.4}", p[0])
            } else {
                format!("{:.4}{:+.4}j", p[0], p[1])
            }
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// `anfis identify bifilar`: the formula and its inputs, each axis beside the thesis's
/// table; `thesis` adds the note on the thesis's own inconsistency.
pub fn bifilar(r: &BifilarReport, thesis: bool) -> String {
    let e = &r.experiment;
    let mut s = String::new();
    let _ = writeln!(s, "I = m·g·T²·d²/(16π²·L), m = {} kg, g = {} m/s², L = {} m, d = {} m, {} oscillations per timing", e.mass, e.g, e.string_length, e.string_distance, e.oscillations);
    let _ = writeln!(
        s,
        "{:<5} {:>12} {:>10} {:>14} {:>22} {:>9}",
        "axis", "mean timing", "period", "I [kg·m²]", "thesis parameter table", "differs"
    );
    for (n, a) in &r.inertias {
        let _ = writeln!(
            s,
            "{n:<5} {:>10.3} s {:>8.4} s {:>14.4e} {:>22.4e} {:>+8.1}%",
            a.mean_timing_s,
            a.period_s,
            a.inertia,
            a.thesis_table,
            100.0 * a.relative_difference
        );
    }
    if thesis {
        s.push_str("The thesis is inconsistent: its own timings give an Izz about 37 % above the Izz of its parameter table (which the model uses); Ixx and Iyy agree within 5 %.\n");
    }
    s
}

/// `anfis simulate`: how long it flew, each axis's figures, the PWM range.
pub fn flight(r: &SimulateReport, flown_s: f64) -> String {
    let m = &r.metrics;
    let mut s = format!("simulated {flown_s:.2} s in {} rows\n", r.rows);
    for (name, axis) in anfis::Axis::ALL.iter().zip(m.axes()) {
        let _ = writeln!(
            s,
            "{:<6} settling {:>7.2} s  overshoot {:>6.2} %  max|e| {:>9.4}  ITAE {:>9.4}",
            name.name(),
            axis.settling_time,
            axis.overshoot_pct,
            axis.max_abs_error,
            axis.itae
        );
    }
    let _ = writeln!(
        s,
        "PWM {:.1}..{:.1} us, {:.2} s at a limit",
        m.pwm_min, m.pwm_max, m.saturated_s
    );
    s
}

/// Every epoch's errors and what was saved, as `anfis train` prints them.
pub fn training(t: &anfis::job::Trained, out: &std::path::Path) -> String {
    let r = &t.result;
    let mut s = String::new();
    for e in &r.epochs {
        let _ = match e.validation_rmse {
            Some(v) => writeln!(
                s,
                "{:>5}  train {:.9}  validation {:.9}  step {:.6}",
                e.epoch, e.train_rmse, v, e.step_size
            ),
            None => writeln!(
                s,
                "{:>5}  train {:.9}  step {:.6}",
                e.epoch, e.train_rmse, e.step_size
            ),
        };
    }
    let _ = writeln!(
        s,
        "saved epoch {} (train RMSE {:.9}) to {}",
        r.best_epoch,
        r.best_train_rmse,
        out.display()
    );
    s
}

/// What `anfis genfis` prints.
pub fn genfis(g: &anfis::job::GenfisSummary) -> String {
    format!(
        "genfis {}: {} rules on {} inputs, RMSE {:.6} on its data; wrote {}\n",
        g.method,
        g.rules,
        g.inputs,
        g.rmse,
        g.model.display()
    )
}
