//! The axes' numbers and the colour map: round 1-2-5 ticks, log decades, tick labels,
//! viridis, and contour segments by marching squares. Pure functions of the data; the
//! drawing is [`super::lines`], [`super::map`] and [`super::surface`].

pub(crate) fn nice_range(lo: f64, hi: f64) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0);
    }
    if hi - lo < 1e-12 {
        return (lo - 0.5, hi + 0.5);
    }
    let pad = 0.05 * (hi - lo);
    (lo - pad, hi + pad)
}

/// A round step (1, 2 or 5 × 10ᵏ) giving about `n` intervals over `span`.
pub(crate) fn step_for(span: f64, n: f64) -> f64 {
    let raw = (span / n).abs().max(1e-300);
    let mag = 10f64.powf(raw.log10().floor());
    let norm = raw / mag;
    mag * if norm <= 1.0 {
        1.0
    } else if norm <= 2.0 {
        2.0
    } else if norm <= 5.0 {
        5.0
    } else {
        10.0
    }
}

/// The axis over [lo, hi]: widened to round ends, with round ticks (1-2-5 steps, about
/// five) and the step their labels are written to.
pub(crate) fn axis(lo: f64, hi: f64) -> (f64, f64, Vec<f64>, f64) {
    // Rounding the ends out to the step is the margin; only a flat or missing range is
    // widened first.
    let (lo, hi) = if lo.is_finite() && hi.is_finite() && hi - lo >= 1e-12 {
        (lo, hi)
    } else {
        nice_range(lo, hi)
    };
    let step = step_for(hi - lo, 5.0);
    let (a0, a1) = ((lo / step).floor() * step, (hi / step).ceil() * step);
    let count = ((a1 - a0) / step).round() as usize;
    let ticks = (0..=count.min(50)).map(|k| a0 + k as f64 * step).collect();
    (a0, a1, ticks, step)
}

/// A log axis over [lo, hi] (both > 0): whole decades, with ticks at 1, 2 and 5 × 10ᵏ
/// when it spans at most three decades, else at the decades.
pub(crate) fn log_axis(lo: f64, hi: f64) -> (f64, f64, Vec<f64>, f64) {
    let (d0, d1) = (
        lo.log10().floor() as i32,
        hi.log10().ceil().max(lo.log10().floor() + 1.0) as i32,
    );
    let fine = d1 - d0 <= 3;
    let mut ticks = Vec::new();
    for d in d0..=d1 {
        let base = 10f64.powi(d);
        for m in if fine {
            &[1.0, 2.0, 5.0][..]
        } else {
            &[1.0][..]
        } {
            let t = m * base;
            if t <= 10f64.powi(d1) * (1.0 + 1e-12) {
                ticks.push(t);
            }
        }
    }
    (10f64.powi(d0), 10f64.powi(d1), ticks, 0.0)
}

/// A tick label with as many digits as the step needs (`-0` written `0`). Steps below
/// 10⁻³ and values from 10⁵ on are written in scientific notation, 0 as `0`, so that one
/// axis does not mix `0.00005` with `1.5e-4`.
pub(crate) fn tick(v: f64, step: f64) -> String {
    let v = if v.abs() < step.abs() * 1e-9 { 0.0 } else { v };
    let step = if step.is_finite() && step > 0.0 {
        step
    } else {
        v.abs().max(1.0)
    };
    if step < 1e-3 || v.abs() >= 1e5 {
        if v == 0.0 {
            return "0".into();
        }
        let digits = (v.abs().log10().floor() - step.log10().floor()).clamp(0.0, 6.0) as usize;
        return format!("{v:.digits$e}");
    }
    let decimals = (-step.log10().floor()).clamp(0.0, 6.0) as usize;
    format!("{v:.decimals$}")
}

/// matplotlib's viridis (van der Walt & Smith), sampled at nine evenly spaced points and
/// interpolated linearly: perceptually uniform, readable in greyscale and by the
/// colour-blind.
const VIRIDIS: [(u8, u8, u8); 9] = [
    (68, 1, 84),
    (72, 40, 120),
    (62, 73, 137),
    (49, 104, 142),
    (38, 130, 142),
    (31, 158, 137),
    (53, 183, 121),
    (110, 206, 88),
    (253, 231, 37),
];

/// The viridis colour of f ∈ [0, 1] (NaN reads as 0).
pub(crate) fn viridis(f: f64) -> (u8, u8, u8) {
    let f = if f.is_nan() { 0.0 } else { f.clamp(0.0, 1.0) };
    let x = f * 8.0;
    let k = (x.floor() as usize).min(7);
    let t = x - k as f64;
    let (a, b) = (VIRIDIS[k], VIRIDIS[k + 1]);
    let mix = |p: u8, q: u8| (p as f64 + t * (q as f64 - p as f64)).round() as u8;
    (mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// The finite range of `v`, if any value is finite.
pub(crate) fn finite_range(v: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    v.into_iter()
        .filter(|x| x.is_finite())
        .fold(None, |r, x| match r {
            None => Some((x, x)),
            Some((a, b)) => Some((a.min(x), b.max(x))),
        })
}

/// A segment between two (fractional) grid positions (i, j).
pub(crate) type Segment = [(f64, f64); 2];

/// Contour segments of z (nx × ny, row-major, y slowest) at each `level` strictly inside
/// its range, by marching squares with linear interpolation along cell edges, in grid
/// positions (i along x, j along y).
pub(crate) fn contours(nx: usize, ny: usize, z: &[f64], levels: &[f64]) -> Vec<Segment> {
    let mut out = Vec::new();
    if z.len() < nx * ny {
        return out;
    }
    for &level in levels {
        for j in 0..ny.saturating_sub(1) {
            for i in 0..nx.saturating_sub(1) {
                // Corners counter-clockwise from (i, j), and the edges between them.
                let c = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)];
                let v = c.map(|(a, b)| z[b * nx + a]);
                if v.iter().any(|x| !x.is_finite()) {
                    continue;
                }
                let mut cross = Vec::with_capacity(4);
                for e in 0..4 {
                    let (p, q) = (e, (e + 1) % 4);
                    if (v[p] > level) != (v[q] > level) {
                        let t = (level - v[p]) / (v[q] - v[p]);
                        let (a, b) = (c[p].0 as f64, c[p].1 as f64);
                        let (a2, b2) = (c[q].0 as f64, c[q].1 as f64);
                        cross.push((a + t * (a2 - a), b + t * (b2 - b)));
                    }
                }
                for pair in cross.chunks_exact(2) {
                    out.push([pair[0], pair[1]]);
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axes_have_round_ticks() {
        let (a0, a1, t, step) = axis(0.13, 9.7);
        assert_eq!((a0, a1, step), (0.0, 10.0, 2.0));
        assert_eq!(t, [0.0, 2.0, 4.0, 6.0, 8.0, 10.0]);
        let (_, _, t, step) = axis(-0.0049, 0.0031);
        assert_eq!(step, 0.002);
        assert_eq!(tick(t[0], step), "-0.006");
        assert_eq!(tick(-1e-18, 0.5), "0.0");
        assert_eq!(tick(47.0, 20.0), "47");
        // A small step: every label scientific, to the step's digit.
        let (_, _, t, step) = axis(0.0, 1.4e-4);
        assert_eq!(step, 5e-5);
        let labels: Vec<String> = t.iter().map(|v| tick(*v, step)).collect();
        assert_eq!(labels, ["0", "5e-5", "1.0e-4", "1.5e-4"]);
        assert_eq!(tick(2.5e6, 5e5), "2.5e6");
        assert_eq!(tick(0.2, 0.2), "0.2");
        let (l0, l1, t, _) = log_axis(3.0, 225.0);
        assert_eq!((l0, l1), (1.0, 1000.0));
        assert_eq!(
            t,
            [1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0, 500.0, 1000.0]
        );
        // A flat or missing range still gets an axis of finite, increasing ends.
        for (lo, hi) in [
            (3.0, 3.0),
            (f64::NAN, 1.0),
            (f64::INFINITY, f64::NEG_INFINITY),
        ] {
            let (a0, a1, t, _) = axis(lo, hi);
            assert!(a0.is_finite() && a1.is_finite() && a1 > a0 && !t.is_empty());
        }
    }

    #[test]
    fn contours_of_a_plane_are_straight() {
        // z = i on a 3 × 3 grid: the 0.5 level is the line i = 0.5, one segment per row of
        // cells; a level outside the range draws nothing.
        let z = [0.0, 1.0, 2.0, 0.0, 1.0, 2.0, 0.0, 1.0, 2.0];
        let s = contours(3, 3, &z, &[0.5, 5.0]);
        assert_eq!(s, [[(0.5, 0.0), (0.5, 1.0)], [(0.5, 1.0), (0.5, 2.0)]]);
        assert!(contours(3, 3, &z, &[5.0]).is_empty());
        assert!(contours(3, 3, &z[..4], &[0.5]).is_empty());
    }

    #[test]
    fn viridis_ends_and_middle() {
        assert_eq!(viridis(0.0), (0x44, 0x01, 0x54));
        assert_eq!(viridis(1.0), (0xfd, 0xe7, 0x25));
        assert_eq!(viridis(0.5), (0x26, 0x82, 0x8e));
        assert_eq!(viridis(-3.0), viridis(0.0));
        assert_eq!(viridis(f64::NAN), viridis(0.0));
    }
}
