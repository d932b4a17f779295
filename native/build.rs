// Records the target and host triples so `anfis verify` can ask the cc crate for the
// right C compiler at run time, when it builds the generated firmware to fly it.
fn main() {
    for key in ["TARGET", "HOST"] {
        let v = std::env::var(key).unwrap_or_default();
        println!("cargo:rustc-env=ANFIS_BUILD_{key}={v}");
    }
    println!("cargo:rerun-if-changed=build.rs");
}
