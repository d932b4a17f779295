//! The third round of hostile input (issue 28): flight-log parameters outside their
//! domain, a DataFlash type defined twice, a ULog that would take gigabytes, names that
//! readers refuse, non-finite log samples. The refusals are cases of the suite's one
//! runner (exit 2, one message naming the file and the parameter or offset, nothing
//! written); the inputs that are legal get their right result in the tests below.

use std::path::{Path, PathBuf};

use super::{Case, SENTINELS};
use crate::support::{anfis, root, tmpdir};

fn shared_log(rel: &str) -> PathBuf {
    root().join("../shared/data/logs").join(rel)
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Each ULog message: (offset, type, payload range).
fn ulog_messages(b: &[u8]) -> Vec<(usize, u8, std::ops::Range<usize>)> {
    let mut out = Vec::new();
    let mut pos = 16;
    while pos + 3 <= b.len() {
        let size = u16::from_le_bytes([b[pos], b[pos + 1]]) as usize;
        if pos + 3 + size > b.len() {
            break;
        }
        out.push((pos, b[pos + 2], pos + 3..pos + 3 + size));
        pos += 3 + size;
    }
    out
}

/// A PX4 log with the float parameter `name` set to `v` (every `P` message of it).
pub(super) fn ulog_with_param(log: &[u8], name: &str, v: f32) -> Vec<u8> {
    let mut b = log.to_vec();
    let key = format!("float {name}");
    let mut hit = false;
    for (_, kind, r) in ulog_messages(log) {
        let p = &log[r.clone()];
        if kind == b'P' && p.len() > 1 + key.len() && &p[1..1 + p[0] as usize] == key.as_bytes() {
            let at = r.start + 1 + p[0] as usize;
            b[at..at + 4].copy_from_slice(&v.to_le_bytes());
            hit = true;
        }
    }
    assert!(hit, "the log has no parameter {name}");
    b
}

/// The byte offset of field `field` in ULog format `topic` (numeric types only before it).
fn ulog_offset(log: &[u8], topic: &str, field: &str) -> usize {
    for (_, kind, r) in ulog_messages(log) {
        let text = String::from_utf8_lossy(&log[r]).into_owned();
        if kind != b'F' || !text.starts_with(&format!("{topic}:")) {
            continue;
        }
        let mut off = 0;
        for f in text[topic.len() + 1..].split(';').filter(|f| !f.is_empty()) {
            let (ty, name) = f.split_once(' ').unwrap();
            if name == field {
                return off;
            }
            let (base, n) = match ty.split_once('[') {
                Some((t, n)) => (t, n.trim_end_matches(']').parse::<usize>().unwrap()),
                None => (ty, 1),
            };
            let size = match base {
                "int8_t" | "uint8_t" | "bool" | "char" => 1,
                "int16_t" | "uint16_t" => 2,
                "int32_t" | "uint32_t" | "float" => 4,
                "int64_t" | "uint64_t" | "double" => 8,
                other => panic!("nested type {other} before {field}"),
            };
            off += size * n;
        }
    }
    panic!("no field {field} in {topic}")
}

/// The data messages (payload ranges) of `topic`'s first instance (multi id 0).
fn ulog_data(log: &[u8], topic: &str) -> Vec<std::ops::Range<usize>> {
    let msgs = ulog_messages(log);
    let id = msgs
        .iter()
        .find(|(_, k, r)| {
            *k == b'A' && log[r.start] == 0 && &log[r.start + 3..r.end] == topic.as_bytes()
        })
        .map(|(_, _, r)| [log[r.start + 1], log[r.start + 2]])
        .expect("subscribed");
    msgs.into_iter()
        .filter(|(_, k, r)| *k == b'D' && log[r.start..r.start + 2] == id)
        .map(|(_, _, r)| r)
        .collect()
}

/// A PX4 log whose first `n` samples of `topic`.`field` (an f32) hold `v`.
fn ulog_with_samples(log: &[u8], topic: &str, field: &str, n: usize, v: f32) -> Vec<u8> {
    let off = ulog_offset(log, topic, field);
    let mut b = log.to_vec();
    let mut done = 0;
    for r in ulog_data(log, topic) {
        if done < n {
            let at = r.start + 2 + off;
            b[at..at + 4].copy_from_slice(&v.to_le_bytes());
            done += 1;
        }
    }
    assert_eq!(done, n);
    b
}

/// A DataFlash log with the PARM `name` set to `v`.
fn dataflash_with_param(log: &[u8], name: &str, v: f32) -> Vec<u8> {
    let mut key = name.as_bytes().to_vec();
    key.resize(16, 0);
    let mut b = log.to_vec();
    let at = log
        .windows(16)
        .position(|w| w == key.as_slice())
        .expect("the log has the parameter");
    b[at + 16..at + 20].copy_from_slice(&v.to_le_bytes());
    b
}

/// A DataFlash log with a second FMT named `RATE` (type 254) of one more column, and one
/// message of it.
fn dataflash_rate_twice(log: &[u8]) -> Vec<u8> {
    let at = (0..log.len() - 89)
        .find(|&i| log[i..i + 3] == [0xa3, 0x95, 128] && &log[i + 5..i + 9] == b"RATE")
        .expect("the log defines RATE");
    let mut fmt = log[at..at + 89].to_vec();
    let len = fmt[4] as usize;
    fmt[3] = 254;
    fmt[4] = (len + 4) as u8;
    let f = fmt[9..25]
        .iter()
        .position(|&c| c == 0)
        .expect("room for a column");
    fmt[9 + f] = b'f';
    let c = fmt[25..89]
        .iter()
        .position(|&c| c == 0)
        .expect("room for a name");
    fmt[25 + c..25 + c + 2].copy_from_slice(b",X");
    let mut b = log.to_vec();
    b.extend_from_slice(&fmt);
    b.extend_from_slice(&[0xa3, 0x95, 254]);
    b.extend(std::iter::repeat_n(0u8, len + 4 - 3));
    b
}

/// A ULog of a header, one 60,000-element format and `subs` subscriptions to it (multi
/// ids 0..255, then repeating), no data: the allocation bomb of issue 28.
fn ulog_bomb(subs: usize) -> Vec<u8> {
    let mut b = b"ULog\x01\x12\x35\x01".to_vec();
    b.extend_from_slice(&0u64.to_le_bytes());
    let msg = |b: &mut Vec<u8>, kind: u8, payload: &[u8]| {
        b.extend_from_slice(&(payload.len() as u16).to_le_bytes());
        b.push(kind);
        b.extend_from_slice(payload);
    };
    msg(&mut b, b'F', b"wide3:int8_t[60000] v;");
    for k in 0..subs {
        let mut p = vec![(k % 256) as u8];
        p.extend_from_slice(&(k as u16).to_le_bytes());
        p.extend_from_slice(b"wide3");
        msg(&mut b, b'A', &p);
    }
    b
}

fn bin_case(name: &str, file: &str, bytes: Vec<u8>, args: &str, expect: &[&str]) -> Case {
    Case {
        name: name.into(),
        files: vec![(file.into(), bytes)],
        args: args.split_whitespace().map(str::to_string).collect(),
        expect: expect.iter().map(|s| s.to_string()).collect(),
    }
}

pub(super) fn cases() -> Vec<Case> {
    let mut v = Vec::new();
    let px4 = std::fs::read(shared_log("px4/sitl_px4_events.ulg")).unwrap();
    let ap = std::fs::read(shared_log("ardupilot/log171.bin")).unwrap();
    let collect = "collect --from-log @/l.EXT --loop rate --out-dir @/outdir";
    let replay = "replay --log @/l.EXT --loop rate --controller AP";
    // 1. Parameters outside their domain: named, exit 2 (was a panic in f64::clamp).
    let patched: Vec<(&str, &str, &str, f32, &str)> = vec![
        (
            "ulg",
            "px4",
            "MC_RR_INT_LIM",
            -1.0,
            "must be a finite number >= 0",
        ),
        (
            "ulg",
            "px4",
            "MC_PR_INT_LIM",
            f32::NAN,
            "must be a finite number",
        ),
        (
            "ulg",
            "px4",
            "MC_YR_INT_LIM",
            f32::INFINITY,
            "must be a finite number",
        ),
        (
            "ulg",
            "px4",
            "MC_ROLLRATE_P",
            f32::NAN,
            "must be a finite number",
        ),
        (
            "bin",
            "ardupilot",
            "RATE_RLL_IMAX",
            -1.0,
            "must be a finite number >= 0",
        ),
        (
            "bin",
            "ardupilot",
            "RATE_PIT_IMAX",
            f32::NAN,
            "must be a finite number",
        ),
        (
            "bin",
            "ardupilot",
            "RATE_YAW_IMAX",
            -0.5,
            "must be a finite number >= 0",
        ),
    ];
    for (ext, autopilot, param, value, want) in patched {
        let bytes = match ext {
            "ulg" => ulog_with_param(&px4, param, value),
            _ => dataflash_with_param(&ap, param, value),
        };
        let file = format!("l.{ext}");
        for args in [collect, replay] {
            v.push(bin_case(
                &format!("{autopilot} param {param}={value} ({})", &args[..7]),
                &file,
                bytes.clone(),
                &args.replace("EXT", ext).replace("AP", autopilot),
                &[&file, param, want],
            ));
        }
    }
    // 2. A name defined twice with another layout (was an index out of bounds).
    v.push(bin_case(
        "dataflash: RATE defined twice",
        "l.bin",
        dataflash_rate_twice(&ap),
        &collect.replace("EXT", "bin"),
        &["l.bin", "offset", "`RATE` again"],
    ));
    // 3. The memory bomb: refused at the subscription that passes the stated bound.
    for subs in [256, 700] {
        v.push(bin_case(
            &format!("ulog: {subs} subscriptions to a 60,000-element format"),
            "l.ulg",
            ulog_bomb(subs),
            &collect.replace("EXT", "ulg"),
            &["l.ulg", "offset", "MiB"],
        ));
    }
    // 9. Names the readers would refuse are refused when given.
    let csv = b"a,b,y\n0,0,0\n1,0,1\n0,1,1\n1,1,2\n0.5,0.5,1\n".to_vec();
    for (what, name) in [("a tab", "a\tb"), ("300 characters", &"n".repeat(300)[..])] {
        v.push(Case {
            name: format!("train --name with {what}"),
            files: vec![("d.csv".into(), csv.clone())],
            args: vec![
                "train".into(),
                "--data".into(),
                "@/d.csv".into(),
                "--mfs".into(),
                "2,2".into(),
                "--epochs".into(),
                "2".into(),
                "--name".into(),
                name.into(),
                "--out".into(),
                "@/out.json".into(),
            ],
            expect: vec!["--name".into()],
        });
    }
    // 4. An initial model read by name: a CSV without its inputs' names is refused.
    v.push(Case {
        name: "train --init-model on columns it does not name".into(),
        files: vec![("d.csv".into(), b"p,q,y\n0,0,0\n1,1,2\n".to_vec())],
        args: "train --data @/d.csv --init-model %/datasets/models/altitude-imitation.json --epochs 1 --out @/out.json"
            .split_whitespace()
            .map(str::to_string)
            .collect(),
        expect: vec!["d.csv".into(), "reads its inputs by name".into()],
    });
    v
}

/// Runs `anfis` with a time limit: `None` when it had to be killed.
fn anfis_within(args: &[&str], secs: u64) -> Option<std::process::Output> {
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_anfis"))
        .args(args)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let start = std::time::Instant::now();
    while start.elapsed().as_secs() < secs {
        if child.try_wait().unwrap().is_some() {
            return Some(child.wait_with_output().unwrap());
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    let _ = child.kill();
    let _ = child.wait();
    None
}

#[test]
fn fifos_are_refused_not_waited_on() {
    let dir = tmpdir("fifo");
    let fifo = dir.join("f.csv");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    if !made.is_ok_and(|s| s.success()) {
        eprintln!("note: no mkfifo here; the FIFO test did not run");
        return;
    }
    let good = dir.join("g.csv");
    std::fs::write(&good, "a,b,y\n0,0,0\n1,0,1\n0,1,1\n1,1,2\n").unwrap();
    let model = dir.join("m.json");
    let o = anfis(&[
        "train",
        "--data",
        s(&good),
        "--mfs",
        "2,2",
        "--epochs",
        "1",
        "--out",
        s(&model),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = dir.join("out.json");
    for args in [
        vec!["train", "--data", s(&fifo), "--out", s(&out)],
        vec![
            "train",
            "--data",
            s(&good),
            "--validation",
            s(&fifo),
            "--mfs",
            "2,2",
            "--out",
            s(&out),
        ],
        vec!["eval", "--model", s(&model), "--input", s(&fifo)],
        vec!["eval", "--model", s(&fifo), "--input", s(&good)],
        vec![
            "collect",
            "--from-log",
            s(&fifo),
            "--loop",
            "rate",
            "--out-dir",
            s(&dir.join("o")),
        ],
    ] {
        let o = anfis_within(&args, 30).unwrap_or_else(|| panic!("{args:?} waited on the FIFO"));
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains("f.csv") && err.contains("not a regular file"),
            "{args:?}: {err}"
        );
        assert!(
            !out.exists() && !dir.join("o").exists(),
            "{args:?} wrote output"
        );
    }
}

#[test]
fn an_init_model_binds_columns_by_name() {
    let dir = tmpdir("init-by-name");
    let rows: Vec<[f64; 3]> = (0..60)
        .map(|k| {
            let t = k as f64 / 59.0;
            [t, (3.0 * t).sin(), t * t]
        })
        .collect();
    let y = |r: &[f64; 3]| r[0] + 2.0 * r[1] - r[2];
    let mut abc = String::from("a,b,c,y\n");
    let mut cab = String::from("c,a,b,y\n");
    for r in &rows {
        abc += &format!("{},{},{},{}\n", r[0], r[1], r[2], y(r));
        cab += &format!("{},{},{},{}\n", r[2], r[0], r[1], y(r));
    }
    std::fs::write(dir.join("abc.csv"), abc).unwrap();
    std::fs::write(dir.join("cab.csv"), cab).unwrap();
    let init = dir.join("init.json");
    let o = anfis(&[
        "genfis",
        "--data",
        s(&dir.join("abc.csv")),
        "--method",
        "grid",
        "--mfs",
        "2,2,2",
        "--out",
        s(&init),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let train = |data: &str, out: &str| {
        let o = anfis(&[
            "train",
            "--data",
            s(&dir.join(data)),
            "--init-model",
            s(&init),
            "--epochs",
            "3",
            "--out",
            s(&dir.join(out)),
        ]);
        assert!(
            o.status.success(),
            "{data}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let m: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join(out)).unwrap()).unwrap();
        m["fis"].clone()
    };
    // The same data with its columns reordered trains the same system, inputs a, b, c.
    assert_eq!(train("abc.csv", "1.json"), train("cab.csv", "2.json"));
}

#[test]
fn non_finite_log_samples_are_dropped_and_counted() {
    let dir = tmpdir("log-nan");
    let px4 = std::fs::read(shared_log("px4/sitl_px4_events.ulg")).unwrap();
    let clean_out = dir.join("clean");
    let clean = dir.join("clean.ulg");
    std::fs::write(&clean, &px4).unwrap();
    let bad = dir.join("nan.ulg");
    let bytes = ulog_with_samples(&px4, "vehicle_angular_velocity", "xyz", 25, f32::NAN);
    let bytes = ulog_with_samples(&bytes, "vehicle_torque_setpoint", "xyz", 5, f32::INFINITY);
    std::fs::write(&bad, bytes).unwrap();
    let out = dir.join("out");
    for (log, o) in [(&clean, &clean_out), (&bad, &out)] {
        let r = anfis(&[
            "collect",
            "--from-log",
            s(log),
            "--loop",
            "rate",
            "--out-dir",
            s(o),
            "--json",
        ]);
        assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    }
    let manifest = |d: &Path| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(d.join("manifest.json")).unwrap()).unwrap()
    };
    let (m, c) = (manifest(&out), manifest(&clean_out));
    assert_eq!(m["source"], "log");
    assert_eq!(c["nonfinite_rows"], 0);
    let dropped = m["nonfinite_rows"].as_u64().unwrap();
    // Rows are the controller outputs joined to their rate sample: a NaN rate sample that
    // no output was computed from drops nothing.
    assert!(dropped > 0, "{dropped} dropped");
    for axis in ["roll", "pitch", "yaw"] {
        let text = std::fs::read_to_string(out.join(format!("rate_{axis}.csv"))).unwrap();
        assert!(
            !text.to_lowercase().contains("nan") && !text.contains("inf"),
            "{axis}: a non-finite value was written"
        );
        let sha = &m["files"][format!("rate_{axis}.csv")]["sha256"];
        assert_eq!(sha.as_str().map(str::len), Some(64), "{axis}: no SHA-256");
    }
    // The datasets train; an edited one is refused, as a sweep's is.
    let model = dir.join("m.json");
    let data = out.join("rate_roll.csv");
    let t = |d: &Path| {
        anfis(&[
            "train",
            "--data",
            s(d),
            "--mfs",
            "2,2,2",
            "--epochs",
            "1",
            "--out",
            s(&model),
        ])
    };
    assert!(t(&data).status.success());
    let text = std::fs::read_to_string(&data).unwrap();
    let cut: String = text
        .lines()
        .take(text.lines().count() - 1)
        .map(|l| format!("{l}\n"))
        .collect();
    std::fs::write(&data, cut).unwrap();
    std::fs::remove_file(&model).unwrap();
    let o = t(&data);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("rate_roll.csv") && err.contains("SHA-256"),
        "{err}"
    );
    assert!(!model.exists());
}

#[test]
fn a_failing_pipeline_leaves_its_output_directory_as_it_found_it() {
    let dir = tmpdir("pipeline-stage");
    let px4 = std::fs::read(shared_log("px4/sitl_px4_events.ulg")).unwrap();
    // Every roll output non-finite: collect writes the other axes, training roll fails.
    let n = ulog_data(&px4, "vehicle_torque_setpoint").len();
    let bad = ulog_with_samples(&px4, "vehicle_torque_setpoint", "xyz", n, f32::NAN);
    std::fs::write(dir.join("l.ulg"), bad).unwrap();
    std::fs::write(
        dir.join("p.json"),
        r#"{"log": {"file": "l.ulg", "loop": "rate"}, "train": {"mfs": 2, "epochs": 2}}"#,
    )
    .unwrap();
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    for f in SENTINELS {
        let p = out.join(f);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(&p, "sentinel").unwrap();
    }
    let before = super::snapshot(&dir);
    let o = anfis(&[
        "pipeline",
        "--config",
        s(&dir.join("p.json")),
        "--out-dir",
        s(&out),
        "--quiet",
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert_eq!(
        super::snapshot(&dir),
        before,
        "the output directory changed: {err}"
    );
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left.len(), 3, "a stage was left behind: {left:?}");
}

#[test]
fn duplicate_mf_names_read_from_fis_as_rules_by_index() {
    let dir = tmpdir("dup-mf-names");
    // juggler.fis's shape: every output MF of one name (MATLAB ships it so; .fis rules
    // refer to MFs by index).
    let named = std::fs::read_to_string(root().join("tests/data/tipper.fis")).unwrap();
    let dup = named
        .replacen("'cheap'", "'out1mf'", 1)
        .replacen("'average'", "'out1mf'", 1)
        .replacen("'generous'", "'out1mf'", 1)
        .replacen("'good'", "'poor'", 1);
    assert_ne!(dup, named);
    std::fs::write(dir.join("named.fis"), &named).unwrap();
    std::fs::write(dir.join("dup.fis"), &dup).unwrap();
    std::fs::write(
        dir.join("in.csv"),
        "service,food\n0,0\n3,7\n5,5\n9,2\n10,10\n",
    )
    .unwrap();
    let eval = |m: &str| {
        let o = anfis(&[
            "eval",
            "--model",
            s(&dir.join(m)),
            "--input",
            s(&dir.join("in.csv")),
        ]);
        assert!(
            o.status.success(),
            "{m}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        (
            String::from_utf8_lossy(&o.stdout).into_owned(),
            String::from_utf8_lossy(&o.stderr).into_owned(),
        )
    };
    let (a, _) = eval("named.fis");
    let (b, warn) = eval("dup.fis");
    assert_eq!(a, b, "renaming MFs changed what the rules select");
    assert!(warn.contains("by index"), "no warning: {warn}");
    // .fis can write it back; FLL, whose rules name MFs, refuses it.
    let o = anfis(&[
        "export",
        "--model",
        s(&dir.join("dup.fis")),
        "--format",
        "fis",
        "--out",
        s(&dir.join("back.fis")),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let fll = dir.join("dup.fll");
    let o = anfis(&[
        "export",
        "--model",
        s(&dir.join("dup.fis")),
        "--format",
        "fll",
        "--out",
        s(&fll),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("names must be unique in FLL"), "{err}");
    assert!(!fll.exists());
}
