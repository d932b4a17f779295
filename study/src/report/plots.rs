//! The report's figures, as data for [`anfis_plot`]: each thesis case's states and motor
//! commands, each controller's worst envelope flight, each model's MFs before and after
//! training (one panel per input, as `plotmf`) and its control surface (a heat map with
//! contours, and the `gensurf` view).

use anfis::fis::Fis;
use anfis_flight::control::PdGains;
use anfis_flight::design::{root_locus, DesignReport};
use anfis_flight::quad::{idx, Flight};

use super::model::{labelled, units};
use crate::pipeline::Outcome;
use anfis_plot::{Figure, Panel, Series};

/// Degrees per radian.
const DEG: f64 = 180.0 / std::f64::consts::PI;

/// (file stem, figure) of every figure.
pub fn all(o: &Outcome) -> Vec<(String, Figure)> {
    let mut out = Vec::new();
    out.extend(root_loci(&o.design));
    out.extend(open_loop(&o.open_loop));
    states(&mut out, o);
    envelope_worst(&mut out, o);
    for t in &o.trained {
        mfs(&mut out, t.name, &t.trained.initial, &t.trained.result.fis);
    }
    match &o.tuning {
        Some(t) => {
            surface(&mut out, "altitude-imitation", &t.imitation[0]);
            surface(&mut out, "attitude-imitation", &t.imitation[1]);
            surface(&mut out, "altitude", &t.anfis.altitude);
            surface(&mut out, "attitude", &t.anfis.attitude);
            let mut panel = Panel::new(
                "best set cost on each round's tuning set (it grows between rounds)",
                "generation",
                "mean + CVaR cost",
                vec![
                    Series::line(
                        "tuned PID",
                        t.pd.run
                            .curve
                            .iter()
                            .enumerate()
                            .map(|(g, c)| ((g + 1) as f64, *c))
                            .collect(),
                    ),
                    Series::line(
                        "tuned ANFIS",
                        t.anfis
                            .run
                            .curve
                            .iter()
                            .enumerate()
                            .map(|(g, c)| ((g + 1) as f64, *c))
                            .collect(),
                    ),
                ],
            );
            panel.log_y = true;
            out.push((
                "tuning".into(),
                panels("Closed-loop tuning (CMA-ES)", vec![panel], 1),
            ));
        }
        None => {
            for t in &o.trained {
                surface(&mut out, t.name, &t.trained.result.fis);
            }
        }
    }
    out
}

fn panels(title: &str, panels: Vec<Panel>, cols: usize) -> Figure {
    Figure::Panels {
        title: title.to_string(),
        panels,
        cols,
    }
}

/// The setpoint (the thesis cases regulate to hover, 0) and the 2 % settling band of axis
/// `k` as the success criterion computes it from the PD flight (crate::criteria).
fn band(flight: Option<&Flight>, k: usize, i: usize, scale: f64) -> Vec<Series> {
    let Some(f) = flight else {
        return Vec::new();
    };
    let (t0, t1) = (
        f.rows.first().map_or(0.0, |r| r.t),
        f.rows.last().map_or(0.0, |r| r.t),
    );
    let e0 = f.rows.first().map_or(0.0, |r| r.state[i].abs());
    let max = f.rows.iter().map(|r| r.state[i].abs()).fold(0.0, f64::max);
    let b = crate::criteria::settle_band(k, e0, max) * scale;
    let line = |name: &str, y: f64, color: usize, legend: bool| Series {
        dashed: true,
        color: Some(color),
        legend,
        ..Series::line(name, vec![(t0, y), (t1, y)])
    };
    vec![
        line("setpoint", 0.0, 7, true),
        line("2 % band", b, 5, true),
        line("", -b, 5, false),
    ]
}

fn states(out: &mut Vec<(String, Figure)>, o: &Outcome) {
    for (case, runs) in o.verification.cases.iter().zip(&o.verification.flights) {
        let axes = [
            ("z [m]", idx::Z, 1.0),
            ("phi [deg]", idx::PHI, DEG),
            ("theta [deg]", idx::THETA, DEG),
            ("psi [deg]", idx::PSI, DEG),
        ];
        let ps = axes
            .iter()
            .enumerate()
            .map(|(k, (label, i, scale))| {
                let mut series: Vec<Series> = ["pd", "anfis", "c-eval"]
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
                    .collect();
                series.extend(band(runs.get("pd").map(|r| &r.flight), k, *i, *scale));
                Panel::new(
                    label.split(' ').next().unwrap_or(label),
                    "t [s]",
                    *label,
                    series,
                )
            })
            .collect::<Vec<_>>();
        out.push((
            format!("{}-states", case.name),
            panels(
                &format!("{}: z, phi, theta, psi against time", case.name),
                ps,
                2,
            ),
        ));
        let motors = ["pd", "anfis"]
            .iter()
            .filter_map(|n| runs.get(*n).map(|r| (n, r)))
            .map(|(n, r)| {
                Panel::new(
                    format!("{n}: motor commands"),
                    "t [s]",
                    "PWM [us]",
                    (0..4)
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
                )
            })
            .collect::<Vec<_>>();
        out.push((
            format!("{}-motors", case.name),
            panels(&format!("{}: motor commands", case.name), motors, 2),
        ));
    }
}

/// Each controller's worst envelope flight: z, φ, θ, ψ against time (up to the loss).
fn envelope_worst(out: &mut Vec<(String, Figure)>, o: &Outcome) {
    let axes = [
        ("z [m]", idx::Z, 1.0),
        ("phi [deg]", idx::PHI, DEG),
        ("theta [deg]", idx::THETA, DEG),
        ("psi [deg]", idx::PSI, DEG),
    ];
    for (name, w) in &o.verification.envelope.worst {
        let ps: Vec<Panel> = axes
            .iter()
            .map(|(label, i, scale)| {
                Panel::new(
                    label.split(' ').next().unwrap_or(label),
                    "t [s]",
                    *label,
                    vec![Series::line(
                        name.as_str(),
                        w.rows
                            .rows
                            .iter()
                            .map(|r| (r.t, r.state[*i] * scale))
                            .collect(),
                    )],
                )
            })
            .collect();
        let fate = w
            .rows
            .lost
            .as_ref()
            .map_or_else(|| "not lost".into(), |l| format!("lost: {l}"));
        out.push((
            format!("envelope-worst-{name}"),
            panels(
                &format!("{name}: worst envelope flight {} ({fate})", w.flight.name),
                ps,
                2,
            ),
        ));
    }
}

fn mfs(out: &mut Vec<(String, Figure)>, name: &str, initial: &Fis, trained: &Fis) {
    out.push((
        format!("{name}-mfs"),
        super::model::plotmf(name, Some(initial), trained, units(name)),
    ));
}

fn surface(out: &mut Vec<(String, Figure)>, name: &str, fis: &Fis) {
    if fis.n_inputs() != 2 {
        return;
    }
    let n = 41;
    let Some(surface) = anfis::fis::gensurf(fis, n) else {
        return;
    };
    // The wrong-slope points by the report's one rule (crate::surface).
    let mut slopes = crate::surface::Slopes::new(fis, n);
    let (xs, ys) = (&surface.xs, &surface.ys);
    let wrong: Vec<bool> = ys
        .iter()
        .flat_map(|&y| xs.iter().map(move |&x| [x, y]))
        .map(|x| {
            let (ge, gd) = slopes.at(x);
            !(ge && gd)
        })
        .collect();
    let title = format!("{name}: control surface {}(e, de)", fis.output().name);
    let unit = |k: usize| units(name).map(|u| u[k]);
    let labels = [
        labelled(&fis.inputs[0].name, unit(0)),
        labelled(&fis.inputs[1].name, unit(1)),
        labelled(&fis.output().name, unit(2)),
    ];
    let what = "wrong slope, ∂U/∂e < 0 or ∂U/∂ė < 0";
    out.extend(super::model::views(
        name,
        title,
        labels,
        surface,
        Some((wrong, what)),
    ));
}

/// The thesis's two root-locus figures: the uncompensated loops K·b/s² and the loops
/// with their PD, K from 1e-3 to 1e3 (the designed loop at K = 1 marked by its poles).
pub fn root_loci(d: &DesignReport) -> Vec<(String, Figure)> {
    let mut out = Vec::new();
    for (file, title, with_pd) in [
        (
            "root-locus-open",
            "Root locus of the open-loop transfer functions K·b/s² (K from 0.001 to 10)",
            false,
        ),
        (
            "root-locus-pd",
            "Root locus of the PD-controlled loops K·C(s)·b/s² (K from 0.001 to 10; dots: K = 1)",
            true,
        ),
    ] {
        // (all poles, the poles within 2/s of the origin).
        let mut views = [Vec::new(), Vec::new()];
        for (k, (axis, l)) in anfis::Axis::ALL.iter().zip(d.loops.all()).enumerate() {
            let g = PdGains {
                kp: l.kp,
                kd: l.kd,
                n: l.n,
                integral: None,
            };
            let Ok(locus) = root_locus(l.plant_gain, with_pd.then_some(&g), [-3.0, 1.0], 241)
            else {
                continue;
            };
            for (v, near) in views.iter_mut().zip([false, true]) {
                let keep = |p: &[f64; 2]| !near || (p[0].abs() <= 2.0 && p[1].abs() <= 2.0);
                for (i, br) in locus.branches.iter().enumerate() {
                    v.push(Series {
                        color: Some(k),
                        legend: i == 0,
                        ..Series::line(
                            axis.name(),
                            br.iter()
                                .filter(|p| keep(p))
                                .map(|p| (p[0], p[1]))
                                .collect(),
                        )
                    });
                }
                if with_pd {
                    v.push(Series {
                        color: Some(k),
                        legend: false,
                        markers: true,
                        ..Series::line(
                            format!("{axis} poles"),
                            locus
                                .design_poles
                                .iter()
                                .filter(|p| keep(p))
                                .map(|p| (p[0], p[1]))
                                .collect(),
                        )
                    });
                }
            }
        }
        let [all, near] = views;
        let panel = |title: &str, series| {
            Panel::new(title, "real axis [1/s]", "imaginary axis [1/s]", series)
        };
        let ps = vec![panel("all poles", all), panel("near the origin", near)];
        out.push((file.to_string(), panels(title, ps, 2)));
    }
    out
}

/// The open-loop experiment under both readings (x, y, z and the Euler angles).
pub fn open_loop(flights: &[(f64, Flight)]) -> Vec<(String, Figure)> {
    flights
        .iter()
        .map(|(stage, f)| {
            let panel = |title: &str, unit: &str, cols: [(usize, &str); 3], scale: f64| {
                Panel::new(
                    title,
                    "t [s]",
                    unit,
                    cols.iter()
                        .map(|(i, n)| {
                            Series::line(
                                *n,
                                f.rows.iter().map(|r| (r.t, r.state[*i] * scale)).collect(),
                            )
                        })
                        .collect(),
                )
            };
            let ps = vec![
                panel(
                    "position",
                    "[m]",
                    [(idx::X, "x"), (idx::Y, "y"), (idx::Z, "z")],
                    1.0,
                ),
                panel(
                    "Euler angles",
                    "[deg]",
                    [(idx::PHI, "phi"), (idx::THETA, "theta"), (idx::PSI, "psi")],
                    DEG,
                ),
            ];
            let name = if *stage == anfis_flight::quad::openloop::THESIS_STAGE_LENGTH {
                "open-loop-2s"
            } else {
                "open-loop-0.5s"
            };
            (
                name.to_string(),
                panels(&format!("Open loop, {stage} s stages"), ps, 2),
            )
        })
        .collect()
}
