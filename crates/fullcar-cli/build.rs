//! A release build embeds the FMU's binary (the `fullcar-fmi` cdylib) in `fullcar`, so that
//! `cargo install --path crates/fullcar-cli` gives a `fullcar fmu` that needs no file beside
//! it. The library is built by a nested cargo into this build's own directory (the outer
//! build holds its target directory's lock), in release, from the workspace's lock file.
//! Debug builds (the tests) skip it: `fullcar fmu` then reads the library cargo builds beside
//! the executable. `FULLCAR_NO_EMBED=1` skips it in release too. `FULLCAR_FMI_LINKER=PATH`
//! links the library with that linker (`python/tools/zig-cc`: against glibc 2.17, so that the
//! FMU loads on older Linux than the build machine's).

use std::path::{Path, PathBuf};
use std::process::Command;

fn main() {
    let manifest = PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").unwrap_or_default());
    let fmi = manifest.join("../fullcar-fmi");
    println!("cargo::rustc-check-cfg=cfg(embedded_fmi)");
    println!("cargo:rerun-if-env-changed=FULLCAR_NO_EMBED");
    println!("cargo:rerun-if-env-changed=FULLCAR_FMI_LINKER");
    println!("cargo:rerun-if-changed=build.rs");
    let release = std::env::var("PROFILE").is_ok_and(|p| p == "release");
    let skip = std::env::var_os("FULLCAR_NO_EMBED").is_some_and(|v| v == "1");
    if !release || skip || !fmi.join("Cargo.toml").is_file() {
        return;
    }
    for dir in [
        "../fullcar-fmi/src",
        "../fullcar/src",
        "../fullcar-fmi/Cargo.toml",
        "../fullcar/Cargo.toml",
    ] {
        println!("cargo:rerun-if-changed={}", manifest.join(dir).display());
    }
    let out = PathBuf::from(std::env::var_os("OUT_DIR").unwrap_or_default());
    let target = out.join("fmi-target");
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut nested = Command::new(cargo);
    if let Some(linker) = std::env::var_os("FULLCAR_FMI_LINKER") {
        let target = std::env::var("TARGET").unwrap_or_default();
        let variable = format!(
            "CARGO_TARGET_{}_LINKER",
            target.to_uppercase().replace(['-', '.'], "_")
        );
        nested.env(variable, linker);
    }
    let status = nested
        .args([
            "build",
            "--release",
            "--lib",
            "--locked",
            "-p",
            "fullcar-fmi",
        ])
        .arg("--manifest-path")
        .arg(manifest.join("../../Cargo.toml"))
        .arg("--target-dir")
        .arg(&target)
        .env_remove("CARGO_TARGET_DIR")
        .env_remove("CARGO_BUILD_TARGET_DIR")
        .status();
    match status {
        Ok(s) if s.success() => {}
        other => {
            println!(
                "cargo:warning=the FMU's binary was not built for embedding ({other:?}); `fullcar fmu` will look for it beside the executable"
            );
            return;
        }
    }
    let name = library_name();
    let built = target.join("release").join(&name);
    if !Path::new(&built).is_file() {
        println!(
            "cargo:warning=no {} after building fullcar-fmi",
            built.display()
        );
        return;
    }
    println!("cargo:rustc-cfg=embedded_fmi");
    println!("cargo:rustc-env=FULLCAR_EMBEDDED_FMI={}", built.display());
}

/// The cdylib's file name on the platform being built for.
fn library_name() -> String {
    match std::env::var("CARGO_CFG_TARGET_OS").as_deref() {
        Ok("windows") => "fullcar_fmi.dll".into(),
        Ok("macos") => "libfullcar_fmi.dylib".into(),
        _ => "libfullcar_fmi.so".into(),
    }
}
