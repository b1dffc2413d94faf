//! `fullcar fmu`: the car as a Functional Mock-up Unit for other simulators (FMI 2.0
//! co-simulation).

use std::io::Write;
use std::path::PathBuf;

use clap::Args;

use super::ModelArgs;
use crate::output::OutputFiles;

pub const EXAMPLES: &str = "Examples:
  fullcar fmu --out car.fmu                               # Table 1's car
  fullcar fmu --contact unilateral --out unilateral.fmu   # wheels that leave the road
  fullcar fmu --config examples/car.toml --control lqr --out active.fmu
  fullcar fmu --fmi-version 3 --out car3.fmu              # FMI 3.0
  python -c \"from fmpy.validation import validate_fmu; print(validate_fmu('car.fmu'))\"";

#[derive(Debug, Args)]
pub struct FmuArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// Write the FMU here (a zip archive: modelDescription.xml, the binary, the car).
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
    /// The FMI version: 2 (2.0, which every importer reads) or 3 (3.0).
    #[arg(long, default_value = "2", value_name = "N", value_parser = ["2", "3"])]
    fmi_version: String,
}

/// FMI 3.0's platform tuple of this build.
fn platform_tuple() -> Option<&'static str> {
    let arch = if cfg!(target_arch = "x86_64") {
        "x86_64"
    } else if cfg!(target_arch = "aarch64") {
        "aarch64"
    } else {
        return None;
    };
    let os = if cfg!(target_os = "linux") {
        "linux"
    } else if cfg!(target_os = "macos") {
        "darwin"
    } else if cfg!(target_os = "windows") {
        "windows"
    } else {
        return None;
    };
    Some(match (arch, os) {
        ("x86_64", "linux") => "x86_64-linux",
        ("aarch64", "linux") => "aarch64-linux",
        ("x86_64", "darwin") => "x86_64-darwin",
        ("aarch64", "darwin") => "aarch64-darwin",
        ("x86_64", "windows") => "x86_64-windows",
        _ => return None,
    })
}

/// The FMI 2.0 platform directory and the binary's file extension of this build.
fn platform() -> Option<(&'static str, &'static str)> {
    let bits64 = cfg!(target_pointer_width = "64");
    if cfg!(target_os = "linux") {
        Some((if bits64 { "linux64" } else { "linux32" }, "so"))
    } else if cfg!(target_os = "macos") {
        Some(("darwin64", "dylib"))
    } else if cfg!(target_os = "windows") {
        Some((if bits64 { "win64" } else { "win32" }, "dll"))
    } else {
        None
    }
}

/// The FMU's binary as a release build embeds it (see `build.rs`), if it does.
#[cfg(embedded_fmi)]
const EMBEDDED: Option<&[u8]> = Some(include_bytes!(env!("FULLCAR_EMBEDDED_FMI")));
#[cfg(not(embedded_fmi))]
const EMBEDDED: Option<&[u8]> = None;

/// The FMU's binary: `FULLCAR_FMI_LIBRARY`, or the library cargo builds beside this executable
/// (else the one a release build embeds).
fn library(extension: &str) -> anyhow::Result<PathBuf> {
    if let Some(path) = std::env::var_os("FULLCAR_FMI_LIBRARY") {
        return Ok(PathBuf::from(path));
    }
    let name = if extension == "dll" {
        format!("{}.dll", fullcar_fmi::MODEL_IDENTIFIER)
    } else {
        format!("lib{}.{extension}", fullcar_fmi::MODEL_IDENTIFIER)
    };
    let exe = std::env::current_exe()?;
    let dir = exe.parent().map(PathBuf::from).unwrap_or_default();
    for candidate in [dir.join(&name), dir.join("deps").join(&name)] {
        if candidate.is_file() {
            return Ok(candidate);
        }
    }
    Err(crate::output::OutputError {
        path: dir.join(&name),
        source: std::io::Error::other(
            "the FMU's binary is not built beside fullcar, nor built into it (a debug build): build it with `cargo build --release -p fullcar-fmi` (or name it with FULLCAR_FMI_LIBRARY)",
        ),
    }
    .into())
}

/// The largest FMU binary read: far above the few megabytes the library is, so that
/// `/dev/zero` or a runaway file is refused instead of filling memory.
const MAX_LIBRARY_BYTES: u64 = 256 << 20;

/// The FMU's binary, read whole (a failed read exits 1) and checked to be a shared library
/// for this platform (anything else, say a text file, is refused: exit 2).
fn read_library(path: &std::path::Path) -> anyhow::Result<Vec<u8>> {
    use std::io::Read;
    let read_error = |source| {
        fullcar::Error::from(fullcar::config::ConfigError::Read {
            path: path.to_path_buf(),
            source,
        })
    };
    let file = std::fs::File::open(path).map_err(read_error)?;
    let mut bytes = Vec::new();
    file.take(MAX_LIBRARY_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(read_error)?;
    if bytes.len() as u64 > MAX_LIBRARY_BYTES {
        return Err(super::Usage(format!(
            "the FMU's binary {} is larger than {} MiB: it is not fullcar's library",
            super::shown(path),
            MAX_LIBRARY_BYTES >> 20
        ))
        .into());
    }
    let exports = |name: &[u8]| bytes.windows(name.len()).any(|w| w == name);
    let problem = not_a_library(&bytes).or_else(|| {
        (!exports(b"fmi2DoStep") || !exports(b"fmi3DoStep"))
            .then_some("a library without the FMI functions")
    });
    if let Some(problem) = problem {
        return Err(super::Usage(format!(
            "the FMU's binary {} is {problem}: name fullcar's library ({}) with FULLCAR_FMI_LIBRARY",
            super::shown(path),
            platform().map_or("?", |p| p.1)
        ))
        .into());
    }
    Ok(bytes)
}

/// What is wrong with `bytes` as a shared library for this platform, or `None`.
fn not_a_library(bytes: &[u8]) -> Option<&'static str> {
    if cfg!(target_os = "linux") {
        // ELF: magic, 64- or 32-bit as this build, a shared object (e_type 3), this machine.
        if bytes.len() < 20 || &bytes[..4] != b"\x7fELF" {
            return Some("not an ELF file");
        }
        let class = if cfg!(target_pointer_width = "64") {
            2
        } else {
            1
        };
        if bytes[4] != class {
            return Some("an ELF file of the other word size");
        }
        if u16::from_le_bytes([bytes[16], bytes[17]]) != 3 {
            return Some("an ELF file that is not a shared library");
        }
        let machine = u16::from_le_bytes([bytes[18], bytes[19]]);
        let expected = if cfg!(target_arch = "x86_64") {
            62
        } else if cfg!(target_arch = "aarch64") {
            183
        } else {
            machine
        };
        (machine != expected).then_some("a shared library for another processor")
    } else if cfg!(target_os = "macos") {
        let magic = bytes.get(..4);
        let mach_o = [[0xcf, 0xfa, 0xed, 0xfe], [0xca, 0xfe, 0xba, 0xbe]];
        (!mach_o.iter().any(|m| Some(&m[..]) == magic)).then_some("not a Mach-O file")
    } else if cfg!(target_os = "windows") {
        (bytes.get(..2) != Some(b"MZ")).then_some("not a Windows DLL")
    } else {
        None
    }
}

pub fn run(args: &FmuArgs) -> anyhow::Result<()> {
    let mut outputs = OutputFiles::new();
    args.model.declare_inputs(&mut outputs);
    let slot = outputs.add("--out", &args.out)?;
    let vehicle = args.model.vehicle()?;
    vehicle.validate().map_err(fullcar::Error::from)?;
    // The car must build (and its regulator, if any, be designed) before it is shipped.
    let car = fullcar::model::FullCar::new(&vehicle.params).map_err(fullcar::Error::from)?;
    fullcar::analysis::closed_loop(&car, &vehicle.nonlinear).map_err(fullcar::Error::from)?;
    let version3 = args.fmi_version == "3";
    let (Some((platform2, extension)), Some(tuple)) = (platform(), platform_tuple()) else {
        anyhow::bail!(
            "fullcar builds FMUs for Linux, macOS and Windows on x86-64 (and ARM64) only"
        );
    };
    let platform = if version3 { tuple } else { platform2 };
    let binary = match (library(extension), EMBEDDED) {
        (Ok(path), _) => read_library(&path)?,
        // Installed by `cargo install`: the library built into this executable.
        (Err(_), Some(embedded)) => embedded.to_vec(),
        (Err(e), None) => return Err(e),
    };
    let car_toml = fullcar::config::vehicle_to_toml(&vehicle);
    let description = if version3 {
        fullcar_fmi::model_description_3(&vehicle, &car_toml)
    } else {
        fullcar_fmi::model_description(&vehicle, &car_toml)
    };
    let mut archive = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    let entries: [(String, &[u8]); 3] = [
        ("modelDescription.xml".into(), description.as_bytes()),
        (
            format!(
                "binaries/{platform}/{}.{extension}",
                fullcar_fmi::MODEL_IDENTIFIER
            ),
            &binary,
        ),
        ("resources/car.toml".into(), car_toml.as_bytes()),
    ];
    for (name, bytes) in entries {
        archive.start_file(name, options)?;
        archive.write_all(bytes)?;
    }
    let bytes = archive.finish()?.into_inner();
    outputs.write(slot, |w| w.write_all(&bytes))?;
    let mut out = super::report(&outputs);
    outputs.commit()?;
    writeln!(
        out,
        "fullcar fmu: FMI {}.0 co-simulation FMU of the car ({}) for {platform}, {} variables: inputs r_1..r_4 (m){}, outputs the 14 coordinates, their rates and accelerations, a_wz, a_wy, tyre loads and forces; parameters as in `fullcar params`",
        args.fmi_version,
        crate::output::describe_nonlinear(&vehicle.nonlinear),
        fullcar_fmi::variables(&vehicle).len() + if version3 { 5 } else { 0 },
        if version3 {
            " and their rates der(r_1)..der(r_4) (m/s)"
        } else {
            ""
        }
    )?;
    writeln!(out, "FMU written to {}", super::shown(&args.out))?;
    Ok(())
}
