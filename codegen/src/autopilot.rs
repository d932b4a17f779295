//! Autopilot glue around generated evaluators: an ArduPilot `AC_CustomControl` backend
//! (`AC_CustomControl_Anfis.h/.cpp`) and a PX4 out-of-tree module (`AnfisAttControl`,
//! `CMakeLists.txt`, `Kconfig`, `module.yaml`), each with its README. The glue only lays out what it is
//! given — the evaluators' names, the training's derivative filter and the full-scale
//! torques the caller computes from the airframe; it knows nothing about quadcopters.

use askama::Template;

use crate::emit::DerivativeForm;
use crate::CodegenError;

/// A body axis of the attitude glue (FRD).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BodyAxis {
    /// About x.
    Roll,
    /// About y.
    Pitch,
    /// About z.
    Yaw,
}

impl BodyAxis {
    /// Roll, pitch, yaw.
    pub const ALL: [BodyAxis; 3] = [BodyAxis::Roll, BodyAxis::Pitch, BodyAxis::Yaw];

    /// `roll`, `pitch`, `yaw`.
    pub fn name(self) -> &'static str {
        match self {
            BodyAxis::Roll => "roll",
            BodyAxis::Pitch => "pitch",
            BodyAxis::Yaw => "yaw",
        }
    }
}

/// One axis of the attitude glue.
#[derive(Debug, Clone, PartialEq)]
pub struct GlueAxis {
    /// Which.
    pub axis: BodyAxis,
    /// Base name of its generated C evaluator (`<evaluator>_eval`).
    pub evaluator: String,
}

/// An axis as the templates show it.
#[derive(Debug, Clone, PartialEq)]
struct AxisView {
    axis: &'static str,
    evaluator: String,
}

/// One tunable parameter of the glue: the one table both autopilots' parameter
/// definitions and both READMEs are rendered from (ArduPilot `CC<n>_<KEY>`, PX4
/// `ANFIS_<KEY>`).
struct ParamView {
    key: &'static str,
    member: &'static str,
    short: &'static str,
    long: String,
    /// C++ literal (`1.0f`, `0`).
    default_c: String,
    /// Plain number for YAML and Markdown.
    default_text: String,
    /// ArduPilot's `@Range`.
    range: Option<String>,
    min: String,
    max: Option<String>,
    decimal: u8,
    unit_ardupilot: Option<&'static str>,
    unit_px4: Option<&'static str>,
    values_ardupilot: Option<String>,
    values_px4: Option<Vec<(u8, &'static str)>>,
    ardupilot_type: &'static str,
    px4_type: &'static str,
}

/// The `DMODE` choices.
const DMODES: [(u8, &str); 2] = [
    (0, "Filtered error derivative (as trained)"),
    (1, "Negative body rate"),
];

#[allow(clippy::too_many_arguments)]
fn float_param(
    key: &'static str,
    member: &'static str,
    short: &'static str,
    long: String,
    default: f32,
    min: f32,
    max: Option<f32>,
    torque: bool,
) -> ParamView {
    let text = |v: f32| format!("{v:?}");
    ParamView {
        key,
        member,
        short,
        long,
        default_c: crate::c::cfloat(default),
        default_text: if torque {
            format!("{default:.4}")
        } else {
            text(default)
        },
        range: max.map(|x| {
            format!(
                "{} {}",
                text(min).trim_end_matches(".0"),
                text(x).trim_end_matches(".0")
            )
        }),
        min: text(min),
        max: max.map(text),
        decimal: if torque { 4 } else { 3 },
        unit_ardupilot: torque.then_some("N.m"),
        unit_px4: torque.then_some("Nm"),
        values_ardupilot: None,
        values_px4: None,
        ardupilot_type: "AP_Float",
        px4_type: "ParamFloat",
    }
}

/// The parameter table for full-scale torques `tmax_rp`, `tmax_y`.
fn params(tmax_rp: f32, tmax_y: f32) -> Vec<ParamView> {
    let airframe = |what: &str| {
        format!(
            "{what} torque (N m) that maps to 1; default {} of the model's airframe",
            if what == "Yaw" {
                "2*C_D*w_max^2"
            } else {
                "2*l*C_T*w_max^2"
            }
        )
    };
    vec![
        float_param(
            "IN_SCALE",
            "in_scale",
            "Attitude error scale",
            "Multiplies the attitude error (rad) before the model".into(),
            1.0,
            0.0,
            Some(10.0),
            false,
        ),
        float_param(
            "RATE_SCALE",
            "rate_scale",
            "Error derivative scale",
            "Multiplies the error derivative (rad/s) before the model".into(),
            1.0,
            0.0,
            Some(10.0),
            false,
        ),
        float_param(
            "OUT_GAIN",
            "out_gain",
            "Output gain",
            "Multiplies the normalized torque".into(),
            1.0,
            0.0,
            Some(2.0),
            false,
        ),
        float_param(
            "CLAMP",
            "clamp",
            "Output clamp",
            "Largest magnitude of the normalized torque command".into(),
            1.0,
            0.0,
            Some(1.0),
            false,
        ),
        float_param(
            "TMAX_RP",
            "tmax_rp",
            "Roll/pitch full-scale torque",
            airframe("Roll and pitch"),
            tmax_rp,
            0.0001,
            None,
            true,
        ),
        float_param(
            "TMAX_Y",
            "tmax_y",
            "Yaw full-scale torque",
            airframe("Yaw"),
            tmax_y,
            0.0001,
            None,
            true,
        ),
        ParamView {
            key: "DMODE",
            member: "dmode",
            short: "Derivative input",
            long: "What the model's second input is".into(),
            default_c: "0".into(),
            default_text: "0".into(),
            range: None,
            min: "0".into(),
            max: Some("1".into()),
            decimal: 0,
            unit_ardupilot: None,
            unit_px4: None,
            values_ardupilot: Some(
                DMODES
                    .iter()
                    .map(|(k, v)| format!("{k}:{v}"))
                    .collect::<Vec<_>>()
                    .join(","),
            ),
            values_px4: Some(DMODES.to_vec()),
            ardupilot_type: "AP_Int8",
            px4_type: "ParamInt",
        },
    ]
}

/// What the autopilot glue needs.
#[derive(Debug, Clone, PartialEq)]
pub struct GlueSpec {
    /// Roll, pitch, yaw, in that order.
    pub axes: [GlueAxis; 3],
    /// Derivative-filter coefficient N (1/s) the models were trained with.
    pub filter_n: f64,
    /// Its discretization (applied at the autopilot's loop period).
    pub derivative: DerivativeForm,
    /// The filter starts at 0 (else at the first error).
    pub zero_init: bool,
    /// Roll/pitch torque that maps to a mixer input of 1 (N m).
    pub tmax_rp: f64,
    /// Yaw torque that maps to 1 (N m).
    pub tmax_y: f64,
    /// Header comment lines (escaped here).
    pub header: Vec<String>,
}

struct View {
    header: Vec<String>,
    axes: Vec<AxisView>,
    params: Vec<ParamView>,
    filter_n: String,
    derivative: &'static str,
    zoh: bool,
    gain_expr: &'static str,
    zero_init: bool,
    /// The same values as plain numbers, for the README.
    filter_n_text: String,
    tmax_rp_text: String,
    tmax_y_text: String,
}

#[derive(Template)]
#[template(path = "autopilot_axis_step.tmpl", escape = "none")]
struct AxisStep<'a> {
    m: &'a View,
}

#[derive(Template)]
#[template(path = "ardupilot_backend_h.tmpl", escape = "none")]
struct BackendH<'a> {
    m: &'a View,
}

#[derive(Template)]
#[template(path = "ardupilot_backend_cpp.tmpl", escape = "none")]
struct BackendCpp<'a> {
    m: &'a View,
}

#[derive(Template)]
#[template(path = "ardupilot_readme.tmpl", escape = "none")]
struct Readme<'a> {
    m: &'a View,
}

#[derive(Template)]
#[template(path = "px4_module_hpp.tmpl", escape = "none")]
struct Px4Hpp<'a> {
    m: &'a View,
}

#[derive(Template)]
#[template(path = "px4_module_cpp.tmpl", escape = "none")]
struct Px4Cpp<'a> {
    m: &'a View,
}

#[derive(Template)]
#[template(path = "px4_cmake.tmpl", escape = "none")]
struct Px4Cmake<'a> {
    m: &'a View,
}

#[derive(Template)]
#[template(path = "px4_kconfig.tmpl", escape = "none")]
struct Px4Kconfig;

#[derive(Template)]
#[template(path = "px4_module_yaml.tmpl", escape = "none")]
struct Px4Yaml<'a> {
    m: &'a View,
}

#[derive(Template)]
#[template(path = "px4_readme.tmpl", escape = "none")]
struct Px4Readme<'a> {
    m: &'a View,
}

/// A float constant for C++ (`f` suffix; `-fsingle-precision-constant` would make it
/// single anyway) that round-trips through f32.
fn cxx_float(v: f64, what: &str) -> Result<String, CodegenError> {
    let f = v as f32;
    if !(f.is_finite() && f > 0.0) {
        return Err(CodegenError::Unsupported(format!(
            "{what} must be a finite number > 0 in single precision, got {v}"
        )));
    }
    Ok(crate::c::cfloat(f))
}

/// The ArduPilot backend's files: (name, contents).
pub fn ardupilot(spec: &GlueSpec) -> Result<Vec<(String, String)>, CodegenError> {
    let v = view(spec)?;
    Ok(vec![
        (
            "AC_CustomControl_Anfis.h".into(),
            BackendH { m: &v }.render()?,
        ),
        (
            "AC_CustomControl_Anfis.cpp".into(),
            BackendCpp { m: &v }.render()?,
        ),
        ("anfis_axis_step.h".into(), AxisStep { m: &v }.render()?),
        ("README.md".into(), Readme { m: &v }.render()?),
    ])
}

/// The PX4 module's files: (name, contents).
pub fn px4(spec: &GlueSpec) -> Result<Vec<(String, String)>, CodegenError> {
    let v = view(spec)?;
    Ok(vec![
        ("AnfisAttControl.hpp".into(), Px4Hpp { m: &v }.render()?),
        ("AnfisAttControl.cpp".into(), Px4Cpp { m: &v }.render()?),
        ("anfis_axis_step.h".into(), AxisStep { m: &v }.render()?),
        ("CMakeLists.txt".into(), Px4Cmake { m: &v }.render()?),
        ("Kconfig".into(), Px4Kconfig.render()?),
        ("module.yaml".into(), Px4Yaml { m: &v }.render()?),
        ("README.md".into(), Px4Readme { m: &v }.render()?),
    ])
}

fn view(spec: &GlueSpec) -> Result<View, CodegenError> {
    for a in &spec.axes {
        crate::names::check_name(&a.evaluator)?;
    }
    cxx_float(spec.tmax_rp, "the roll/pitch full-scale torque")?;
    cxx_float(spec.tmax_y, "the yaw full-scale torque")?;
    let v = View {
        header: spec
            .header
            .iter()
            .map(|l| crate::names::comment_text(l))
            .collect(),
        axes: spec
            .axes
            .iter()
            .map(|a| AxisView {
                axis: a.axis.name(),
                evaluator: a.evaluator.clone(),
            })
            .collect(),
        params: params(spec.tmax_rp as f32, spec.tmax_y as f32),
        filter_n: cxx_float(spec.filter_n, "the filter's N")?,
        derivative: spec.derivative.name(),
        zoh: spec.derivative == DerivativeForm::Zoh,
        gain_expr: match spec.derivative {
            DerivativeForm::Tustin => "ANFIS_FILTER_N / (1.0f + ANFIS_FILTER_N * dt * 0.5f)",
            DerivativeForm::BackwardEuler => "ANFIS_FILTER_N / (1.0f + ANFIS_FILTER_N * dt)",
            DerivativeForm::ForwardEuler | DerivativeForm::Zoh => "ANFIS_FILTER_N",
        },
        zero_init: spec.zero_init,
        filter_n_text: format!("{:?}", spec.filter_n as f32),
        tmax_rp_text: format!("{:.4}", spec.tmax_rp),
        tmax_y_text: format!("{:.4}", spec.tmax_y),
    };
    Ok(v)
}
