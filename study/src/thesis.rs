//! The thesis's checkable claims, claim by claim, against what this reproduction measures
//! (`"thesis_fidelity"`), and the closed-loop figures under each documented reading of the
//! thesis's Simulink PD (`"readings"`).
//!
//! Tolerances: printed table values must match to their last printed digit (or the
//! stated rounding); values the text gives as "about"/"approximately" or that are read
//! off a figure get a looser, stated tolerance. A claim that is not met carries one line
//! on why.

use std::collections::BTreeMap;

use anfis_flight::control::{Derivative, FilterInit, Filtering, LoopInits, PdController, PdSet};
use anfis_flight::design::{design, LoopChoice};
use anfis_flight::identify::Bifilar;
use anfis_flight::metrics::FlightMetrics;
use anfis_flight::quad::openloop::{SignalGenerator, THESIS_STAGE_LENGTH};
use anfis_flight::quad::{idx, simulate, Flight, Plant, PlantParams, SimConfig};
use serde::Serialize;

use crate::cases::{thesis_cases, Case};
use crate::flight::{fly, CaseRun};

/// A figure: a number in the row's unit, or a statement.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Figure {
    /// A number.
    Number(f64),
    /// A statement ("no obvious improvement").
    Text(String),
}

/// One claim of the thesis.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FidelityRow {
    /// Where the thesis makes it.
    pub section: String,
    /// What it claims.
    pub claim: String,
    /// The thesis's figure.
    pub thesis: Figure,
    /// Ours.
    pub measured: Figure,
    /// |measured − thesis| allowed, in `unit` (`null` for statements).
    pub tolerance: Option<f64>,
    /// Unit of the numbers.
    pub unit: String,
    /// Within tolerance (or the statement holds).
    pub met: bool,
    /// Why not, when not met.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub why: Option<String>,
}

struct Table(Vec<FidelityRow>, String);

impl Table {
    /// Sets the section of the rows that follow.
    fn at(&mut self, section: &str) -> &mut Self {
        self.1 = section.to_string();
        self
    }

    fn num(&mut self, claim: &str, thesis: f64, measured: f64, tol: f64, unit: &str, why: &str) {
        let met = measured.is_finite() && (measured - thesis).abs() <= tol;
        self.0.push(FidelityRow {
            section: self.1.clone(),
            claim: claim.into(),
            thesis: Figure::Number(thesis),
            measured: Figure::Number(measured),
            tolerance: Some(tol),
            unit: unit.into(),
            met,
            why: (!met).then(|| why.to_string()),
        });
    }

    fn text(
        &mut self,
        section: &str,
        claim: &str,
        thesis: &str,
        measured: String,
        met: bool,
        why: &str,
    ) {
        self.0.push(FidelityRow {
            section: section.into(),
            claim: claim.into(),
            thesis: Figure::Text(thesis.into()),
            measured: Figure::Text(measured),
            tolerance: None,
            unit: String::new(),
            met,
            why: (!met).then(|| why.to_string()),
        });
    }
}

const DEG: f64 = 180.0 / std::f64::consts::PI;

fn at(f: &Flight, t: f64) -> &[f64; anfis_flight::quad::NX] {
    let k = f
        .rows
        .iter()
        .position(|r| r.t >= t - 1e-9)
        .unwrap_or(f.rows.len().saturating_sub(1));
    &f.rows[k].state
}

fn settle(m: &FlightMetrics, axis: usize) -> f64 {
    m.axes()[axis].settling_time
}

fn open_loop(plant: &Plant, stage: f64) -> anfis::Result<Flight> {
    // No controller, no setpoint: the model's domain alone judges the flight.
    let cfg = SimConfig {
        duration: 4.0 * stage,
        z_setpoint: None,
        ..SimConfig::default()
    };
    let mut g = SignalGenerator {
        hover_rpm: plant.hover_rpm(),
        stage_length: stage,
    };
    simulate(plant, &cfg, &[0.0; anfis_flight::quad::NX], &mut g)
}

/// The open-loop flights of both readings: (stage length, flight).
pub fn open_loop_flights(plant: &Plant) -> anfis::Result<Vec<(f64, Flight)>> {
    [THESIS_STAGE_LENGTH, 0.5]
        .into_iter()
        .map(|s| Ok((s, open_loop(plant, s)?)))
        .collect()
}

/// The claim-by-claim table. `flights` are the thesis cases' runs by controller (`pd` =
/// the thesis PD, `anfis`), as verify flew them.
pub fn fidelity(
    plant: &Plant,
    flights: &[BTreeMap<String, CaseRun>],
) -> anfis::Result<Vec<FidelityRow>> {
    let mut t = Table(Vec::new(), String::new());
    let th = PlantParams::default();
    let p = plant.params();
    let sec = "Table \"Parameter values for simulation\"";
    for (claim, thesis, ours, unit) in [
        ("mass m", th.mass, p.mass, "kg"),
        ("gravity g", th.gravity, p.gravity, "m/s²"),
        ("arm length l", th.arm_length, p.arm_length, "m"),
        ("Ixx", th.ixx, p.ixx, "kg·m²"),
        ("Iyy", th.iyy, p.iyy, "kg·m²"),
        ("Izz", th.izz, p.izz, "kg·m²"),
        (
            "thrust coefficient C_T",
            th.thrust_coeff,
            p.thrust_coeff,
            "N/rpm²",
        ),
        (
            "torque coefficient C_D",
            th.drag_coeff,
            p.drag_coeff,
            "N·m/rpm²",
        ),
    ] {
        t.at(sec)
            .num(claim, thesis, ours, 0.0, unit, "the plant file changes it");
    }
    t.at("Appendix \"Arm length\"").num("arm length measured with a meter (\"22 cm\")", 0.22, p.arm_length, 0.005, "m", "the thesis is inconsistent: its appendix measures 22 cm, its parameter table (which the model uses) says 0.21 m");
    // ω_e = √(m·g/(4·C_T)) (thesis eq. "we").
    t.at("Linearization, hover speed ω_e").num(
        "ω_e = 6657.5 rpm",
        6657.5,
        plant.hover_rpm(),
        0.5,
        "rpm",
        "a different plant",
    );

    let d = design(plant, &PdSet::THESIS, &[LoopChoice::Given; 4])?;
    let z = &d.loops.z;
    let sec = "Table \"Step response characteristics of the PD controllers\" (z loop)";
    t.at(sec)
        .num("rise time 1.53 s", 1.53, z.rise_time, 0.005, "s", "");
    t.at(sec).num(
        "settling time 12 s (printed to the second)",
        12.0,
        z.settling_time,
        0.5,
        "s",
        "",
    );
    t.at(sec)
        .num("overshoot 12.5 %", 12.5, z.overshoot_pct, 0.05, "%", "");
    t.at(sec).num("peak 1.12", 1.12, z.peak, 0.005, "", "");
    for (name, l) in [("θ", &d.loops.theta), ("ψ", &d.loops.psi)] {
        t.at(sec).num( &format!("the same figures for the {name} loop: overshoot 12.5 %"), 12.5, l.overshoot_pct, 0.05, "%", "the thesis designed every attitude loop with Ixx; with the plant's Iyy and Izz the θ and ψ loops differ");
    }

    for (stage, f) in open_loop_flights(plant)? {
        let sec = if stage == THESIS_STAGE_LENGTH {
            "Open loop, printed equations (2-s stages, sin πt)".to_string()
        } else {
            "Open loop, the text's 0.5-s stages (sin 4πt)".to_string()
        };
        let why = if stage == THESIS_STAGE_LENGTH {
            "the text describes 0.5-s stages that its printed 2-s equations do not produce; under those the vehicle climbs and tips over"
        } else {
            "read off the text's narrative"
        };
        let s = |k: f64| at(&f, k * stage);
        t.at(&sec).num(
            "z after the first stage ≈ 0.3 m",
            0.3,
            s(1.0)[idx::Z],
            0.05,
            "m",
            why,
        );
        t.at(&sec).num(
            "φ after the roll stage ≈ 12°",
            12.0,
            s(2.0)[idx::PHI] * DEG,
            2.0,
            "deg",
            why,
        );
        t.at(&sec).num(
            "y after the roll stage ≈ −0.1 m",
            -0.1,
            s(2.0)[idx::Y],
            0.05,
            "m",
            why,
        );
        t.at(&sec).num(
            "θ after the pitch stage ≈ 10°",
            10.0,
            s(3.0)[idx::THETA] * DEG,
            2.0,
            "deg",
            why,
        );
        t.at(&sec).num(
            "x after the pitch stage ≈ 0.1 m",
            0.1,
            s(3.0)[idx::X],
            0.05,
            "m",
            why,
        );
        t.at(&sec).num(
            "ψ after the yaw stage ≈ 10°",
            10.0,
            s(4.0)[idx::PSI] * DEG,
            2.0,
            "deg",
            why,
        );
    }

    let run = |case: usize, name: &str| flights.get(case).and_then(|r| r.get(name));
    if let Some(pd) = run(0, "pd") {
        let sec = "Closed-loop behaviour (z 2 m, φ θ ψ 15°), thesis PD";
        let m = &pd.metrics;
        for (k, name) in [(1, "φ"), (2, "θ"), (3, "ψ")] {
            t.at(sec).num(
                &format!("{name} reaches the desired value in about 12 s (2 % settling)"),
                12.0,
                settle(m, k),
                2.0,
                "s",
                "",
            );
        }
        t.at(sec).num( "z takes about 6 s to reach zero (2 % settling)", 6.0, settle(m, 0), 1.0, "s", "the z loop's dominant pole (≈ −0.32) needs about 12 s for the 2 % band, as the thesis's own step-response table says; \"6 s\" is read off its figure at a looser band");
        let end = pd.flight.rows.last().map(|r| r.state).unwrap_or_default();
        t.at(sec)
            .num("x settles at about 16 m", 16.0, end[idx::X], 2.4, "m", "");
        t.at(sec)
            .num("y settles at about −10 m", -10.0, end[idx::Y], 1.5, "m", "");
        let peak = pd
            .flight
            .rows
            .iter()
            .flat_map(|r| r.omega)
            .fold(0.0, f64::max);
        t.at(sec).num(
            "motor speeds peak at about 8000 rpm",
            8000.0,
            peak,
            1000.0,
            "rpm",
            "",
        );
        let steady = pd
            .flight
            .rows
            .last()
            .map_or(f64::NAN, |r| r.omega.iter().sum::<f64>() / 4.0);
        t.at(sec).num(
            "steady motor speed about 6600 rpm",
            6600.0,
            steady,
            100.0,
            "rpm",
            "",
        );
    }
    if let (Some(pd), Some(an)) = (run(1, "pd"), run(1, "anfis")) {
        let sec = "Case I (z 2 m, φ 30°, θ −30°, ψ 0°)";
        let (p, a) = (&pd.metrics, &an.metrics);
        t.at(sec).num(
            "PD altitude settling 14 s",
            14.0,
            settle(p, 0),
            1.0,
            "s",
            "",
        );
        t.at(sec)
            .num("PD φ settling 12 s", 12.0, settle(p, 1), 1.0, "s", "");
        t.at(sec).num( "PD altitude overshoot about 20 %", 20.0, p.z.overshoot_pct, 5.0, "%", "the faithful PD's altitude barely overshoots in this case; the thesis's 20 % is read off its figure, whose PD may differ (its text gives no realization)");
        t.at(sec).num( "PD φ overshoot about 3 %", 3.0, p.phi.overshoot_pct, 2.0, "%", "our φ loop overshoots like its linear design (12.5 %); the thesis's 3 % is read off a figure");
        t.at(sec).num(
            "ψ deviates to at most 3.7° (PD)",
            3.7,
            p.psi.max_abs_error * DEG,
            0.5,
            "deg",
            "",
        );
        t.at(sec).num( "ANFIS altitude settling 8 s", 8.0, settle(a, 0), 1.5, "s", "our ANFIS is trained on a different teacher (the sweep's PD variants), so its figures are its own");
        t.at(sec).num( "ANFIS φ settling 5 s", 5.0, settle(a, 1), 1.5, "s", "our ANFIS is trained on a different teacher (the sweep's PD variants), so its figures are its own");
        t.at(sec).num(
            "ANFIS altitude: no overshoot",
            0.0,
            a.z.overshoot_pct,
            1.0,
            "%",
            "our ANFIS overshoots a little",
        );
        t.at(sec).num(
            "ANFIS φ: no overshoot",
            0.0,
            a.phi.overshoot_pct,
            1.0,
            "%",
            "our ANFIS overshoots a little",
        );
        let red = 1.0 - settle(a, 2) / settle(p, 2);
        t.text(sec, "θ: no obvious improvement of ANFIS over PD", "no obvious improvement", format!("θ settling {:.2} s vs {:.2} s ({:+.0} %)", settle(a, 2), settle(p, 2), -100.0 * red), red.abs() < 0.25, "our ANFIS settles θ much faster than the PD too: it is trained on faster teachers than the thesis's");
    }
    if let (Some(pd), Some(an)) = (run(2, "pd"), run(2, "anfis")) {
        let sec = "Case II (z 0 m, φ 70°, θ −60°, ψ 20°)";
        let (p, a) = (&pd.metrics, &an.metrics);
        let both = p.z.settling_time.is_finite() && a.z.settling_time.is_finite();
        t.text(
            sec,
            "both controllers stabilize the altitude",
            "both stabilize",
            format!(
                "z settles at {:.2} s (PD), {:.2} s (ANFIS)",
                settle(p, 0),
                settle(a, 0)
            ),
            both,
            "one of them does not settle z within the 20 s flight",
        );
        t.text(sec, "the fuzzy controller has way less altitude overshoot (here: max |e_z| below half the PD's)", "way less overshoot", format!("max |e_z| {:.3} m (ANFIS) vs {:.3} m (PD)", a.z.max_abs_error, p.z.max_abs_error), a.z.max_abs_error < 0.5 * p.z.max_abs_error, "the ANFIS's altitude swing is not well below the PD's");
    }

    let b = Bifilar::thesis().inertias();
    let sec = "Appendix \"Moment of inertia\" (bifilar pendulum, I = m·g·T²·d²/(16π²·L))";
    for (name, id, table) in [
        ("Ixx", b.x.inertia, th.ixx),
        ("Iyy", b.y.inertia, th.iyy),
        ("Izz", b.z.inertia, th.izz),
    ] {
        t.at(sec).num( &format!("{name} from the timings = the parameter table's {table:e}"), table, id, 0.05 * table, "kg·m²", "the thesis is inconsistent: its own timings give an Izz 37 % above its parameter table");
    }
    Ok(t.0)
}

/// The closed-loop figures of the thesis cases under one reading of its PD.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Reading {
    /// Name, e.g. `tustin, z=error,phi=zero,theta=zero,psi=zero`.
    pub name: String,
    /// 15° case: x(20 s) [m].
    pub x_20: f64,
    /// 15° case: y(20 s) [m].
    pub y_20: f64,
    /// 15° case: the slowest attitude settling [s] (`null`: not settled).
    pub attitude_settling: Option<f64>,
    /// 15° case: peak motor speed [rpm].
    pub peak_rpm: f64,
    /// Case I: z settling [s].
    pub case1_z_settling: Option<f64>,
    /// Case I: φ settling [s].
    pub case1_phi_settling: Option<f64>,
    /// Case I: ψ peak [deg].
    pub case1_psi_peak_deg: f64,
    /// Case II: max |e_z| [m].
    pub case2_max_abs_ez: f64,
}

fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

/// The thesis PD flown under each documented reading of its Simulink model: trapezoidal
/// filter with the thesis preset (the default), with every filter starting at its error
/// or at 0, and the zero-order hold this project used before.
pub fn readings(plant: &Plant, sample_time: f64) -> anfis::Result<Vec<Reading>> {
    let sim = SimConfig {
        sample_time,
        ..SimConfig::default()
    };
    let variants = [
        (Derivative::Tustin, LoopInits::THESIS),
        (Derivative::Tustin, LoopInits::all(FilterInit::Error)),
        (Derivative::Tustin, LoopInits::all(FilterInit::Zero)),
        (Derivative::Zoh, LoopInits::all(FilterInit::Error)),
    ];
    let cases: Vec<Case> = thesis_cases();
    variants
        .iter()
        .map(|(derivative, init)| {
            let f = Filtering {
                sample_time,
                derivative: *derivative,
                init: *init,
            };
            let runs = cases
                .iter()
                .map(|c| {
                    fly(
                        plant,
                        &sim,
                        c,
                        &mut PdController::new(plant, &PdSet::THESIS, &f, [0.0; 4]),
                    )
                })
                .collect::<anfis::Result<Vec<CaseRun>>>()?;
            let end = runs[0]
                .flight
                .rows
                .last()
                .map(|r| r.state)
                .unwrap_or_default();
            let m0 = &runs[0].metrics;
            // The slowest of the three; `None` when one never settles.
            let att = [1, 2, 3]
                .map(|k| settle(m0, k))
                .into_iter()
                .try_fold(0.0f64, |m, s| s.is_finite().then(|| m.max(s)));
            Ok(Reading {
                name: format!("{}, {}", derivative.name(), init.describe()),
                x_20: end[idx::X],
                y_20: end[idx::Y],
                attitude_settling: att,
                peak_rpm: runs[0]
                    .flight
                    .rows
                    .iter()
                    .flat_map(|r| r.omega)
                    .fold(0.0, f64::max),
                case1_z_settling: finite(settle(&runs[1].metrics, 0)),
                case1_phi_settling: finite(settle(&runs[1].metrics, 1)),
                case1_psi_peak_deg: runs[1].metrics.psi.max_abs_error * DEG,
                case2_max_abs_ez: runs[2].metrics.z.max_abs_error,
            })
        })
        .collect()
}
