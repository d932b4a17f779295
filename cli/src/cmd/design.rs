//! `anfis design`.

use anfis::design::{design, DesignReport, LoopReport, THESIS_STEP};
use anfis::AXES;

use crate::args::DesignArgs;
use crate::parse;

pub fn run(a: DesignArgs) -> anyhow::Result<()> {
    let plant = parse::plant(a.plant.as_deref())?;
    let gains = parse::gains(a.gains.as_deref())?;
    let choices = parse::specs(&a.specs)?;
    let report = design(&plant, &gains, &choices)?;
    if let Some(dir) = &a.plots {
        std::fs::create_dir_all(dir).map_err(|e| anfis::Error::io(dir, e))?;
        let files: Vec<(std::path::PathBuf, Vec<u8>)> =
            anfis_study::report::plots::root_loci(&report)
                .into_iter()
                .map(|(name, svg)| (dir.join(name), svg.into_bytes()))
                .collect();
        let set: Vec<(std::path::PathBuf, &[u8])> =
            files.iter().map(|(p, b)| (p.clone(), &b[..])).collect();
        anfis::io::atomic::write_set(&set)?;
    }
    if a.json {
        let mut v = serde_json::to_value(&report)?;
        v["thesis_step_response"] = serde_json::to_value(THESIS_STEP)?;
        crate::out::outln!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        print_human(&report)?;
    }
    Ok(())
}

fn print_human(r: &DesignReport) -> anyhow::Result<()> {
    crate::out::outln!(
        "hover speed     {:.1} rpm (thesis: 6657.5 rpm), PWM {:.1} us",
        r.hover_rpm,
        r.hover_pwm
    );
    crate::out::outln!();
    crate::out::outln!(
        "{:<6} {:>10} {:>10} {:>9} {:>10} {:>10} {:>10} {:>8}  poles",
        "loop",
        "kp",
        "kd",
        "n",
        "rise [s]",
        "settle [s]",
        "overshoot",
        "peak"
    );
    for (name, l) in AXES.iter().zip(r.loops.all()) {
        crate::out::outln!(
            "{:<6} {:>10.4e} {:>10.4e} {:>9.3} {:>10.3} {:>10.3} {:>9.2}% {:>8.4}  {}",
            name,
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
    crate::out::outln!();
    let t = THESIS_STEP;
    crate::out::outln!(
        "thesis (Table \"Step response characteristics\"): rise {} s, settling {} s, overshoot {} %, peak {}",
        t.rise_time, t.settling_time, t.overshoot_pct, t.peak
    );
    crate::out::outln!("figures: MATLAB stepinfo definitions (10-90 % rise, 2 % settling of the largest error, overshoot vs final value).");
    Ok(())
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
