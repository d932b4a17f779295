//! Real flight logs (`../shared/data/logs`): the vehicle's own rate PID replays its log,
//! the collected CSVs train, the readers agree with pyulog and pymavlink, and malformed
//! logs are refused with exit 2 and nothing written.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::support::{anfis, png_size, python_has, root, svg_size, tmpdir};

fn log(rel: &str) -> PathBuf {
    root().join("../shared/data/logs").join(rel)
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn replay(log: &Path, controller: &str, from: &str) -> serde_json::Value {
    let o = anfis(&[
        "replay",
        "--log",
        s(log),
        "--loop",
        "rate",
        "--controller",
        controller,
        "--from",
        from,
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

const REAL_PX4: [&str; 3] = [
    "battery_brownout.ulg",
    "gps_interference.ulg",
    "ekf_failure.ulg",
];

#[test]
fn px4s_own_rate_pid_replays_every_real_log() {
    for name in REAL_PX4 {
        let v = replay(&log(&format!("px4/{name}")), "px4", "0");
        for axis in ["roll", "pitch", "yaw"] {
            let r2 = v["axes"][axis]["r2"].as_f64().unwrap();
            assert!(
                v["axes"][axis]["n"].as_u64().unwrap() > 2000,
                "{name} {axis}"
            );
            // The one miss, reported in the README: PX4 v1.16's logged yaw torque on this
            // flight fits the documented PID only without its D term (R² 0.989 then).
            let want = if name == "gps_interference.ulg" && axis == "yaw" {
                0.8
            } else {
                0.9
            };
            assert!(r2 >= want, "{name} {axis}: R² {r2}");
        }
    }
}

#[test]
fn ardupilot_log_reads_and_its_pid_replay_is_measured() {
    let dir = tmpdir("df-collect");
    let o = anfis(&[
        "collect",
        "--from-log",
        s(&log("ardupilot/log171.bin")),
        "--loop",
        "rate",
        "--out-dir",
        s(&dir),
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let m: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(m["autopilot"], "ardupilot");
    assert!(m["firmware"].as_str().unwrap().contains("Copter V3.3"));
    for axis in ["roll", "pitch", "yaw"] {
        assert!(m["axes"][axis]["rows"].as_u64().unwrap() >= 1000, "{axis}");
    }
    let v = replay(&log("ardupilot/log171.bin"), "ardupilot", "0");
    // 10-Hz samples of a 400-Hz loop: roll and pitch fit poorly, yaw (no D) well.
    assert!(v["axes"]["yaw"]["r2"].as_f64().unwrap() > 0.9, "{v}");
    for axis in ["roll", "pitch"] {
        let r2 = v["axes"][axis]["r2"].as_f64().unwrap();
        assert!(r2 > 0.0 && r2 < 0.9, "{axis}: {r2}");
    }
}

/// Least squares of u on [e, i, dw, 1] from `train` (the core's linear baseline), its R²
/// on `check`.
pub(crate) fn linear_r2(train: &Path, check: &Path) -> f64 {
    use anfis::train::linear;
    let theta = linear::fit(&anfis::train::Dataset::read(train).unwrap()).unwrap();
    let te = anfis::train::Dataset::read(check).unwrap();
    let pred: Vec<f64> = (0..te.rows())
        .map(|j| linear::eval(&theta, te.row(j)))
        .collect();
    anfis_flight::flightlog::rate::fit(&te.y, &pred, &vec![true; te.rows()]).r2
}

#[test]
fn collected_rate_data_trains_and_replays_on_the_held_out_part() {
    let dir = tmpdir("log-train");
    let l = log("px4/battery_brownout.ulg");
    let o = anfis(&[
        "collect",
        "--from-log",
        s(&l),
        "--loop",
        "rate",
        "--split",
        "0.7",
        "--out-dir",
        s(&dir),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let models = dir.join("models");
    std::fs::create_dir_all(&models).unwrap();
    for axis in ["roll", "pitch", "yaw"] {
        let data = dir.join(format!("rate_{axis}.train.csv"));
        let out = models.join(format!("rate_{axis}.json"));
        let o = anfis(&[
            "train",
            "--data",
            s(&data),
            "--mfs",
            "2",
            "--epochs",
            "10",
            "--out",
            s(&out),
            "--quiet",
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let v = replay(&l, s(&models), "0.7");
    for axis in ["roll", "pitch", "yaw"] {
        let lin = linear_r2(
            &dir.join(format!("rate_{axis}.train.csv")),
            &dir.join(format!("rate_{axis}.check.csv")),
        );
        let r2 = v["axes"][axis]["r2"].as_f64().unwrap();
        // What is measured and reported: the 8-rule ANFIS is within 0.002 of the linear
        // fit here (the controller is linear in these columns), not above it everywhere.
        assert!(
            r2 > lin - 0.002 && r2 > 0.98,
            "{axis}: ANFIS {r2}, linear {lin}"
        );
    }
    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(m["firmware"], "PX4 v1.15.1");
    assert_eq!(m["gains"]["MC_ROLLRATE_P"].as_f64().unwrap() as f32, 0.15);
    let rows = m["axes"]["roll"]["rows"].as_u64().unwrap();
    assert_eq!(
        m["axes"]["roll"]["train_rows"].as_u64().unwrap(),
        (rows as f64 * 0.7).floor() as u64
    );
}

#[test]
fn readers_agree_with_pyulog_and_pymavlink() {
    if !python_has("pyulog, pymavlink") {
        return;
    }
    let dir = tmpdir("log-readers");
    let l = log("px4/battery_brownout.ulg");
    anfis(&[
        "collect",
        "--from-log",
        s(&l),
        "--loop",
        "rate",
        "--out-dir",
        s(&dir),
        "--quiet",
    ]);
    let script = format!(
        "from pyulog import ULog\nfrom pymavlink import mavutil\nu = ULog({:?})\nd = [x for x in u.data_list if x.name == 'vehicle_torque_setpoint' and x.multi_id == 0][0]\nprint(len(d.data['timestamp']), repr(float(d.data['xyz[0]'].astype(float).sum())), repr(float(u.initial_parameters['MC_ROLLRATE_P'])))\nm = mavutil.mavlink_connection({:?})\nn = 0; s = 0.0\nwhile True:\n    x = m.recv_match(type='RATE')\n    if x is None: break\n    n += 1; s += x.ROut\nprint(n, repr(s))\n",
        s(&l),
        s(&log("ardupilot/log171.bin"))
    );
    let o = Command::new("python3")
        .args(["-c", &script])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout).to_string();
    let lines: Vec<Vec<f64>> = text
        .lines()
        .map(|l| l.split(' ').map(|v| v.parse().unwrap()).collect())
        .collect();
    let px4 = anfis_flight::flightlog::read(&l).unwrap();
    let t = &px4.topics["vehicle_torque_setpoint"];
    assert_eq!(t.rows() as f64, lines[0][0]);
    let sum: f64 = t.column("xyz[0]").unwrap().iter().sum();
    assert!(
        (sum - lines[0][1]).abs() < 1e-9 * lines[0][1].abs().max(1.0),
        "{sum} vs {}",
        lines[0][1]
    );
    assert_eq!(px4.params["MC_ROLLRATE_P"], lines[0][2]);
    let df = anfis_flight::flightlog::read(&log("ardupilot/log171.bin")).unwrap();
    let rate = &df.topics["RATE"];
    assert_eq!(rate.rows() as f64, lines[1][0]);
    let sum: f64 = rate.column("ROut").unwrap().iter().sum();
    assert!((sum - lines[1][1]).abs() < 1e-6, "{sum} vs {}", lines[1][1]);
}

#[test]
fn malformed_logs_exit_2_naming_the_offset_and_write_nothing() {
    let dir = tmpdir("log-bad");
    let ulg = std::fs::read(log("px4/sitl_px4_events.ulg")).unwrap();
    let bin = std::fs::read(log("ardupilot/log171.bin")).unwrap();
    let mut lying_fmt = bin[..4096].to_vec();
    // The second FMT (after FMT's own 89 bytes) claims a length its format does not make.
    lying_fmt[89 + 4] = 200;
    let mut huge = ulg[..16].to_vec();
    huge.extend_from_slice(&[0xff, 0xff, b'F', b'x']);
    let cases: Vec<(&str, Vec<u8>, &str)> = vec![
        ("truncated.ulg", ulg[..ulg.len() / 2 + 1].to_vec(), "offset"),
        (
            "magic.ulg",
            b"ULag\x01\x12\x35\x01garbage.........".to_vec(),
            "offset 0",
        ),
        ("huge.ulg", huge, "truncated"),
        ("lying.bin", lying_fmt, "offset 89"),
        ("cut.bin", bin[..bin.len() - 7].to_vec(), "truncated"),
        ("empty.bin", Vec::new(), "offset 0"),
    ];
    for (name, bytes, want) in cases {
        let p = dir.join(name);
        std::fs::write(&p, &bytes).unwrap();
        let out = dir.join(format!("out-{name}"));
        let o = anfis(&[
            "collect",
            "--from-log",
            s(&p),
            "--loop",
            "rate",
            "--out-dir",
            s(&out),
        ]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{name}: {err}");
        assert!(err.contains(name) && err.contains(want), "{name}: {err}");
        assert!(!out.exists(), "{name}: wrote {}", out.display());
        let o = anfis(&[
            "replay",
            "--log",
            s(&p),
            "--loop",
            "rate",
            "--controller",
            "px4",
        ]);
        assert_eq!(o.status.code(), Some(2), "{name}");
    }
    for (args, flag) in [
        (vec!["--split", "1.5"], "--split"),
        (vec!["--segment", "9:3"], "--segment"),
        (vec!["--axis", "roll,spin"], "--axis"),
    ] {
        let out = dir.join("out-flags");
        let mut a = vec![
            "collect",
            "--from-log",
            s(&log("px4/sitl_px4_events.ulg")).to_string().leak(),
            "--loop",
            "rate",
            "--out-dir",
            s(&out),
        ];
        a.extend(args.iter());
        let o = anfis(&a);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{flag}: {err}");
        assert!(err.contains(flag), "{err}");
        assert!(!out.exists());
    }
}

#[test]
fn replay_plots_in_either_format() {
    let dir = tmpdir("replay-plots");
    let _ = std::fs::remove_dir_all(&dir);
    for format in ["svg", "png"] {
        let o = anfis(&[
            "replay",
            "--log",
            s(&log("px4/battery_brownout.ulg")),
            "--loop",
            "rate",
            "--controller",
            "px4",
            "--plots",
            s(&dir),
            "--plots-format",
            format,
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let svg = std::fs::read_to_string(dir.join("replay.svg")).unwrap();
    let png = std::fs::read(dir.join("replay.png")).unwrap();
    assert_eq!(png_size(&png), svg_size(&svg));
    for text in ["logged", "vehicle PID", "roll", "pitch", "yaw", "t [s]"] {
        assert!(svg.contains(text), "{text}");
    }
}

#[test]
fn the_pipeline_runs_on_a_log_and_reports_every_figure() {
    let out = tmpdir("log-pipeline");
    let _ = std::fs::remove_dir_all(&out);
    let cfg = root().join("datasets/pipeline-log.json");
    let o = anfis(&[
        "pipeline",
        "--config",
        s(&cfg),
        "--out-dir",
        s(&out),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    for axis in ["roll", "pitch", "yaw"] {
        let a = &v["axes"][axis];
        assert!(a["vehicle"]["r2"].as_f64().unwrap() > 0.98, "{axis}");
        let (an, lin) = (
            a["anfis"]["r2"].as_f64().unwrap(),
            a["linear"]["r2"].as_f64().unwrap(),
        );
        // The table says whether ANFIS reached the linear fit, whichever way it went.
        let row = md
            .lines()
            .find(|l| l.starts_with(&format!("| {axis} |")))
            .unwrap();
        assert_eq!(row.ends_with("| yes |"), an >= lin, "{row}");
        let c = out.join(format!("generated/rate_{axis}.c"));
        let cc = Command::new("cc")
            .args(["-std=c99", "-Wall", "-Wextra", "-Werror", "-c", "-o"])
            .arg(out.join(format!("{axis}.o")))
            .arg(&c)
            .output()
            .unwrap();
        assert!(
            cc.status.success(),
            "{}",
            String::from_utf8_lossy(&cc.stderr)
        );
    }
    let svg = std::fs::read_to_string(out.join("plots/rate_fit.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("vehicle PID") && svg.contains("ANFIS"));
    // Each model as plotmf and gensurf show it: three inputs, dw held at its midpoint.
    for axis in ["roll", "pitch", "yaw"] {
        let mfs = std::fs::read_to_string(out.join(format!("plots/rate_{axis}-mfs.svg"))).unwrap();
        assert!(mfs.contains("input 3 (dw)"), "{axis}");
        let surface =
            std::fs::read_to_string(out.join(format!("plots/rate_{axis}-surface.svg"))).unwrap();
        assert!(
            surface.contains("u(e, i), other inputs at their ranges"),
            "{axis}"
        );
    }
    // The same report with PNG plots: linked from the Markdown, embedded in the page.
    let png_out = tmpdir("log-pipeline-png");
    let _ = std::fs::remove_dir_all(&png_out);
    let o = anfis(&[
        "pipeline",
        "--config",
        s(&cfg),
        "--out-dir",
        s(&png_out),
        "--quiet",
        "--plots-format",
        "png",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let png = std::fs::read(png_out.join("plots/rate_fit.png")).unwrap();
    assert_eq!(png_size(&png), svg_size(&svg));
    assert!(!png_out.join("plots/rate_fit.svg").exists());
    let md = std::fs::read_to_string(png_out.join("report.md")).unwrap();
    assert!(md.contains("](plots/rate_fit.png)"), "{md}");
    let html = std::fs::read_to_string(png_out.join("report.html")).unwrap();
    let images = md.matches("](plots/").count();
    assert_eq!(
        images,
        1 + 3 * 3,
        "the fit, and each axis's MFs and two surfaces"
    );
    assert_eq!(html.matches("src=\"data:image/png;base64,").count(), images);
    // The figures are the same run's: only the output directory differs.
    let json = |dir: &Path| std::fs::read_to_string(dir.join("report.json")).unwrap();
    assert_eq!(json(&png_out).replace(s(&png_out), s(&out)), json(&out));
}
