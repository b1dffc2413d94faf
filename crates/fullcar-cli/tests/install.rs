//! `cargo install --path crates/fullcar-cli` as a new user runs it: `.ci/run` installs the
//! release build into a temporary root and names it in `FULLCAR_INSTALL_ROOT`; this test then
//! runs the README's quick start, command by command, from another directory with only that
//! root's `bin` added to `PATH`, and checks that the FMU the installed `fullcar` writes
//! carries the FMI library it embeds (nothing lies beside the installed executable).
//!
//! Ignored by `cargo test` (it needs the install): `.ci/run` runs it with `--ignored`.

use std::path::{Path, PathBuf};

/// The commands of the README's "Quick start" block.
fn quick_start(readme: &str) -> Vec<String> {
    let start = readme
        .find("## Quick start")
        .expect("a Quick start section");
    let block = &readme[start..];
    let open = block.find("```sh\n").expect("its sh block") + 6;
    let close = open + block[open..].find("```").unwrap();
    block[open..close]
        .lines()
        .map(|line| match line.find("  #") {
            Some(i) => line[..i].trim(),
            None => line.trim(),
        })
        .filter(|line| line.starts_with("fullcar "))
        .map(String::from)
        .collect()
}

#[test]
#[cfg(target_os = "linux")]
#[ignore = "needs `cargo install` into FULLCAR_INSTALL_ROOT; .ci/run runs it"]
fn the_installed_fullcar_runs_the_quick_start_from_another_directory() {
    let root = PathBuf::from(
        std::env::var_os("FULLCAR_INSTALL_ROOT").expect("FULLCAR_INSTALL_ROOT names the install"),
    );
    let bin = root.join("bin");
    let installed = bin.join("fullcar");
    assert!(installed.is_file(), "{} installed", installed.display());
    let others: Vec<_> = std::fs::read_dir(&bin)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(others, ["fullcar"], "the install is the executable alone");
    let workspace = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let commands = quick_start(&std::fs::read_to_string(workspace.join("README.md")).unwrap());
    assert_eq!(commands.len(), 5, "{commands:?}");
    assert!(
        commands.iter().any(|c| c.starts_with("fullcar fmu ")),
        "{commands:?}"
    );
    let dir = tempfile::tempdir().unwrap();
    let path = format!(
        "{}:{}",
        bin.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let found = std::process::Command::new("sh")
        .args(["-c", "command -v fullcar"])
        .env("PATH", &path)
        .output()
        .unwrap();
    assert_eq!(
        String::from_utf8_lossy(&found.stdout).trim(),
        installed.display().to_string(),
        "the installed fullcar is the one on PATH"
    );
    for command in &commands {
        let output = std::process::Command::new("sh")
            .args(["-c", command])
            .current_dir(dir.path())
            .env("PATH", &path)
            .env_remove("FULLCAR_FMI_LIBRARY")
            .output()
            .unwrap();
        assert!(
            output.status.success(),
            "`{command}` failed: {}",
            String::from_utf8_lossy(&output.stderr)
        );
    }
    // What the quick start says it writes.
    for file in [
        "results/summary.md",
        "results/findings.json",
        "run.csv",
        "run.png",
        "speed.csv",
        "speed.png",
        "best.toml",
        "best.fmu",
    ] {
        assert!(dir.path().join(file).is_file(), "{file}");
    }
    // The FMU holds the embedded library: a shared library exporting the FMI 2.0 functions.
    let fmu = std::fs::File::open(dir.path().join("best.fmu")).unwrap();
    let mut archive = zip::ZipArchive::new(fmu).unwrap();
    let mut library = archive.by_name("binaries/linux64/fullcar_fmi.so").unwrap();
    let mut bytes = Vec::new();
    std::io::Read::read_to_end(&mut library, &mut bytes).unwrap();
    assert_eq!(&bytes[..4], b"\x7fELF");
    for symbol in [&b"fmi2DoStep"[..], b"fmi2Instantiate", b"fmi3DoStep"] {
        assert!(
            bytes.windows(symbol.len()).any(|w| w == symbol),
            "exports {symbol:?}"
        );
    }
}
