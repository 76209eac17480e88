//! Gives the shared library a soname that carries the ABI version.
fn main() {
    const ABI_VERSION: &str = "1";
    if std::env::var("CARGO_CFG_TARGET_OS").as_deref() == Ok("linux") {
        println!("cargo:rustc-cdylib-link-arg=-Wl,-soname,libaniso.so.{ABI_VERSION}");
    }
    println!("cargo:rerun-if-changed=build.rs");
}
