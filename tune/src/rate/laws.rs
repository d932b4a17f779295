//! The rate controllers tuned on an identified vehicle, and their search coordinates.
//!
//! * The PID is PX4's own ([`Px4Pid`]): tuning moves P, I, D (FF, the integrator limit
//!   and yaw's output filter stay the vehicle's). Coordinates ln(g/g₀) about the
//!   vehicle's gains (D₀ = 0.01·P when the vehicle flies without D).
//! * The ANFIS is the shipped monotone structure ([`Monotone`]: 5 × 5 Gaussian grid, 25
//!   rules, consequents p·e + q·de + f(i + j) with f nondecreasing) on e = ω_sp − ω_f and
//!   de = −ω̇_f — PX4's derivative on the measurement, so a setpoint step does not kick —
//!   with PX4's integrator *beside* it (K_i·∫e with the same i_factor, anti-windup and
//!   limit as the PID), not a third input: the integral only has to hold the trim torque,
//!   its range is not known before flight, and a third input would make 125 rules for a
//!   job one gain does exactly. Inputs are clamped to the grid's box, as the generated
//!   code does. Coordinates: ln p, ln q, the nine offsets (in units of 0.05 torque) and
//!   ln K_i; it starts as the vehicle's PID (p = P, q = D, f = 0, K_i = I).
//! * Both searches stay within a factor of 4 of the vehicle's gains on every gain: the
//!   model was identified around how the vehicle flew, and a tuner that leaves that
//!   neighbourhood is trusting the model where nothing checked it.

use anfis::fis::{Evaluator, Fis};
use anfis_flight::ratemodel::closedloop::{Px4Pid, RateInput, RateLaw};
use anfis_flight::ratemodel::series::AxisGains;

use crate::tune::monotone::{Monotone, COORDINATES, OFFSETS};

/// How far (as a factor) a tuned gain may move from the vehicle's.
pub const TRUST_FACTOR: f64 = 4.0;
/// The offsets' unit in the ANFIS coordinates (normalized torque).
pub const OFFSET_SCALE: f64 = 0.05;
/// ANFIS coordinates: the monotone model's and ln K_i.
pub const ANFIS_COORDINATES: usize = COORDINATES + 1;

/// The vehicle's D, or 0.01·P when it flies without one (a start for a log-scaled search).
pub fn d_start(g: &AxisGains) -> f64 {
    if g.d > 0.0 {
        g.d
    } else {
        0.01 * g.p.abs().max(1e-6)
    }
}

fn trust(x: f64) -> f64 {
    x.clamp(-TRUST_FACTOR.ln(), TRUST_FACTOR.ln())
}

/// The PID gains of coordinates `x` about the vehicle's `v`.
pub fn pid_of(v: &AxisGains, x: &[f64]) -> AxisGains {
    AxisGains {
        p: v.p * trust(x[0]).exp(),
        i: v.i.max(1e-6) * trust(x[1]).exp(),
        d: d_start(v) * trust(x[2]).exp(),
        ..*v
    }
}

/// The ANFIS rate controller: the monotone system, its integrator and the vehicle's FF,
/// limits and output filter.
#[derive(Debug, Clone, PartialEq)]
pub struct AnfisRate {
    /// The system on (e, de).
    pub fis: Fis,
    /// Integral gain K_i.
    pub ki: f64,
    /// The vehicle's FF, integrator limit and output filter (its p, i, d unused).
    pub vehicle: AxisGains,
}

/// The ANFIS of coordinates `x` on the input box `ranges`, about the vehicle's `v`.
pub fn anfis_of(v: &AxisGains, ranges: [[f64; 2]; 2], x: &[f64]) -> anfis::Result<AnfisRate> {
    let mut c = x[..COORDINATES].to_vec();
    c[0] = v.p.abs().max(1e-6).ln() + trust(x[0] - v.p.abs().max(1e-6).ln());
    c[1] = d_start(v).ln() + trust(x[1] - d_start(v).ln());
    let m = Monotone::from_coordinates(&c, OFFSET_SCALE);
    let like = like();
    // One shift of every offset moves the whole surface (the normalized strengths sum
    // to 1): shifted so that zero error commands zero torque — the integrator holds the
    // trim, as in the PID.
    let level = m.fis(&like, ranges)?.eval(&[0.0, 0.0]);
    let mid = m.f[crate::tune::monotone::MFS - 1];
    let m = m.centred(mid - level);
    Ok(AnfisRate {
        fis: m.fis(&like, ranges)?,
        ki: v.i.max(1e-6) * trust(x[COORDINATES]).exp(),
        vehicle: *v,
    })
}

/// Where the ANFIS search starts: the vehicle's PID.
pub fn anfis_start(v: &AxisGains) -> Vec<f64> {
    let m = Monotone {
        p: v.p.abs().max(1e-6),
        q: d_start(v),
        f: [0.0; OFFSETS],
    };
    let mut x = m.coordinates(OFFSET_SCALE).to_vec();
    x.push(0.0);
    x
}

/// A two-input system named as the rate ANFIS's inputs and output are (`e`, `de`, `u`),
/// whose names alone the monotone structure takes (not a system to evaluate).
fn like() -> Fis {
    use anfis::fis::{AggMethod, AndMethod, Defuzz, FisType, ImpMethod, Input, OrMethod, Output};
    let input = |n: &str| Input {
        name: n.into(),
        range: [-1.0, 1.0],
        mfs: Vec::new(),
    };
    Fis {
        name: "rate".into(),
        kind: FisType::Sugeno,
        inputs: vec![input("e"), input("de")],
        outputs: vec![Output {
            name: "u".into(),
            range: [-1.0, 1.0],
            mfs: Vec::new(),
        }],
        rules: Vec::new(),
        and_method: AndMethod::Prod,
        or_method: OrMethod::ProbOr,
        imp_method: ImpMethod::Prod,
        agg_method: AggMethod::Sum,
        defuzz: Defuzz::WtAver,
        num_sample_points: 101,
    }
}

/// [`AnfisRate`] running: the system evaluated on clamped inputs, PX4's integrator.
pub struct AnfisLaw<'a> {
    eval: Evaluator<'a>,
    ranges: [[f64; 2]; 2],
    ki: f64,
    v: AxisGains,
    integ: f64,
    out: f64,
    last: f64,
}

impl<'a> AnfisLaw<'a> {
    /// The law of `c`.
    pub fn new(c: &'a AnfisRate) -> AnfisLaw<'a> {
        let r = |k: usize| c.fis.inputs[k].range;
        AnfisLaw {
            eval: Evaluator::new(&c.fis),
            ranges: [r(0), r(1)],
            ki: c.ki,
            v: c.vehicle,
            integ: 0.0,
            out: 0.0,
            last: 0.0,
        }
    }
}

impl RateLaw for AnfisLaw<'_> {
    fn reset(&mut self, i: f64, u: f64) {
        self.integ = i.clamp(-self.v.int_lim, self.v.int_lim);
        self.out = u;
        self.last = u;
    }

    fn step(&mut self, x: RateInput) -> f64 {
        let mut e = x.sp - x.w;
        let de = -x.dw;
        let [re, rd] = self.ranges;
        let f = self
            .eval
            .eval(&[e.clamp(re[0], re[1]), de.clamp(rd[0], rd[1])]);
        let raw = f + self.integ + self.v.ff * x.sp;
        // PX4's updateIntegral, as in Px4Pid.
        if self.last >= 1.0 {
            e = e.min(0.0);
        } else if self.last <= -1.0 {
            e = e.max(0.0);
        }
        let fac = (1.0 - (e / 400f64.to_radians()).powi(2)).max(0.0);
        let next = self.integ + fac * self.ki * e * x.dt;
        if next.is_finite() {
            self.integ = next.clamp(-self.v.int_lim, self.v.int_lim);
        }
        self.out = if self.v.out_cutoff_hz > 0.0 {
            let a = x.dt / (x.dt + 1.0 / (2.0 * std::f64::consts::PI * self.v.out_cutoff_hz));
            self.out + a * (raw - self.out)
        } else {
            raw
        };
        self.last = self.out;
        self.out
    }
}

/// A contender flown on a set.
#[derive(Debug, Clone, PartialEq)]
pub enum Contender {
    /// A PID of PX4's form.
    Pid(AxisGains),
    /// The ANFIS rate controller.
    Anfis(AnfisRate),
}

impl Contender {
    /// A fresh law.
    pub fn law(&self) -> Box<dyn RateLaw + '_> {
        match self {
            Contender::Pid(g) => Box::new(Px4Pid::new(*g)),
            Contender::Anfis(a) => Box::new(AnfisLaw::new(a)),
        }
    }
}
