//! Deterministic SVG charts for the pipeline report: line panels (round 1-2-5 ticks,
//! legends) and a heat map (viridis, a colour bar with values, hatched cells). Still
//! hand-written rather than a plotting crate: byte-identical output for identical data
//! (held by golden files), no fonts to find or measure, and a few hundred bytes of
//! markup per series — plotters' SVG backend would need a font for its label layout.

use std::fmt::Write as _;

const PALETTE: [&str; 8] = [
    "#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf",
];
pub(crate) const PW: f64 = 420.0;
pub(crate) const PH: f64 = 220.0;
const MARGIN: f64 = 62.0;

/// One line.
pub struct Series {
    /// Legend text.
    pub name: String,
    /// (x, y) points.
    pub points: Vec<(f64, f64)>,
    /// Drawn dashed.
    pub dashed: bool,
    /// Palette index (default: the series' position).
    pub color: Option<usize>,
    /// Listed in the legend.
    pub legend: bool,
    /// Drawn as dots at the points instead of a line.
    pub markers: bool,
}

impl Series {
    /// A solid, legend-listed series in the next palette colour.
    pub fn line(name: impl Into<String>, points: Vec<(f64, f64)>) -> Series {
        Series {
            name: name.into(),
            points,
            dashed: false,
            color: None,
            legend: true,
            markers: false,
        }
    }
}

/// One panel of lines.
pub struct Panel {
    /// Title above the panel.
    pub title: String,
    /// x axis label.
    pub x_label: String,
    /// y axis label.
    pub y_label: String,
    /// The lines.
    pub series: Vec<Series>,
    /// A log y axis where the values are positive and span more than a decade (a cost
    /// curve); a linear one otherwise.
    pub log_y: bool,
}

fn nice_range(lo: f64, hi: f64) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0);
    }
    if hi - lo < 1e-12 {
        return (lo - 0.5, hi + 0.5);
    }
    let pad = 0.05 * (hi - lo);
    (lo - pad, hi + pad)
}

/// Text escaped for SVG character data and attribute values.
pub(crate) fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Panels in a grid of `cols` columns, with a shared title.
pub fn panels(title: &str, panels: &[Panel], cols: usize) -> String {
    let rows = panels.len().div_ceil(cols);
    let (w, h) = (
        cols as f64 * (PW + MARGIN) + MARGIN,
        rows as f64 * (PH + 2.0 * MARGIN) + 40.0,
    );
    let mut s = String::new();
    let _ = writeln!(s, "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w:.0}\" height=\"{h:.0}\" viewBox=\"0 0 {w:.0} {h:.0}\" font-family=\"sans-serif\" font-size=\"11\">");
    let _ = writeln!(s, "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>");
    let _ = writeln!(
        s,
        "<text x=\"{:.0}\" y=\"22\" font-size=\"15\" text-anchor=\"middle\">{}</text>",
        w / 2.0,
        esc(title)
    );
    for (k, p) in panels.iter().enumerate() {
        let ox = MARGIN + (k % cols) as f64 * (PW + MARGIN);
        let oy = 40.0 + (k / cols) as f64 * (PH + 2.0 * MARGIN) + 12.0;
        let all = p.series.iter().flat_map(|s| s.points.iter());
        let (mut x0, mut x1, mut y0, mut y1) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        for &(x, y) in all {
            if x.is_finite() && y.is_finite() {
                x0 = x0.min(x);
                x1 = x1.max(x);
                y0 = y0.min(y);
                y1 = y1.max(y);
            }
        }
        let (x0, x1, xticks, xstep) = if x1 > x0 {
            let step = step_for(x1 - x0, 5.0);
            let first = (x0 / step).ceil() * step;
            let count = ((x1 - first) / step + 1e-9).floor().max(0.0) as usize;
            let t = (0..=count.min(50))
                .map(|k| first + k as f64 * step)
                .collect();
            (x0, x1, t, step)
        } else {
            axis(x0, x1)
        };
        let log = p.log_y && y0 > 0.0 && y1 / y0 > 10.0;
        let (y0, y1, yticks, ystep) = if log { log_axis(y0, y1) } else { axis(y0, y1) };
        let sx = |x: f64| ox + (x - x0) / (x1 - x0) * PW;
        let sy = |y: f64| {
            let f = if log {
                (y.log10() - y0.log10()) / (y1.log10() - y0.log10())
            } else {
                (y - y0) / (y1 - y0)
            };
            oy + PH - f * PH
        };
        let _ = writeln!(s, "<rect x=\"{ox:.1}\" y=\"{oy:.1}\" width=\"{PW}\" height=\"{PH}\" fill=\"none\" stroke=\"#888\"/>");
        let _ = writeln!(
            s,
            "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\" font-size=\"12\">{}</text>",
            ox + PW / 2.0,
            oy - 6.0,
            esc(&p.title)
        );
        for &xv in &xticks {
            let _ = writeln!(
                s,
                "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\" fill=\"#444\">{}</text>",
                sx(xv),
                oy + PH + 14.0,
                tick(xv, xstep)
            );
            let _ = writeln!(
                s,
                "<line x1=\"{:.1}\" x2=\"{:.1}\" y1=\"{oy:.1}\" y2=\"{:.1}\" stroke=\"#f2f2f2\"/>",
                sx(xv),
                sx(xv),
                oy + PH
            );
        }
        for &yv in &yticks {
            let _ = writeln!(
                s,
                "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"end\" fill=\"#444\">{}</text>",
                ox - 4.0,
                sy(yv) + 4.0,
                tick(yv, if log { yv } else { ystep })
            );
            let _ = writeln!(
                s,
                "<line x1=\"{ox:.1}\" x2=\"{:.1}\" y1=\"{:.1}\" y2=\"{:.1}\" stroke=\"#eee\"/>",
                ox + PW,
                sy(yv),
                sy(yv)
            );
        }
        let _ = writeln!(
            s,
            "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{}</text>",
            ox + PW / 2.0,
            oy + PH + 30.0,
            esc(&p.x_label)
        );
        let _ = writeln!(s, "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\" transform=\"rotate(-90 {:.1} {:.1})\">{}</text>", ox - 48.0, oy + PH / 2.0, ox - 48.0, oy + PH / 2.0, esc(&format!("{}{}", p.y_label, if log { " (log)" } else { "" })));
        let mut legend_row = 0.0;
        for (j, ser) in p.series.iter().enumerate() {
            let step = (ser.points.len() / 600).max(1);
            let mut d = String::new();
            for &(x, y) in ser.points.iter().step_by(step) {
                if x.is_finite() && y.is_finite() {
                    let _ = write!(
                        d,
                        "{}{:.1},{:.1}",
                        if d.is_empty() { "M" } else { " L" },
                        sx(x),
                        sy(y.clamp(y0, y1))
                    );
                }
            }
            let color = PALETTE[ser.color.unwrap_or(j) % PALETTE.len()];
            let dash = if ser.dashed {
                " stroke-dasharray=\"5 3\""
            } else {
                ""
            };
            if ser.markers {
                for &(x, y) in ser
                    .points
                    .iter()
                    .filter(|(x, y)| x.is_finite() && y.is_finite())
                {
                    let _ = writeln!(
                        s,
                        "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"3\" fill=\"{color}\"/>",
                        sx(x),
                        sy(y.clamp(y0, y1))
                    );
                }
            } else {
                let _ = writeln!(
                    s,
                    "<path d=\"{d}\" fill=\"none\" stroke=\"{color}\" stroke-width=\"1.4\"{dash}/>"
                );
            }
            if !ser.legend {
                continue;
            }
            let ly = oy + 14.0 + 13.0 * legend_row;
            legend_row += 1.0;
            let _ = writeln!(s, "<line x1=\"{:.1}\" x2=\"{:.1}\" y1=\"{ly:.1}\" y2=\"{ly:.1}\" stroke=\"{color}\" stroke-width=\"2\"{dash}/>", ox + PW - 110.0, ox + PW - 92.0);
            let _ = writeln!(
                s,
                "<text x=\"{:.1}\" y=\"{:.1}\">{}</text>",
                ox + PW - 88.0,
                ly + 4.0,
                esc(&ser.name)
            );
        }
    }
    s.push_str("</svg>\n");
    s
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
fn log_axis(lo: f64, hi: f64) -> (f64, f64, Vec<f64>, f64) {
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

/// A tick label with as many decimals as the step needs (`-0` written `0`).
pub(crate) fn tick(v: f64, step: f64) -> String {
    let v = if v.abs() < step * 1e-9 { 0.0 } else { v };
    if v != 0.0 && !(1e-3..1e5).contains(&v.abs()) {
        return format!("{v:.1e}");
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

/// The viridis colour of f ∈ [0, 1].
pub(crate) fn viridis(f: f64) -> String {
    let x = f.clamp(0.0, 1.0) * 8.0;
    let k = (x.floor() as usize).min(7);
    let t = x - k as f64;
    let (a, b) = (VIRIDIS[k], VIRIDIS[k + 1]);
    let mix = |p: u8, q: u8| (p as f64 + t * (q as f64 - p as f64)).round() as u8;
    format!(
        "#{:02x}{:02x}{:02x}",
        mix(a.0, b.0),
        mix(a.1, b.1),
        mix(a.2, b.2)
    )
}

/// A vertical viridis colour bar at (x, top, height) over the axis (z0, z1, ticks, step):
/// 64 bands, round ticks with their values, the quantity named beside it.
pub(crate) fn colour_bar(
    s: &mut String,
    (bx, by, bh): (f64, f64, f64),
    (z0, z1, ticks, step): (f64, f64, &[f64], f64),
    label: &str,
) {
    let bw = 14.0;
    for k in 0..64 {
        let f = k as f64 / 64.0;
        let y = by + bh - (f + 1.0 / 64.0) * bh;
        let _ = writeln!(
            s,
            "<rect x=\"{bx:.1}\" y=\"{y:.2}\" width=\"{bw}\" height=\"{:.2}\" fill=\"{}\"/>",
            bh / 64.0 + 0.3,
            viridis(f + 0.5 / 64.0)
        );
    }
    let _ = writeln!(s, "<rect x=\"{bx:.1}\" y=\"{by:.1}\" width=\"{bw}\" height=\"{bh}\" fill=\"none\" stroke=\"#444\"/>");
    let frac = |v: f64| if z1 > z0 { (v - z0) / (z1 - z0) } else { 0.5 };
    for &t in ticks {
        let y = by + bh - frac(t) * bh;
        let _ = writeln!(
            s,
            "<line x1=\"{:.1}\" x2=\"{:.1}\" y1=\"{y:.1}\" y2=\"{y:.1}\" stroke=\"#444\"/>",
            bx + bw,
            bx + bw + 4.0
        );
        let _ = writeln!(
            s,
            "<text x=\"{:.1}\" y=\"{:.1}\">{}</text>",
            bx + bw + 6.0,
            y + 4.0,
            tick(t, step)
        );
    }
    let _ = writeln!(s, "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\" transform=\"rotate(-90 {:.1} {:.1})\">{}</text>", bx + bw + 62.0, by + bh / 2.0, bx + bw + 62.0, by + bh / 2.0, esc(label));
}

/// Contour lines of z (nx × ny, row-major, y slowest) at each `level` strictly inside its
/// range, by marching squares with linear interpolation along cell edges; `at(i, j)` maps
/// a (fractional) grid position to the page. Drawn thin and white over the colours, so the
/// levels of the colour bar can be followed across the map.
fn contours(
    s: &mut String,
    nx: usize,
    ny: usize,
    z: &[f64],
    levels: &[f64],
    at: impl Fn(f64, f64) -> (f64, f64),
) {
    let mut d = String::new();
    for &level in levels {
        for j in 0..ny.saturating_sub(1) {
            for i in 0..nx.saturating_sub(1) {
                // Corners counter-clockwise from (i, j), and the edges between them.
                let c = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)];
                let v = c.map(|(a, b)| z[b * nx + a]);
                let mut cross = Vec::with_capacity(4);
                for e in 0..4 {
                    let (p, q) = (e, (e + 1) % 4);
                    if (v[p] > level) != (v[q] > level) {
                        let t = (level - v[p]) / (v[q] - v[p]);
                        let (a, b) = (c[p].0 as f64, c[p].1 as f64);
                        let (a2, b2) = (c[q].0 as f64, c[q].1 as f64);
                        cross.push(at(a + t * (a2 - a), b + t * (b2 - b)));
                    }
                }
                for pair in cross.chunks_exact(2) {
                    let _ = write!(
                        d,
                        "M{:.1},{:.1}L{:.1},{:.1}",
                        pair[0].0, pair[0].1, pair[1].0, pair[1].1
                    );
                }
            }
        }
    }
    if !d.is_empty() {
        let _ = writeln!(
            s,
            "<path d=\"{d}\" fill=\"none\" stroke=\"#fff\" stroke-opacity=\"0.75\" stroke-width=\"0.8\"/>"
        );
    }
}

/// A heat map of z over the grid xs × ys (z row-major, y slowest) in viridis, with
/// contour lines at the colour bar's ticks (the contour view), a colour bar of `z_label`
/// values and round ticks; the cells of `mask` hatched (with a legend saying
/// `mask_label`).
#[allow(clippy::too_many_arguments)]
pub fn heatmap(
    title: &str,
    x_label: &str,
    y_label: &str,
    z_label: &str,
    xs: &[f64],
    ys: &[f64],
    z: &[f64],
    mask: Option<(&[bool], &str)>,
) -> String {
    let (w, h) = (PW + 2.0 * MARGIN + 110.0, PH * 1.6 + 2.0 * MARGIN + 40.0);
    let (ox, oy, pw, ph) = (MARGIN + 10.0, 40.0, PW, PH * 1.6);
    let (lo, hi) = z
        .iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    let (z0, z1, zticks, zstep) = axis(lo, hi);
    let mut s = String::new();
    let _ = writeln!(s, "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w:.0}\" height=\"{h:.0}\" viewBox=\"0 0 {w:.0} {h:.0}\" font-family=\"sans-serif\" font-size=\"11\">");
    let _ = writeln!(s, "<defs><pattern id=\"hatch\" width=\"6\" height=\"6\" patternUnits=\"userSpaceOnUse\" patternTransform=\"rotate(45)\"><line x1=\"0\" y1=\"0\" x2=\"0\" y2=\"6\" stroke=\"#fff\" stroke-width=\"2.2\"/><line x1=\"3\" y1=\"0\" x2=\"3\" y2=\"6\" stroke=\"#000\" stroke-width=\"1.2\"/></pattern></defs>");
    let _ = writeln!(s, "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>");
    let _ = writeln!(
        s,
        "<text x=\"{:.0}\" y=\"22\" font-size=\"14\" text-anchor=\"middle\">{}</text>",
        w / 2.0,
        esc(title)
    );
    let frac = |v: f64| if z1 > z0 { (v - z0) / (z1 - z0) } else { 0.5 };
    let (cw, ch) = (pw / xs.len() as f64, ph / ys.len() as f64);
    let cell = |i: usize, j: usize| (ox + i as f64 * cw, oy + ph - (j + 1) as f64 * ch);
    for j in 0..ys.len() {
        for i in 0..xs.len() {
            let (x, y) = cell(i, j);
            let fill = viridis(frac(z[j * xs.len() + i]));
            let _ = writeln!(s, "<rect x=\"{x:.1}\" y=\"{y:.1}\" width=\"{:.2}\" height=\"{:.2}\" fill=\"{fill}\"/>", cw + 0.3, ch + 0.3);
        }
    }
    contours(&mut s, xs.len(), ys.len(), z, &zticks, |i, j| {
        (ox + (i + 0.5) * cw, oy + ph - (j + 0.5) * ch)
    });
    let mut masked = 0usize;
    if let Some((m, _)) = mask {
        for j in 0..ys.len() {
            for i in 0..xs.len() {
                if m.get(j * xs.len() + i).copied().unwrap_or(false) {
                    masked += 1;
                    let (x, y) = cell(i, j);
                    let _ = writeln!(s, "<rect x=\"{x:.1}\" y=\"{y:.1}\" width=\"{cw:.2}\" height=\"{ch:.2}\" fill=\"url(#hatch)\" fill-opacity=\"0.8\"/>");
                }
            }
        }
    }
    let _ = writeln!(s, "<rect x=\"{ox:.1}\" y=\"{oy:.1}\" width=\"{pw}\" height=\"{ph}\" fill=\"none\" stroke=\"#444\"/>");
    let (x0, x1, y0, y1) = (xs[0], xs[xs.len() - 1], ys[0], ys[ys.len() - 1]);
    let inside = |t: &f64, a: f64, b: f64| *t >= a.min(b) - 1e-12 && *t <= a.max(b) + 1e-12;
    let xstep = step_for(x1 - x0, 5.0);
    let xt: Vec<f64> = axis(x0, x1)
        .2
        .into_iter()
        .filter(|t| inside(t, x0, x1))
        .collect();
    for t in xt {
        let _ = writeln!(
            s,
            "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{}</text>",
            ox + (t - x0) / (x1 - x0) * pw,
            oy + ph + 14.0,
            tick(t, xstep)
        );
    }
    let ystep = step_for(y1 - y0, 5.0);
    let yt: Vec<f64> = axis(y0, y1)
        .2
        .into_iter()
        .filter(|t| inside(t, y0, y1))
        .collect();
    for t in yt {
        let _ = writeln!(
            s,
            "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"end\">{}</text>",
            ox - 4.0,
            oy + ph - (t - y0) / (y1 - y0) * ph + 4.0,
            tick(t, ystep)
        );
    }
    let _ = writeln!(
        s,
        "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{}</text>",
        ox + pw / 2.0,
        oy + ph + 30.0,
        esc(x_label)
    );
    let _ = writeln!(s, "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\" transform=\"rotate(-90 {:.1} {:.1})\">{}</text>", ox - 40.0, oy + ph / 2.0, ox - 40.0, oy + ph / 2.0, esc(y_label));
    colour_bar(
        &mut s,
        (ox + pw + 18.0, oy, ph),
        (z0, z1, &zticks, zstep),
        z_label,
    );
    if let Some((_, label)) = mask {
        let ly = oy + ph + 44.0;
        let _ = writeln!(s, "<rect x=\"{ox:.1}\" y=\"{:.1}\" width=\"16\" height=\"10\" fill=\"#888\"/><rect x=\"{ox:.1}\" y=\"{:.1}\" width=\"16\" height=\"10\" fill=\"url(#hatch)\"/>", ly - 9.0, ly - 9.0);
        let share = 100.0 * masked as f64 / (xs.len() * ys.len()) as f64;
        let _ = writeln!(
            s,
            "<text x=\"{:.1}\" y=\"{ly:.1}\">{} ({share:.1} % of the grid)</text>",
            ox + 22.0,
            esc(label)
        );
    }
    s.push_str("</svg>\n");
    s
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
        let (l0, l1, t, _) = log_axis(3.0, 225.0);
        assert_eq!((l0, l1), (1.0, 1000.0));
        assert_eq!(
            t,
            [1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0, 500.0, 1000.0]
        );
    }

    #[test]
    fn contours_of_a_plane_are_straight() {
        // z = i on a 3 × 3 grid: the 0.5 level is the line i = 0.5, one segment per row of
        // cells; a level outside the range draws nothing.
        let z = [0.0, 1.0, 2.0, 0.0, 1.0, 2.0, 0.0, 1.0, 2.0];
        let mut s = String::new();
        contours(&mut s, 3, 3, &z, &[0.5, 5.0], |i, j| (i, j));
        assert_eq!(s.matches('M').count(), 2, "{s}");
        assert!(s.contains("M0.5,0.0L0.5,1.0M0.5,1.0L0.5,2.0"), "{s}");
        let mut none = String::new();
        contours(&mut none, 3, 3, &z, &[5.0], |i, j| (i, j));
        assert!(none.is_empty());
    }

    #[test]
    fn viridis_ends_and_middle() {
        assert_eq!(viridis(0.0), "#440154");
        assert_eq!(viridis(1.0), "#fde725");
        assert_eq!(viridis(0.5), "#26828e");
        assert_eq!(viridis(-3.0), viridis(0.0));
    }

    #[test]
    fn a_cost_spanning_decades_gets_a_log_axis() {
        let p = Panel {
            title: "t".into(),
            x_label: "generation".into(),
            y_label: "cost".into(),
            series: vec![Series::line(
                "c",
                vec![(1.0, 3.0), (2.0, 225.0), (3.0, 4.0)],
            )],
            log_y: true,
        };
        let svg = panels("x", &[p], 1);
        assert!(svg.contains("cost (log)"), "{svg}");
        assert!(svg.contains(">1000<") && svg.contains(">200<"), "{svg}");
        let q = Panel {
            title: "t".into(),
            x_label: "t".into(),
            y_label: "z".into(),
            series: vec![Series::line("c", vec![(1.0, 3.0), (2.0, 250.0)])],
            log_y: false,
        };
        assert!(!panels("x", &[q], 1).contains("(log)"));
    }
}
