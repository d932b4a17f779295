//! Autopilot glue around generated evaluators: an ArduPilot `AC_CustomControl` backend
//! (`AC_CustomControl_Anfis.h/.cpp`) and a PX4 out-of-tree module (`AnfisAttControl`,
//! `CMakeLists.txt`, `Kconfig`, `module.yaml`), each with its README. The glue only lays out what it is
//! given — the evaluators' names, the training's derivative filter and the full-scale
//! torques the caller computes from the airframe; it knows nothing about quadcopters.

use askama::Template;

use crate::emit::DerivativeForm;
use crate::CodegenError;

/// One axis of the attitude glue.
#[derive(Debug, Clone, PartialEq)]
pub struct GlueAxis {
    /// `roll`, `pitch` or `yaw`.
    pub axis: String,
    /// Base name of its generated C evaluator (`<evaluator>_eval`).
    pub evaluator: String,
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
    axes: Vec<GlueAxis>,
    filter_n: String,
    derivative: &'static str,
    zoh: bool,
    gain_expr: &'static str,
    zero_init: bool,
    tmax_rp: String,
    tmax_y: String,
    /// The same values as plain numbers, for the README.
    filter_n_text: String,
    tmax_rp_text: String,
    tmax_y_text: String,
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
        ("README.md".into(), Readme { m: &v }.render()?),
    ])
}

/// The PX4 module's files: (name, contents).
pub fn px4(spec: &GlueSpec) -> Result<Vec<(String, String)>, CodegenError> {
    let v = view(spec)?;
    Ok(vec![
        ("AnfisAttControl.hpp".into(), Px4Hpp { m: &v }.render()?),
        ("AnfisAttControl.cpp".into(), Px4Cpp { m: &v }.render()?),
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
    let v = View {
        header: spec
            .header
            .iter()
            .map(|l| crate::names::comment_text(l))
            .collect(),
        axes: spec.axes.to_vec(),
        filter_n: cxx_float(spec.filter_n, "the filter's N")?,
        derivative: spec.derivative.name(),
        zoh: spec.derivative == DerivativeForm::Zoh,
        gain_expr: match spec.derivative {
            DerivativeForm::Tustin => "ANFIS_FILTER_N / (1.0f + ANFIS_FILTER_N * dt * 0.5f)",
            DerivativeForm::BackwardEuler => "ANFIS_FILTER_N / (1.0f + ANFIS_FILTER_N * dt)",
            DerivativeForm::ForwardEuler | DerivativeForm::Zoh => "ANFIS_FILTER_N",
        },
        zero_init: spec.zero_init,
        tmax_rp: cxx_float(spec.tmax_rp, "the roll/pitch full-scale torque")?,
        tmax_y: cxx_float(spec.tmax_y, "the yaw full-scale torque")?,
        filter_n_text: format!("{:?}", spec.filter_n as f32),
        tmax_rp_text: format!("{:.4}", spec.tmax_rp),
        tmax_y_text: format!("{:.4}", spec.tmax_y),
    };
    Ok(v)
}
