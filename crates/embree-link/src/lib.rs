//! Finds Embree 4 from a build script and tells cargo where to link it and where the
//! programs will find it at run time (an rpath), so that `cargo build` and `cargo test`
//! need no environment. Order: `$EMBREE_DIR`; the project's own copy in `.deps/embree4`
//! (made by `scripts/provision-embree.sh`, which `make` runs); a system install.

use std::path::{Path, PathBuf};

fn has_embree(prefix: &Path) -> bool {
    prefix.join("include/embree4/rtcore.h").exists() && prefix.join("lib/libembree4.so").exists()
}

/// The Embree 4 prefix, or `None` when only the system linker paths apply.
pub fn locate() -> Result<Option<PathBuf>, String> {
    if let Some(dir) = std::env::var_os("EMBREE_DIR") {
        let dir = PathBuf::from(dir);
        return if has_embree(&dir) {
            Ok(Some(dir))
        } else {
            Err(format!("EMBREE_DIR={} has no include/embree4/rtcore.h and lib/libembree4.so", dir.display()))
        };
    }
    let manifest = PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").unwrap_or_default());
    for ancestor in manifest.ancestors() {
        let local = ancestor.join(".deps/embree4");
        if local.join(".complete").exists() && has_embree(&local) {
            return Ok(Some(local));
        }
    }
    for system in ["/usr/lib/x86_64-linux-gnu", "/usr/lib/aarch64-linux-gnu", "/usr/lib", "/usr/local/lib"] {
        if Path::new(system).join("libembree4.so").exists() {
            return Ok(None);
        }
    }
    Err("Embree 4 not found: run scripts/provision-embree.sh (make does), or set EMBREE_DIR".to_owned())
}

/// Prints the cargo directives; panics with a clear message when Embree 4 is missing.
pub fn emit() {
    println!("cargo:rerun-if-env-changed=EMBREE_DIR");
    match locate() {
        Ok(Some(prefix)) => {
            let lib = prefix.join("lib");
            println!("cargo:rerun-if-changed={}", lib.display());
            println!("cargo:rustc-link-search=native={}", lib.display());
            println!("cargo:rustc-link-arg=-Wl,-rpath,{}", lib.display());
        }
        Ok(None) => {}
        Err(message) => panic!("{message}"),
    }
}
