//! The 3-D view of a control surface, as MATLAB's `gensurf` shows it, drawn with the
//! line charts' axes, colours and colour bar ([`super::svg`]).

use std::fmt::Write as _;

use super::svg::{axis, colour_bar, esc, step_for, tick, viridis, PH};

/// The surface z over xs × ys (z row-major, y slowest) as MATLAB's `gensurf` draws it: a
/// shaded 3-D mesh seen from azimuth −37.5°, elevation 30° (MATLAB's default view), each
/// facet coloured by its height (viridis, with the colour bar of [`heatmap`]), painted
/// back to front; facets with a corner in `mask` outlined in red (with a legend saying
/// `mask_label`).
#[allow(clippy::too_many_arguments)]
pub fn surface3d(
    title: &str,
    x_label: &str,
    y_label: &str,
    z_label: &str,
    xs: &[f64],
    ys: &[f64],
    z: &[f64],
    mask: Option<(&[bool], &str)>,
) -> String {
    let (nx, ny) = (xs.len(), ys.len());
    let (lo, hi) = z
        .iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    let (z0, z1, zticks, zstep) = axis(lo, hi);
    let frac = |v: f64| if z1 > z0 { (v - z0) / (z1 - z0) } else { 0.5 };
    let (az, el) = ((-37.5f64).to_radians(), 30f64.to_radians());
    // The floor spans ±0.70 × scale across and ±0.35 × scale deep; heights add 0.55.
    let (w, h, scale) = (780.0, 560.0, 380.0);
    let (cx, cy) = (300.0, 390.0);
    // u, v ∈ [−½, ½] along e and ė, w ∈ [0, 1] up: screen point and depth.
    let project = |u: f64, v: f64, w: f64| {
        let x = u * az.cos() - v * az.sin();
        let depth = u * az.sin() + v * az.cos();
        let y = w * 0.55 - depth * el.sin();
        ((cx + x * scale, cy - y * scale), depth)
    };
    let uv = |i: usize, j: usize| {
        (
            i as f64 / (nx - 1) as f64 - 0.5,
            j as f64 / (ny - 1) as f64 - 0.5,
        )
    };
    let mut s = String::new();
    let _ = writeln!(s, "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w:.0}\" height=\"{h:.0}\" viewBox=\"0 0 {w:.0} {h:.0}\" font-family=\"sans-serif\" font-size=\"11\">");
    let _ = writeln!(s, "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>");
    let _ = writeln!(
        s,
        "<text x=\"{:.0}\" y=\"22\" font-size=\"14\" text-anchor=\"middle\">{}</text>",
        w / 2.0,
        esc(title)
    );
    // The floor's frame and the axes' names, under the surface.
    let corner = |u: f64, v: f64| project(u, v, 0.0).0;
    let floor = [
        corner(-0.5, -0.5),
        corner(0.5, -0.5),
        corner(0.5, 0.5),
        corner(-0.5, 0.5),
    ];
    let pts: Vec<String> = floor
        .iter()
        .map(|(x, y)| format!("{x:.1},{y:.1}"))
        .collect();
    let _ = writeln!(
        s,
        "<polygon points=\"{}\" fill=\"#f6f6f6\" stroke=\"#999\"/>",
        pts.join(" ")
    );
    let mut facets = Vec::with_capacity((nx - 1) * (ny - 1));
    for j in 0..ny - 1 {
        for i in 0..nx - 1 {
            let corners = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)];
            let mut depth = 0.0;
            let mut mean = 0.0;
            let mut wrong = false;
            let mut p = Vec::with_capacity(4);
            for &(a, b) in &corners {
                let k = b * nx + a;
                let (u, v) = uv(a, b);
                let (xy, d) = project(u, v, frac(z[k]).clamp(0.0, 1.0));
                depth += d / 4.0;
                mean += z[k] / 4.0;
                wrong |= mask.is_some_and(|(m, _)| m.get(k).copied().unwrap_or(false));
                p.push(xy);
            }
            facets.push((depth, p, mean, wrong));
        }
    }
    // Farthest first: depth grows toward the viewer (far points sit higher on screen).
    facets.sort_by(|a, b| a.0.total_cmp(&b.0));
    for (_, p, mean, wrong) in &facets {
        let pts: Vec<String> = p.iter().map(|(x, y)| format!("{x:.1},{y:.1}")).collect();
        let stroke = if *wrong {
            "#d62728\" stroke-width=\"1.1"
        } else {
            "#333\" stroke-width=\"0.25"
        };
        let _ = writeln!(
            s,
            "<polygon points=\"{}\" fill=\"{}\" stroke=\"{stroke}\"/>",
            pts.join(" "),
            viridis(frac(*mean))
        );
    }
    let label = |(x, y): (f64, f64), text: &str, anchor: &str| {
        format!(
            "<text x=\"{x:.1}\" y=\"{y:.1}\" text-anchor=\"{anchor}\">{}</text>\n",
            esc(text)
        )
    };
    // Each input's ticks along its front edge of the floor: the edge through the floor
    // corner nearest the viewer, written outward from the floor's centre.
    let near = [(-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)]
        .into_iter()
        .max_by(|a, b| {
            project(a.0, a.1, 0.0)
                .1
                .total_cmp(&project(b.0, b.1, 0.0).1)
        })
        .unwrap_or((0.5, 0.5));
    let centre = corner(0.0, 0.0);
    let outward = |(x, y): (f64, f64), d: f64| {
        let (dx, dy) = (x - centre.0, y - centre.1);
        let n = (dx * dx + dy * dy).sqrt().max(1e-9);
        (x + d * dx / n, y + d * dy / n + 4.0)
    };
    for (axis_u, vals, name) in [(true, xs, x_label), (false, ys, y_label)] {
        let step = step_for(vals[vals.len() - 1] - vals[0], 4.0);
        let at = |t: f64| {
            if axis_u {
                corner(t, near.1)
            } else {
                corner(near.0, t)
            }
        };
        for (t, v) in [(-0.5, vals[0]), (0.5, vals[vals.len() - 1])] {
            let p = outward(at(t), 16.0);
            s += &label(p, &tick(v, step), "middle");
        }
        s += &label(outward(at(0.0), 30.0), name, "middle");
    }
    colour_bar(
        &mut s,
        (w - 110.0, 50.0, PH * 1.4),
        (z0, z1, &zticks, zstep),
        z_label,
    );
    if let Some((m, text)) = mask {
        let share = 100.0 * m.iter().filter(|b| **b).count() as f64 / m.len().max(1) as f64;
        // Top left, clear of the floor's tick labels.
        let _ = writeln!(s, "<rect x=\"20\" y=\"40\" width=\"16\" height=\"10\" fill=\"none\" stroke=\"#d62728\" stroke-width=\"1.5\"/>");
        let _ = writeln!(
            s,
            "<text x=\"42\" y=\"49\">{} ({share:.1} % of the grid)</text>",
            esc(text)
        );
    }
    s.push_str("</svg>\n");
    s
}
