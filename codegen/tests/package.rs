//! The files around generated modules: golden outputs, and names that are refused.

use anfis_codegen::package::{c_ffi_shim, rust_crate, rust_ffi_crate};

use crate::golden;

fn names() -> Vec<String> {
    vec!["altitude_eval".into(), "attitude_lut".into()]
}

#[test]
fn package_files_match_their_goldens() {
    for (file, text) in rust_crate("anfis-generated", &names()).unwrap() {
        golden(&format!("package/crate/{file}"), &text);
    }
    golden("package/ffi_shim.c", &c_ffi_shim(&names()).unwrap());
    let modules = vec![
        (
            "altitude_eval".to_string(),
            "/gen/rust/src/altitude_eval.rs".to_string(),
        ),
        (
            "attitude_lut".to_string(),
            "C:\\gen \"x\"\\attitude_lut.rs".to_string(),
        ),
    ];
    for (file, text) in rust_ffi_crate("anfis_ffi", &modules).unwrap() {
        golden(&format!("package/ffi_crate/{file}"), &text);
    }
}

#[test]
fn module_paths_are_escaped_as_rust_literals() {
    let modules = vec![("m".to_string(), "a\"b\\c\nd".to_string())];
    let lib = &rust_ffi_crate("p", &modules).unwrap()[1].1;
    assert!(lib.contains(r#"#[path = "a\"b\\c\nd"]"#), "{lib}");
}

#[test]
fn bad_names_are_refused() {
    assert!(rust_crate("anfis-generated", &["x;y".to_string()]).is_err());
    assert!(rust_crate("bad name", &names()).is_err());
    assert!(c_ffi_shim(&["*/ int x; /*".to_string()]).is_err());
    assert!(c_ffi_shim(&[]).is_err());
    assert!(rust_ffi_crate("p", &[("fn".to_string(), "x.rs".to_string())]).is_err());
}
