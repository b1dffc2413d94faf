//! `fullcar fmu`: the archive's layout and its parts belonging together, and refusals. FMPy
//! loads and runs the FMU in the Python tests.

mod common;

use std::io::Read;

use common::{assert_refused_without_output, fullcar};

#[test]
fn the_fmu_holds_its_description_binary_and_car_which_belong_together() {
    let dir = tempfile::tempdir().unwrap();
    let output = fullcar(dir.path())
        .args([
            "fmu",
            "--contact",
            "unilateral",
            "--set",
            "m_c=1500",
            "--out",
            "car.fmu",
        ])
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let file = std::fs::File::open(dir.path().join("car.fmu")).unwrap();
    let mut archive = zip::ZipArchive::new(file).unwrap();
    let mut names: Vec<String> = archive.file_names().map(String::from).collect();
    names.sort();
    assert_eq!(
        names,
        [
            "binaries/linux64/fullcar_fmi.so",
            "modelDescription.xml",
            "resources/car.toml"
        ]
    );
    let mut read = |name: &str| {
        let mut text = String::new();
        archive
            .by_name(name)
            .unwrap()
            .read_to_string(&mut text)
            .unwrap();
        text
    };
    let car = read("resources/car.toml");
    let description = read("modelDescription.xml");
    assert!(car.contains("m_c = 1500.0") && car.contains("contact = \"unilateral\""));
    assert!(description.contains(&format!("guid=\"{}\"", fullcar_fmi::guid(&car, 2))));
    assert!(description.contains(r#"name="m_c" valueReference="#));
    assert!(description.contains(r#"start="1500.0""#));
    // The same car, the same FMU, byte for byte.
    let again = fullcar(dir.path())
        .args([
            "fmu",
            "--contact",
            "unilateral",
            "--set",
            "m_c=1500",
            "--out",
            "again.fmu",
        ])
        .output()
        .unwrap();
    assert!(again.status.success());
    assert_eq!(
        std::fs::read(dir.path().join("car.fmu")).unwrap(),
        std::fs::read(dir.path().join("again.fmu")).unwrap()
    );
}

#[test]
fn the_fmi_3_fmu_has_its_platform_tuple_and_its_rates_as_inputs() {
    let dir = tempfile::tempdir().unwrap();
    let output = fullcar(dir.path())
        .args(["fmu", "--fmi-version", "3", "--out", "car3.fmu"])
        .output()
        .unwrap();
    assert!(output.status.success());
    let file = std::fs::File::open(dir.path().join("car3.fmu")).unwrap();
    let mut archive = zip::ZipArchive::new(file).unwrap();
    assert!(
        archive
            .by_name("binaries/x86_64-linux/fullcar_fmi.so")
            .is_ok()
    );
    let mut description = String::new();
    archive
        .by_name("modelDescription.xml")
        .unwrap()
        .read_to_string(&mut description)
        .unwrap();
    assert!(description.contains(r#"fmiVersion="3.0""#));
    assert!(description.contains(r#"name="der(r_1)" valueReference="1000""#));
    assert!(description.contains(r#"derivative="1""#));
    assert!(description.contains(r#"causality="independent""#));
}

#[test]
fn bad_cars_and_a_missing_binary_are_refused_without_writing() {
    assert_refused_without_output(&["fmu", "--set", "m_c=-1"], "m_c = -1");
    assert_refused_without_output(
        &["fmu", "--control", "lqr", "--set", "lqr_force=0"],
        "lqr_force",
    );
    let dir = tempfile::tempdir().unwrap();
    let output = fullcar(dir.path())
        .env("FULLCAR_FMI_LIBRARY", dir.path().join("missing.so"))
        .args(["fmu", "--out", "car.fmu"])
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&output.stderr).contains("missing.so"));
    assert!(!dir.path().join("car.fmu").exists());
}

#[test]
fn a_binary_that_is_not_the_library_is_refused_before_anything_is_written() {
    // FULLCAR_FMI_LIBRARY naming /dev/zero read under a cap (it grew to 24 GB), a text file
    // refused (it was packed as the binary), a missing file a failed read (it said "cannot
    // write"); no FMU is left either way.
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("notes.txt"), "not a library\n").unwrap();
    for (library, code, needle) in [
        ("/dev/zero", 2, "larger than 256 MiB"),
        ("notes.txt", 2, "not an ELF file"),
        ("missing.so", 1, "cannot read missing.so"),
    ] {
        let output = fullcar(dir.path())
            .env("FULLCAR_FMI_LIBRARY", library)
            .args(["fmu", "--out", "car.fmu"])
            .timeout(std::time::Duration::from_secs(30))
            .output()
            .unwrap();
        let message = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(code), "{library}: {message}");
        assert!(message.contains(needle), "{library}: {message}");
        assert_eq!(message.trim_end().lines().count(), 1, "{message}");
        assert!(!dir.path().join("car.fmu").exists(), "{library}");
    }
    assert_eq!(
        std::fs::read_to_string(dir.path().join("notes.txt")).unwrap(),
        "not a library\n"
    );
}
