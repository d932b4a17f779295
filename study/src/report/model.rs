//! A model's figures as MATLAB's Fuzzy Logic Toolbox draws them: `plotmf` (one panel per
//! input), `gensurf` (the first output over the first two inputs, a heat map with
//! contours and the 3-D view) and the training error per epoch — for the pipeline's
//! report and for `anfis train --plots`.

use anfis::fis::{Evaluator, Fis};
use anfis::job::Trained;

use anfis_plot::{Figure, Grid, Panel, Series};

/// Points per input of the heat map; the 3-D view takes every other one (21 × 21).
const GRID: usize = 41;

/// The units of (e, ė, U) of the pipeline's two models: the sweep's datasets hold the
/// altitude loop's error in m, its derivative in m/s and the thrust U1 in N, the attitude
/// loops' errors in rad, rad/s and the torques U2..U4 in N·m (anfis_flight::sweep::run, the
/// thesis's model). Other models' units are not known here.
pub fn units(model: &str) -> Option<[&'static str; 3]> {
    if model.starts_with("altitude") {
        Some(["m", "m/s", "N"])
    } else if model.starts_with("attitude") {
        Some(["rad", "rad/s", "N·m"])
    } else {
        None
    }
}

/// `name [unit]`, or the name alone when the unit is not known.
pub fn labelled(name: &str, unit: Option<&str>) -> String {
    unit.map_or_else(|| name.to_string(), |u| format!("{name} [{u}]"))
}

/// MATLAB's `plotmf`, one panel per input of `fis`: each MF over the input's range, its
/// name at its peak, membership on [0, 1]; with `initial`, its MFs dashed beside them.
/// `units` names the units of the first two inputs (and the output).
pub fn plotmf(name: &str, initial: Option<&Fis>, fis: &Fis, units: Option<[&str; 3]>) -> Figure {
    let panels = (0..fis.n_inputs())
        .map(|i| {
            let r = fis.inputs[i].range;
            let xs: Vec<f64> = (0..=300)
                .map(|k| r[0] + (r[1] - r[0]) * k as f64 / 300.0)
                .collect();
            let mut series = Vec::new();
            let mut notes = Vec::new();
            let systems = initial.map(|f| (f, true)).into_iter().chain([(fis, false)]);
            for (sys, dashed) in systems {
                let Some(input) = sys.inputs.get(i) else {
                    continue;
                };
                for (j, m) in input.mfs.iter().enumerate() {
                    let points: Vec<(f64, f64)> = xs.iter().map(|&x| (x, m.mf.eval(x))).collect();
                    if !dashed {
                        let peak =
                            points
                                .iter()
                                .copied()
                                .fold(
                                    (r[0], f64::NEG_INFINITY),
                                    |a, p| {
                                        if p.1 > a.1 {
                                            p
                                        } else {
                                            a
                                        }
                                    },
                                );
                        notes.push((peak.0, peak.1.clamp(0.0, 1.0), m.name.clone()));
                    }
                    // The names at the peaks are the legend, as in plotmf; the title says
                    // which curves are dashed.
                    series.push(Series {
                        dashed,
                        color: Some(j),
                        legend: false,
                        ..Series::line(m.name.as_str(), points)
                    });
                }
            }
            let input = &fis.inputs[i].name;
            let unit = units.and_then(|u| (i < 2).then(|| u[i]));
            let mut p = Panel::new(
                format!("input {} ({input})", i + 1),
                labelled(input, unit),
                "degree of membership",
                series,
            );
            p.y_range = Some((0.0, 1.1));
            p.notes = notes;
            p
        })
        .collect();
    let title = match initial {
        Some(_) => format!("{name}: membership functions before (dashed) and after training"),
        None => format!("{name}: membership functions"),
    };
    Figure::Panels {
        title,
        panels,
        cols: 2,
    }
}

/// `anfis train --plots`: `<name>-mfs` (before and after), `<name>-training` (the error
/// per epoch, the saved epoch marked), and `gensurf`'s views of the trained system —
/// `<name>-surface` and `<name>-surface3d` for two or more inputs, `<name>-surface` as
/// a curve for one.
pub fn training(name: &str, t: &Trained) -> Vec<(String, Figure)> {
    let out = training_figures(name, t);
    // The name is the user's (`--name`): the files are named by a safe stem of it, the
    // figures' titles by the name itself.
    let stem = super::file_stem(name);
    out.into_iter()
        .map(|(file, f)| (format!("{stem}{}", &file[name.len()..]), f))
        .collect()
}

fn training_figures(name: &str, t: &Trained) -> Vec<(String, Figure)> {
    let fis = &t.result.fis;
    let mut out = vec![(
        format!("{name}-mfs"),
        plotmf(name, Some(&t.initial), fis, None),
    )];
    out.push((format!("{name}-training"), error_curve(name, t)));
    out.extend(surfaces(name, fis));
    out
}

/// `gensurf`'s views of `fis` named `NAME-surface` (heat map with contours) and
/// `NAME-surface3d` for two or more inputs (the others at their ranges' midpoints), or
/// `NAME-surface` as a curve for one input.
pub fn surfaces(name: &str, fis: &Fis) -> Vec<(String, Figure)> {
    let mut out = Vec::new();
    let output = &fis.output().name;
    if let Some(surface) = anfis::fis::gensurf(fis, GRID) {
        let others = if fis.n_inputs() > 2 {
            ", other inputs at their ranges' midpoints"
        } else {
            ""
        };
        let (e, d) = (&fis.inputs[0].name, &fis.inputs[1].name);
        let title = format!("{name}: output surface {output}({e}, {d}){others}");
        let labels = [e.clone(), d.clone(), output.clone()];
        out.extend(views(name, title, labels, surface, None));
    } else if fis.n_inputs() == 1 {
        let r = fis.inputs[0].range;
        let mut ev = Evaluator::new(fis);
        let points = (0..=200)
            .map(|k| r[0] + (r[1] - r[0]) * k as f64 / 200.0)
            .map(|x| (x, ev.eval(&[x])))
            .collect();
        let input = &fis.inputs[0].name;
        let p = Panel::new(
            "",
            input.as_str(),
            output.as_str(),
            vec![Series::line(output.as_str(), points)],
        );
        out.push((
            format!("{name}-surface"),
            Figure::Panels {
                title: format!("{name}: output {output}({input})"),
                panels: vec![p],
                cols: 1,
            },
        ));
    }
    out
}

/// The two views of a surface, `NAME-surface` (heat map with contours, the full grid)
/// and `NAME-surface3d` (gensurf's 3-D view on every other point), under one title;
/// `labels` are the x, y and value axes' names. With `mask` (a flag per grid point and
/// what it marks), the heat map hatches those cells and the 3-D view outlines them.
pub fn views(
    name: &str,
    title: String,
    labels: [String; 3],
    s: anfis::fis::Surface,
    mask: Option<(Vec<bool>, &str)>,
) -> [(String, Figure); 2] {
    let [x_label, y_label, z_label] = labels;
    let (cx, cy, cz) = every_other(&s.xs, &s.ys, &s.z);
    let (coarse_mask, full_mask) = match mask {
        Some((m, what)) => (
            Some((every_other(&s.xs, &s.ys, &m).2, format!("outlined: {what}"))),
            Some((m, format!("hatched: {what}"))),
        ),
        None => (None, None),
    };
    let coarse = Grid {
        x_label: x_label.clone(),
        y_label: y_label.clone(),
        z_label: z_label.clone(),
        xs: cx,
        ys: cy,
        z: cz,
        mask: coarse_mask,
    };
    let full = Grid {
        x_label,
        y_label,
        z_label,
        xs: s.xs,
        ys: s.ys,
        z: s.z,
        mask: full_mask,
    };
    [
        (
            format!("{name}-surface"),
            Figure::Map {
                title: title.clone(),
                grid: full,
            },
        ),
        (
            format!("{name}-surface3d"),
            Figure::Surface {
                title,
                grid: coarse,
            },
        ),
    ]
}

/// Every other point of a grid's axes and of its values (nx × ny, y slowest): the
/// coarser mesh the 3-D view draws.
pub fn every_other<T: Copy>(xs: &[f64], ys: &[f64], v: &[T]) -> (Vec<f64>, Vec<f64>, Vec<T>) {
    let nx = xs.len();
    let pick = |a: &[f64]| a.iter().step_by(2).copied().collect::<Vec<_>>();
    let sub = (0..ys.len())
        .step_by(2)
        .flat_map(|j| (0..nx).step_by(2).map(move |i| j * nx + i))
        .filter_map(|k| v.get(k).copied())
        .collect();
    (pick(xs), pick(ys), sub)
}

/// Training (and validation) RMSE per epoch on a log axis when it spans decades, the
/// saved epoch marked — MATLAB's `anfis` trnError and chkError curves.
fn error_curve(name: &str, t: &Trained) -> Figure {
    let e = &t.result.epochs;
    let at = |f: &dyn Fn(&anfis::train::EpochRecord) -> Option<f64>| {
        e.iter()
            .filter_map(|r| f(r).map(|v| (r.epoch as f64, v)))
            .collect::<Vec<_>>()
    };
    let mut series = vec![Series::line("training RMSE", at(&|r| Some(r.train_rmse)))];
    let validation = at(&|r| r.validation_rmse);
    if !validation.is_empty() {
        series.push(Series::line("validation RMSE", validation));
    }
    let best = t.result.best_epoch;
    let saved = e.iter().find(|r| r.epoch == best).map(|r| {
        let v = r.validation_rmse.unwrap_or(r.train_rmse);
        (best as f64, v)
    });
    series.push(Series {
        markers: true,
        color: Some(3),
        ..Series::line(format!("saved (epoch {best})"), saved.into_iter().collect())
    });
    let mut p = Panel::new("error per epoch", "epoch", "RMSE", series);
    p.log_y = true;
    Figure::Panels {
        title: format!("{name}: training"),
        panels: vec![p],
        cols: 1,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use anfis::fis::MfKind;
    use anfis::train::{genfis1, Dataset, Order};

    /// A 3-input grid system over x ∈ [0, 1], y ∈ [−2, 2], w ∈ [10, 30].
    fn three_inputs() -> Fis {
        let rows: Vec<[f64; 4]> = (0..27)
            .map(|k| {
                let (a, b, c) = ((k % 3) as f64, ((k / 3) % 3) as f64, (k / 9) as f64);
                [a / 2.0, b * 2.0 - 2.0, 10.0 + 10.0 * c, a + b * c]
            })
            .collect();
        let d = Dataset {
            n_inputs: 3,
            names: vec!["x".into(), "y".into(), "w".into()],
            target: "u".into(),
            x: rows.iter().flat_map(|r| r[..3].to_vec()).collect(),
            y: rows.iter().map(|r| r[3]).collect(),
        };
        let mut fis = genfis1(&d, &[2, 2, 2], &[MfKind::GBell; 3], Order::First).unwrap();
        // Every rule's consequent u = x + 2y + 3w + 0.5: so is the system's output.
        for m in &mut fis.outputs[0].mfs {
            m.consequent = anfis::fis::Consequent::Linear(vec![1.0, 2.0, 3.0, 0.5]);
        }
        fis
    }

    #[test]
    fn gensurf_holds_other_inputs_at_their_midpoints() {
        let fis = three_inputs();
        let anfis::fis::Surface { xs, ys, z } = anfis::fis::gensurf(&fis, 5).unwrap();
        assert_eq!(xs, [0.0, 0.25, 0.5, 0.75, 1.0]);
        assert_eq!(ys, [-2.0, -1.0, 0.0, 1.0, 2.0]);
        // w at the midpoint of [10, 30]: u = x + 2y + 60.5.
        for (j, &b) in ys.iter().enumerate() {
            for (i, &a) in xs.iter().enumerate() {
                let want = a + 2.0 * b + 60.5;
                assert!(
                    (z[j * 5 + i] - want).abs() < 1e-9,
                    "({a}, {b}): {}",
                    z[j * 5 + i]
                );
            }
        }
        let mut one = fis.clone();
        one.inputs.truncate(1);
        assert!(anfis::fis::gensurf(&one, 5).is_none());
        assert!(anfis::fis::gensurf(&fis, 1).is_none());
    }

    #[test]
    fn every_other_point_of_a_grid() {
        let (xs, ys) = ([0.0, 1.0, 2.0], [5.0, 6.0, 7.0]);
        let v: Vec<usize> = (0..9).collect();
        assert_eq!(
            every_other(&xs, &ys, &v),
            (vec![0.0, 2.0], vec![5.0, 7.0], vec![0, 2, 6, 8])
        );
        assert_eq!(every_other(&xs, &ys, &v[..4]).2, [0, 2]);
    }
}
