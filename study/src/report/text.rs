//! `anfis verify`'s text output.

use crate::flight::total_itae;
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
    for d in &v.divergences {
        s.push_str(&format!("stopped early: {d}\n"));
    }
    s
}
