//! `anfis identify bifilar`.

use anfis::identify::{AxisInertia, Bifilar};
use anfis::quad::PlantParams;

use crate::args::{IdentifyArgs, IdentifyWhat};

pub fn run(a: IdentifyArgs) -> anyhow::Result<()> {
    let IdentifyWhat::Bifilar(b) = a.what;
    let exp = match &b.timings {
        Some(p) => Bifilar::read(p)?,
        None => Bifilar::thesis(),
    };
    let i = exp.inertias();
    let table = PlantParams::default();
    let rows: [(&str, &AxisInertia, f64); 3] = [
        ("ixx", &i.x, table.ixx),
        ("iyy", &i.y, table.iyy),
        ("izz", &i.z, table.izz),
    ];
    if b.json {
        let axes: serde_json::Map<String, serde_json::Value> = rows
            .iter()
            .map(|(n, a, t)| {
                let v = serde_json::json!({
                    "mean_timing_s": a.mean_timing,
                    "period_s": a.period,
                    "inertia": a.inertia,
                    "thesis_table": t,
                    "relative_difference": (a.inertia - t) / t,
                });
                (n.to_string(), v)
            })
            .collect();
        let v = serde_json::json!({"experiment": exp, "inertias": axes});
        crate::out::outln!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(());
    }
    crate::out::outln!("I = m·g·T²·d²/(16π²·L), m = {} kg, g = {} m/s², L = {} m, d = {} m, {} oscillations per timing", exp.mass, exp.g, exp.string_length, exp.string_distance, exp.oscillations);
    crate::out::outln!(
        "{:<5} {:>12} {:>10} {:>14} {:>22} {:>9}",
        "axis",
        "mean timing",
        "period",
        "I [kg·m²]",
        "thesis parameter table",
        "differs"
    );
    for (n, a, t) in rows {
        crate::out::outln!(
            "{n:<5} {:>10.3} s {:>8.4} s {:>14.4e} {:>22.4e} {:>+8.1}%",
            a.mean_timing,
            a.period,
            a.inertia,
            t,
            100.0 * (a.inertia - t) / t
        );
    }
    if b.timings.is_none() {
        crate::out::outln!("The thesis is inconsistent: its own timings give an Izz about 37 % above the Izz of its parameter table (which the model uses); Ixx and Iyy agree within 5 %.");
    }
    Ok(())
}
