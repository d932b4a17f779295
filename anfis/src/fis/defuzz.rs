//! Defuzzification: the methods a system names, and MATLAB's `defuzz` over a sampled
//! aggregate.

/// Defuzzification. Sugeno systems use [`Defuzz::WtAver`] or [`Defuzz::WtSum`]; Mamdani
/// systems one of the others, over the output range sampled at
/// [`super::Fis::num_sample_points`] points yₖ (MATLAB's `defuzz`):
///
/// | method | output |
/// |---|---|
/// | centroid | Σ μₖyₖ / Σ μₖ |
/// | bisector | the first yₖ where the running sum of μ reaches half of Σ μ |
/// | mom | mean of the yₖ where μ is largest |
/// | som | of the yₖ where μ is largest, the one smallest in magnitude |
/// | lom | of the yₖ where μ is largest, the one largest in magnitude |
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Defuzz {
    /// Weighted average (MATLAB's Sugeno default).
    WtAver,
    /// Weighted sum.
    WtSum,
    /// Centre of area (MATLAB's Mamdani default).
    Centroid,
    /// Bisector of area.
    Bisector,
    /// Mean of maximum.
    Mom,
    /// Smallest (in magnitude) of maximum.
    Som,
    /// Largest (in magnitude) of maximum.
    Lom,
}

impl Defuzz {
    /// Whether this is a Sugeno method (wtaver, wtsum).
    pub fn is_sugeno(self) -> bool {
        matches!(self, Defuzz::WtAver | Defuzz::WtSum)
    }
}

/// Defuzzifies an aggregated set μ sampled at points y (MATLAB's `defuzz`, the table on
/// [`Defuzz`]); `None` when μ is 0 everywhere (the caller uses the range's midpoint) or
/// the method is a Sugeno one.
pub fn defuzzify(method: Defuzz, y: &[f64], mu: &[f64]) -> Option<f64> {
    let peak = mu.iter().copied().fold(0.0f64, f64::max);
    if peak <= 0.0 {
        return None;
    }
    let at_peak = || {
        y.iter()
            .zip(mu)
            .filter(|(_, &m)| m == peak)
            .map(|(&v, _)| v)
    };
    match method {
        Defuzz::WtAver | Defuzz::WtSum => None,
        Defuzz::Centroid => {
            let (mut num, mut den) = (0.0, 0.0);
            for (&v, &m) in y.iter().zip(mu) {
                num += m * v;
                den += m;
            }
            Some(num / den)
        }
        Defuzz::Bisector => {
            let half = mu.iter().sum::<f64>() / 2.0;
            let mut acc = 0.0;
            for (&v, &m) in y.iter().zip(mu) {
                acc += m;
                if acc >= half {
                    return Some(v);
                }
            }
            y.last().copied()
        }
        Defuzz::Mom => {
            let (sum, count) = at_peak().fold((0.0, 0usize), |(s, c), v| (s + v, c + 1));
            Some(sum / count as f64)
        }
        // The first in sampling order wins a tie in magnitude, as MATLAB's min/max do.
        Defuzz::Som => at_peak().fold(None, |best: Option<f64>, v| match best {
            Some(b) if b.abs() <= v.abs() => Some(b),
            _ => Some(v),
        }),
        Defuzz::Lom => at_peak().fold(None, |best: Option<f64>, v| match best {
            Some(b) if b.abs() >= v.abs() => Some(b),
            _ => Some(v),
        }),
    }
}
