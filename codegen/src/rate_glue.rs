//! `codegen --target px4 --loop rate`: a PX4 out-of-tree module (`AnfisRateControl`) that
//! replaces the multicopter rate controller's PID per body axis with a generated ANFIS
//! evaluator and PX4's integrator beside it (or, for an axis without one, the PID in PX4's
//! form). The glue lays out what it is given — the evaluators' names, each axis's fixed
//! law and the parameters' defaults; it knows nothing about how they were tuned.

use askama::Template;

use crate::CodegenError;

/// One axis's law.
#[derive(Debug, Clone, PartialEq)]
pub enum RateLaw {
    /// A generated evaluator `<name>_eval` on (e, de).
    Anfis {
        /// Its base name.
        evaluator: String,
    },
    /// PX4's PID: K·P on e, K·D on the filtered rate derivative.
    Pid {
        /// K·P.
        p: f64,
        /// K·D.
        d: f64,
    },
}

/// One body axis of the rate module.
#[derive(Debug, Clone, PartialEq)]
pub struct RateGlueAxis {
    /// The law.
    pub law: RateLaw,
    /// Integral gain (the default of `ANFR_<R|P|Y>_KI`).
    pub ki: f64,
    /// Integrator limit.
    pub int_lim: f64,
    /// Feed-forward of the setpoint.
    pub ff: f64,
    /// Output low-pass cut-off [Hz] (0: none).
    pub out_cutoff_hz: f64,
}

/// What the rate module needs: roll, pitch, yaw.
#[derive(Debug, Clone, PartialEq)]
pub struct RateGlueSpec {
    /// Roll, pitch, yaw.
    pub axes: [RateGlueAxis; 3],
    /// Header comment lines (escaped here).
    pub header: Vec<String>,
}

struct AxisView {
    axis: &'static str,
    kind: String,
    evaluator: Option<String>,
    p: String,
    d: String,
    ff: String,
    out_cutoff_hz: String,
}

struct ParamView {
    key: &'static str,
    member: &'static str,
    short: &'static str,
    long: String,
    px4_type: &'static str,
    int: bool,
    default_text: String,
    min: &'static str,
    max: &'static str,
}

struct View {
    header: Vec<String>,
    axes: Vec<AxisView>,
    params: Vec<ParamView>,
    first_dt: &'static str,
    i_factor_rate: String,
    two_pi: String,
}

#[derive(Template)]
#[template(path = "px4_rate_step.tmpl", escape = "none")]
struct Step<'a> {
    m: &'a View,
}

#[derive(Template)]
#[template(path = "px4_rate_hpp.tmpl", escape = "none")]
struct Hpp<'a> {
    m: &'a View,
}

#[derive(Template)]
#[template(path = "px4_rate_cpp.tmpl", escape = "none")]
struct Cpp<'a> {
    m: &'a View,
}

#[derive(Template)]
#[template(path = "px4_rate_cmake.tmpl", escape = "none")]
struct Cmake<'a> {
    m: &'a View,
}

#[derive(Template)]
#[template(path = "px4_rate_kconfig.tmpl", escape = "none")]
struct Kconfig;

#[derive(Template)]
#[template(path = "px4_rate_yaml.tmpl", escape = "none")]
struct Yaml<'a> {
    m: &'a View,
}

#[derive(Template)]
#[template(path = "px4_rate_readme.tmpl", escape = "none")]
struct Readme<'a> {
    m: &'a View,
}

/// A C float constant of `v`, which must be finite and ≥ 0 in single precision.
fn nonneg(v: f64, what: &str) -> Result<String, CodegenError> {
    let f = v as f32;
    if !(f.is_finite() && f >= 0.0) {
        return Err(CodegenError::Unsupported(format!(
            "{what} must be a finite number >= 0 in single precision, got {v}"
        )));
    }
    Ok(crate::c::cfloat(f))
}

/// A C float constant of a finite `v`.
fn finite(v: f64, what: &str) -> Result<String, CodegenError> {
    let f = v as f32;
    if !f.is_finite() {
        return Err(CodegenError::Unsupported(format!(
            "{what} must be finite in single precision, got {v}"
        )));
    }
    Ok(crate::c::cfloat(f))
}

fn text(v: f64) -> String {
    format!("{:?}", v as f32)
}

fn float_param(
    key: &'static str,
    member: &'static str,
    short: &'static str,
    long: &str,
    default: f64,
    max: &'static str,
) -> ParamView {
    ParamView {
        key,
        member,
        short,
        long: long.into(),
        px4_type: "ParamFloat",
        int: false,
        default_text: text(default),
        min: "0.0",
        max,
    }
}

fn params(a: &[RateGlueAxis; 3]) -> Vec<ParamView> {
    vec![
        ParamView {
            key: "EN",
            member: "en",
            short: "Enable",
            long: "1: publish vehicle_torque_setpoint from this module; 0: publish nothing and hold every state at zero".into(),
            px4_type: "ParamInt",
            int: true,
            default_text: "0".into(),
            min: "0",
            max: "1",
        },
        float_param("LIM_RP", "lim_rp", "Roll/pitch output limit", "Largest magnitude of the normalized roll and pitch torque", 1.0, "1.0"),
        float_param("LIM_Y", "lim_y", "Yaw output limit", "Largest magnitude of the normalized yaw torque", 1.0, "1.0"),
        float_param("R_KI", "r_ki", "Roll integral gain", "Roll rate integral gain (as tuned)", a[0].ki, "10.0"),
        float_param("P_KI", "p_ki", "Pitch integral gain", "Pitch rate integral gain (as tuned)", a[1].ki, "10.0"),
        float_param("Y_KI", "y_ki", "Yaw integral gain", "Yaw rate integral gain (as tuned)", a[2].ki, "10.0"),
        float_param("ILIM_RP", "ilim_rp", "Roll/pitch integrator limit", "Roll and pitch integrator limit (the vehicle's MC_RR_INT_LIM)", a[0].int_lim, "1.0"),
        float_param("ILIM_Y", "ilim_y", "Yaw integrator limit", "Yaw integrator limit (the vehicle's MC_YR_INT_LIM)", a[2].int_lim, "1.0"),
    ]
}

fn view(spec: &RateGlueSpec) -> Result<View, CodegenError> {
    let names = ["roll", "pitch", "yaw"];
    let mut axes = Vec::new();
    for (a, name) in spec.axes.iter().zip(names) {
        nonneg(a.ki, "an integral gain")?;
        nonneg(a.int_lim, "an integrator limit")?;
        let (kind, evaluator, p, d) = match &a.law {
            RateLaw::Anfis { evaluator } => {
                crate::names::check_name(evaluator)?;
                (
                    format!("ANFIS `{evaluator}` + integrator"),
                    Some(evaluator.clone()),
                    "0.0f".into(),
                    "0.0f".into(),
                )
            }
            RateLaw::Pid { p, d } => (
                format!("PID P {} D {}", text(*p), text(*d)),
                None,
                finite(*p, "a P gain")?,
                finite(*d, "a D gain")?,
            ),
        };
        axes.push(AxisView {
            axis: name,
            kind,
            evaluator,
            p,
            d,
            ff: finite(a.ff, "a feed-forward gain")?,
            out_cutoff_hz: nonneg(a.out_cutoff_hz, "an output cut-off")?,
        });
    }
    Ok(View {
        header: spec
            .header
            .iter()
            .map(|l| crate::names::comment_text(l))
            .collect(),
        axes,
        params: params(&spec.axes),
        first_dt: "0.00125f",
        i_factor_rate: crate::c::cfloat(400f32.to_radians()),
        two_pi: crate::c::cfloat(std::f32::consts::TAU),
    })
}

/// The rate module's files: (name, contents).
pub fn px4_rate(spec: &RateGlueSpec) -> Result<Vec<(String, String)>, CodegenError> {
    let v = view(spec)?;
    Ok(vec![
        ("AnfisRateControl.hpp".into(), Hpp { m: &v }.render()?),
        ("AnfisRateControl.cpp".into(), Cpp { m: &v }.render()?),
        ("anfis_rate_step.h".into(), Step { m: &v }.render()?),
        ("CMakeLists.txt".into(), Cmake { m: &v }.render()?),
        ("Kconfig".into(), Kconfig.render()?),
        ("module.yaml".into(), Yaml { m: &v }.render()?),
        ("README.md".into(), Readme { m: &v }.render()?),
    ])
}
