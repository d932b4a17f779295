//! The flight-log readers on files built byte by byte (values known exactly), and the
//! fit measure's identities.

use std::path::Path;

use anfis_flight::flightlog::rate::fit;
use anfis_flight::flightlog::{dataflash, ulog};

fn msg(kind: u8, payload: &[u8]) -> Vec<u8> {
    let mut m = (payload.len() as u16).to_le_bytes().to_vec();
    m.push(kind);
    m.extend_from_slice(payload);
    m
}

fn tiny_ulog() -> Vec<u8> {
    let mut b = ulog::MAGIC.to_vec();
    b.push(1);
    b.extend_from_slice(&0u64.to_le_bytes());
    b.extend(msg(b'F', b"inner:int16_t a;uint8_t[2] _padding0;"));
    b.extend(msg(
        b'F',
        b"topic_x:uint64_t timestamp;float[2] v;inner n;char[3] s;",
    ));
    let mut p = vec![10u8];
    p.extend_from_slice(b"float MC_X");
    p.extend_from_slice(&1.5f32.to_le_bytes());
    b.extend(msg(b'P', &p));
    let mut a = vec![1u8];
    a.extend_from_slice(&7u16.to_le_bytes());
    a.extend_from_slice(b"topic_x");
    b.extend(msg(b'A', &a));
    for k in 0..3u64 {
        let mut d = 7u16.to_le_bytes().to_vec();
        d.extend_from_slice(&(1000 * k).to_le_bytes());
        d.extend_from_slice(&(k as f32).to_le_bytes());
        d.extend_from_slice(&(-2.5f32).to_le_bytes());
        d.extend_from_slice(&(-(k as i16) - 1).to_le_bytes());
        d.extend_from_slice(&[0, 0, b'a', b'b', b'c']);
        b.extend(msg(b'D', &d));
    }
    b
}

#[test]
fn ulog_fields_arrays_nesting_and_parameters() {
    let l = ulog::parse(Path::new("t.ulg"), &tiny_ulog()).unwrap();
    let t = &l.topics["topic_x.1"];
    assert_eq!(t.fields, ["timestamp", "v[0]", "v[1]", "n.a"]);
    assert_eq!(t.column("timestamp").unwrap(), [0.0, 1000.0, 2000.0]);
    assert_eq!(t.column("v[0]").unwrap(), [0.0, 1.0, 2.0]);
    assert_eq!(t.column("v[1]").unwrap(), [-2.5; 3]);
    assert_eq!(t.column("n.a").unwrap(), [-1.0, -2.0, -3.0]);
    assert_eq!(l.params["MC_X"], 1.5);
}

#[test]
fn ulog_refusals_name_the_offset() {
    let good = tiny_ulog();
    let p = Path::new("t.ulg");
    let cut = ulog::parse(p, &good[..good.len() - 4])
        .unwrap_err()
        .to_string();
    assert!(cut.contains("offset") && cut.contains("truncated"), "{cut}");
    let mut lie = good.clone();
    // The first format's size field claims more than the file holds.
    lie[16] = 0xff;
    lie[17] = 0xff;
    assert!(ulog::parse(p, &lie)
        .unwrap_err()
        .to_string()
        .contains("at offset 16"));
    let mut huge = ulog::MAGIC.to_vec();
    huge.extend_from_slice(&[1; 9]);
    huge.extend(msg(b'F', b"big:float[999999999] v;"));
    let mut a = vec![0u8, 1, 0];
    a.extend_from_slice(b"big");
    huge.extend(msg(b'A', &a));
    let e = ulog::parse(p, &huge).unwrap_err().to_string();
    assert!(e.contains("too large"), "{e}");
    assert!(ulog::parse(p, b"ULog").is_err());
}

fn df_fmt(ty: u8, len: u8, name: &str, format: &str, cols: &str) -> Vec<u8> {
    let mut b = vec![0xA3, 0x95, 128, ty, len];
    let pad = |s: &str, n: usize| {
        let mut v = s.as_bytes().to_vec();
        v.resize(n, 0);
        v
    };
    b.extend(pad(name, 4));
    b.extend(pad(format, 16));
    b.extend(pad(cols, 64));
    b
}

#[test]
fn dataflash_scaling_parameters_and_time() {
    let mut b = df_fmt(128, 89, "FMT", "BBnNZ", "Type,Length,Name,Format,Columns");
    b.extend(df_fmt(9, 3 + 4 + 2 + 4, "RATE", "Ice", "TimeMS,Deg,Big"));
    b.extend(df_fmt(10, 3 + 16 + 4, "PARM", "Nf", "Name,Value"));
    for k in 0..2u32 {
        b.extend([0xA3, 0x95, 9]);
        b.extend((100 * k).to_le_bytes());
        b.extend((-1234i16).to_le_bytes());
        b.extend(250_000i32.to_le_bytes());
    }
    b.extend([0xA3, 0x95, 10]);
    let mut name = b"RATE_RLL_P".to_vec();
    name.resize(16, 0);
    b.extend(name);
    b.extend(0.25f32.to_le_bytes());
    let l = dataflash::parse(Path::new("t.bin"), &b).unwrap();
    let t = &l.topics["RATE"];
    assert_eq!(t.column("Deg").unwrap(), [-12.34, -12.34]);
    assert_eq!(t.column("Big").unwrap(), [2500.0, 2500.0]);
    assert_eq!(t.column("timestamp").unwrap(), [0.0, 100_000.0]);
    assert_eq!(l.params["RATE_RLL_P"], 0.25);
    // A FMT whose length disagrees with its format, and a cut message.
    let mut lie = df_fmt(128, 89, "FMT", "BBnNZ", "Type,Length,Name,Format,Columns");
    lie.extend(df_fmt(9, 40, "RATE", "Ice", "TimeMS,Deg,Big"));
    let e = dataflash::parse(Path::new("t.bin"), &lie)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("at offset 89") && e.contains("says 40 bytes"),
        "{e}"
    );
    let e = dataflash::parse(Path::new("t.bin"), &b[..b.len() - 2])
        .unwrap_err()
        .to_string();
    assert!(e.contains("truncated"), "{e}");
}

#[test]
fn fit_identities() {
    let y = [1.0, 2.0, 3.0, 4.0];
    let f = fit(&y, &y, &[true; 4]);
    assert_eq!((f.r2, f.rmse, f.max_abs, f.n), (1.0, 0.0, 0.0, 4));
    let mean = [2.5; 4];
    assert_eq!(fit(&y, &mean, &[true; 4]).r2, 0.0);
    let f = fit(&y, &[1.0, 2.0, 3.0, 6.0], &[true, true, true, false]);
    assert_eq!((f.r2, f.n), (1.0, 3));
}
