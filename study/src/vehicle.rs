//! A vehicle identified from its own log: the figures of its closed-loop replay.

use anfis_flight::ratemodel::identify::PlantFile;
use anfis_flight::ratemodel::validate::ClosedLoop;
use anfis_plot::{Figure, Panel, Series};

/// Logged against replayed rate and torque per axis, over the compared rows (time from
/// the first compared row).
pub fn closed_loop_plot(r: &ClosedLoop) -> Figure {
    let mut panels = Vec::new();
    for (axis, rows) in &r.rows {
        let t0 = rows.first().map_or(0, |x| x.timestamp_us);
        let t = |k: usize| (rows[k].timestamp_us.saturating_sub(t0)) as f64 * 1e-6;
        let pts =
            |f: &dyn Fn(usize) -> f64| (0..rows.len()).map(|k| (t(k), f(k))).collect::<Vec<_>>();
        let r2 = r.axes.get(axis.name()).map_or(f64::NAN, |c| c.r2);
        let mut sp = Series::line("setpoint", pts(&|k| rows[k].setpoint));
        sp.dashed = true;
        panels.push(Panel::new(
            format!("{}: rate (closed-loop replay R² {r2:.3})", axis.name()),
            "t [s]",
            "rate [rad/s]",
            vec![
                Series::line("logged", pts(&|k| rows[k].logged)),
                Series::line("replayed", pts(&|k| rows[k].replayed)),
                sp,
            ],
        ));
        panels.push(Panel::new(
            format!("{}: torque", axis.name()),
            "t [s]",
            "normalized torque",
            vec![
                Series::line("logged", pts(&|k| rows[k].logged_torque)),
                Series::line("replayed", pts(&|k| rows[k].replayed_torque)),
            ],
        ));
    }
    Figure::Panels {
        title: "Identified plant under the vehicle's rate PID: logged and replayed".into(),
        panels,
        cols: 2,
    }
}

/// `identify --from-log`'s summary: per axis the parameters with one σ and the held-out
/// closed-loop figures beside the references.
pub fn identify_text(p: &PlantFile) -> String {
    let mut s = format!(
        "rate dynamics of {} ({:.1}–{:.1} s airborne, fitted to {:.1} s, held out after):\n",
        p.log, p.segment.t0, p.segment.t1, p.segment.t_split
    );
    for (name, a) in &p.axes {
        let (m, sd) = (&a.model, &a.sigma);
        s += &format!(
            "  {name:5}  b {:.1}±{:.1}  a {:.2}±{:.2}  c {:.2}  tau {:.1}±{:.1} ms  delay {:.1}±{:.1} ms\n",
            m.b, sd.b, m.a, sd.a, m.c, m.tau * 1e3, sd.tau * 1e3, m.delay * 1e3, sd.delay * 1e3
        );
        let h = &a.held_out;
        s += &format!(
            "         held out (closed loop): R² {:.3}  (delayed setpoint {:.3}, FIR ceiling {:.3})  torque R² {:.3}",
            h.r2, h.r2_delayed_setpoint, h.r2_fir, h.r2_torque
        );
        if !a.at_bound.is_empty() {
            s += &format!("  at a bound: {}", a.at_bound.join(", "));
        }
        s.push('\n');
    }
    s
}

/// `replay --plant`'s summary.
pub fn replay_text(r: &ClosedLoop) -> String {
    let mut s = format!(
        "closed-loop replay of the plant on {} under its PX4 rate PID (compared from {:.0} % of the segment{}):\n",
        r.log,
        r.from * 100.0,
        if r.same_log { ", the log it was identified on" } else { "" }
    );
    for (axis, f) in &r.axes {
        s += &format!(
            "  {axis:5}  R² {:7.4}  (delayed setpoint {:.4}, FIR {:.4})  error R² {:.4}  torque R² {:.4}  n {}\n",
            f.r2, f.r2_delayed_setpoint, f.r2_fir, f.r2_error, f.r2_torque, f.rows
        );
    }
    s
}

/// `tune --plant --loop rate`'s summary: per axis, every contender on the held-out
/// flights.
pub fn tune_text(r: &crate::rate::job::RateTuned) -> String {
    let mut s = format!("rate loop tuned on {} (flights of {}):\n", r.plant, r.log);
    for (name, a) in &r.axes {
        s += &format!(
            "  {name}: {} tuning flights, judged on {} held-out ones; tuned PID P {:.4} I {:.4} D {:.5}\n",
            a.tuning_flights, a.judging_flights, a.pd.p, a.pd.i, a.pd.d
        );
        for (who, j) in &a.comparison {
            s += &format!(
                "    {who:13} mean ITAE {:.4}  worst {:.4} ({})  effort {:.2e}  saturated {:.1} %  lost {}/{}\n",
                j.mean_itae, j.worst_itae, j.worst_flight, j.mean_effort, j.saturated * 100.0, j.diverged, j.flights
            );
        }
    }
    s
}
