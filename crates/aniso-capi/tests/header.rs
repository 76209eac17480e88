//! The checked-in header is what cbindgen generates, and its version macros match Cargo.toml.
//! `make header` (ANISO_BLESS=1) rewrites it.

use std::path::PathBuf;

fn generated() -> String {
    let crate_dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(crate_dir.join("cbindgen.toml")).expect("cbindgen.toml parses");
    let bindings = cbindgen::Builder::new()
        .with_crate(&crate_dir)
        .with_config(config)
        .generate()
        .expect("cbindgen generates the header");
    let mut text = Vec::new();
    bindings.write(&mut text);
    String::from_utf8(text).expect("the header is UTF-8")
}

#[test]
fn checked_in_header_is_current() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../include/aniso.h");
    let fresh = generated();
    if std::env::var_os("ANISO_BLESS").is_some() {
        std::fs::write(&path, &fresh).expect("include/aniso.h is writable");
        return;
    }
    let current = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(current == fresh, "include/aniso.h differs from what cbindgen generates: run `make header` and commit it");
}

#[test]
fn version_macros_match_cargo() {
    let header = generated();
    for (name, value) in [
        ("ANISO_VERSION_MAJOR", env!("CARGO_PKG_VERSION_MAJOR")),
        ("ANISO_VERSION_MINOR", env!("CARGO_PKG_VERSION_MINOR")),
        ("ANISO_VERSION_PATCH", env!("CARGO_PKG_VERSION_PATCH")),
    ] {
        assert!(header.contains(&format!("#define {name} {value}\n")), "{name} must be {value}");
    }
    assert_eq!(aniso::version::ANISO_VERSION_MAJOR.to_string(), env!("CARGO_PKG_VERSION_MAJOR"));
    assert_eq!(aniso::version::ANISO_VERSION_MINOR.to_string(), env!("CARGO_PKG_VERSION_MINOR"));
    assert_eq!(aniso::version::ANISO_VERSION_PATCH.to_string(), env!("CARGO_PKG_VERSION_PATCH"));
}

/// Every function the header declares is in the plugin table (a field documented with its
/// name), except `aniso_plugin` itself and `aniso_version_string`, whose value the table holds
/// as `version`: a host that only `dlopen`s the library reaches the whole ABI.
#[test]
fn the_plugin_table_lists_every_function() {
    let header = std::fs::read_to_string(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../include/aniso.h"))
        .expect("include/aniso.h exists");
    let table_start = header.find("typedef struct AnisoPlugin").expect("the header has the plugin table");
    let table = &header[table_start..table_start + header[table_start..].find("} AnisoPlugin;").expect("table ends")];
    let outside = header[..table_start].to_owned() + &header[table_start + table.len()..];
    // `aniso_name(` outside the table: a declared function.
    let mut declared: Vec<&str> = outside
        .match_indices("aniso_")
        .filter_map(|(at, _)| {
            let rest = &outside[at..];
            let end = rest.find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))?;
            rest[end..].starts_with('(').then(|| &rest[..end])
        })
        .collect();
    declared.sort_unstable();
    declared.dedup();
    assert!(declared.len() >= 16, "{declared:?}");
    let missing: Vec<&&str> = declared
        .iter()
        .filter(|name| !matches!(**name, "aniso_plugin" | "aniso_version_string"))
        .filter(|name| !table.contains(&format!("// `{name}`.")))
        .collect();
    assert!(missing.is_empty(), "functions missing from the plugin table: {missing:?}");
    assert!(table.contains("`aniso_version_string`"), "the table holds the version string");
}
