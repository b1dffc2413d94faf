//! Hostile input, as an adversarial user would give it: a table of command lines, each with the
//! exit code it must end in and a word its message must contain. Every case runs in a directory
//! of files the user already had (a parameter file, a road file, a measured profile, an old
//! result, a read-only file, a symbolic link, a FIFO, a directory where a file would go); after
//! it, each of them must be byte for byte as before, and no temporary file may be left. Every
//! case is also bounded in time, so that a hang fails instead of stalling the suite.

mod common;

use std::collections::BTreeMap;
use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::time::Duration;

use common::fullcar;

/// A generous bound for one command in the debug build: a hang, not a speed, is what it
/// catches (release refusals take milliseconds).
const HANG: Duration = Duration::from_secs(60);

/// The files a user had before the command, made fresh for each case.
fn prepare(dir: &Path) {
    std::fs::write(dir.join("car.toml"), "m_c = 500\n").unwrap();
    std::fs::write(dir.join("bump.toml"), "type = \"bump\"\nheight = 0.05\n").unwrap();
    std::fs::write(dir.join("prof.csv"), "d,r,l\n0,0,0\n10,0.01,0\n40,0,0\n").unwrap();
    std::fs::write(dir.join("badprof.csv"), "d,r,l\n0,0,0\n1,x,0\n").unwrap();
    std::fs::write(
        dir.join("measured.toml"),
        "type = \"measured\"\nfile = \"prof.csv\"\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("table.toml"),
        "damper_wz = [[-1.0, -900.0], [0.0, 0.0], [1.0, 1500.0]]\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("hugepoint.toml"),
        "damper_w1z = [[-1e300, -1.0], [0.0, 0.0]]\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("steep.toml"),
        "damper_w1z = [[-1.0, -1000.0], [0.0, 0.0], [1e-300, 100.0], [1.0, 1500.0]]\n",
    )
    .unwrap();
    std::fs::write(dir.join("old.csv"), "precious").unwrap();
    std::fs::write(dir.join("ro.csv"), "protected").unwrap();
    let mut readonly = std::fs::metadata(dir.join("ro.csv")).unwrap().permissions();
    readonly.set_readonly(true);
    std::fs::set_permissions(dir.join("ro.csv"), readonly).unwrap();
    std::fs::write(dir.join("order.toml"), "k_w1z = 2000\nk_wz = 1000\n").unwrap();
    let key = format!("k_{} = 1\n", "x".repeat(5_000_000));
    std::fs::write(dir.join("hugekey.toml"), key).unwrap();
    std::fs::create_dir(dir.join("res")).unwrap();
    std::fs::write(dir.join("res/summary.md"), "old summary").unwrap();
    std::fs::create_dir(dir.join("res/fig5.csv")).unwrap();
    #[cfg(unix)]
    std::os::unix::fs::symlink("target.csv", dir.join("link.csv")).unwrap();
}

/// Every regular file under `dir` with its bytes, every symbolic link with its target.
fn snapshot(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut files = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(current) = stack.pop() {
        for entry in std::fs::read_dir(&current).unwrap() {
            let path = entry.unwrap().path();
            let kind = std::fs::symlink_metadata(&path).unwrap().file_type();
            let name = path.strip_prefix(dir).unwrap().to_path_buf();
            if kind.is_symlink() {
                let target = std::fs::read_link(&path).unwrap();
                files.insert(name, target.into_os_string().into_encoded_bytes());
            } else if kind.is_dir() {
                files.insert(name, b"<dir>".to_vec());
                stack.push(path);
            } else if kind.is_file() {
                files.insert(name, std::fs::read(&path).unwrap());
            } else {
                files.insert(name, b"<special>".to_vec());
            }
        }
    }
    files
}

struct Case {
    args: Vec<OsString>,
    code: i32,
    needle: &'static str,
    /// Files the command may create or replace (all others must stay as they were).
    writes: &'static [&'static str],
}

fn case(args: &str, code: i32, needle: &'static str) -> Case {
    Case {
        args: args.split_whitespace().map(OsString::from).collect(),
        code,
        needle,
        writes: &[],
    }
}

fn writing(args: &str, code: i32, needle: &'static str, writes: &'static [&'static str]) -> Case {
    Case {
        writes,
        ..case(args, code, needle)
    }
}

fn run_case(case: &Case) {
    let dir = tempfile::tempdir().unwrap();
    prepare(dir.path());
    let before = snapshot(dir.path());
    let output = fullcar(dir.path())
        .args(&case.args)
        .timeout(HANG)
        .output()
        .unwrap();
    let shown: Vec<String> = case
        .args
        .iter()
        .map(|a| a.to_string_lossy().chars().take(60).collect())
        .collect();
    let message = String::from_utf8_lossy(&output.stderr).to_string();
    assert_eq!(
        output.status.code(),
        Some(case.code),
        "{shown:?}: exit code, stderr:\n{message}"
    );
    assert!(!message.contains("panicked"), "{shown:?}: {message}");
    if case.code != 0 {
        let error: Vec<&str> = message
            .lines()
            .filter(|l| !l.starts_with("fullcar: warning"))
            .collect();
        assert_eq!(error.len(), 1, "{shown:?}: one line, got\n{message}");
        assert!(
            error[0].len() < 400,
            "{shown:?}: a short line, got {} bytes",
            error[0].len()
        );
    }
    assert!(
        message.contains(case.needle)
            || String::from_utf8_lossy(&output.stdout).contains(case.needle),
        "{shown:?}: `{}` not in\n{message}",
        case.needle
    );
    let after = snapshot(dir.path());
    for (path, bytes) in &before {
        if case.writes.iter().any(|w| Path::new(w) == path) {
            continue;
        }
        assert_eq!(
            after.get(path),
            Some(bytes),
            "{shown:?} changed {}",
            path.display()
        );
    }
    for path in after.keys() {
        let name = path.to_string_lossy();
        assert!(!name.contains(".fullcar-"), "{shown:?} left {name}");
        if !before.contains_key(path) {
            assert!(
                case.writes.iter().any(|w| path.starts_with(w)),
                "{shown:?} created {name}"
            );
        }
    }
}

#[test]
fn panics_and_aborts_end_in_one_line() {
    for c in [
        case(
            "simulate --road iso8608 --road-set n_max=1e300",
            2,
            "n_max = 1e300",
        ),
        case("simulate --road iso8608 --speed 1e300", 2, "--speed 1e300"),
        case(
            "sweep --param speed --from 0 --to 1.8e19 --step 1",
            2,
            "1000000",
        ),
        case(
            "sweep --param speed --values 10 --seeds 18446744073709551615",
            2,
            "at most 1000000 roads",
        ),
        case(
            "frf --response r_dz --points 18446744073709551615",
            2,
            "--points",
        ),
        case("road --distance 1e20 --out o.csv", 2, "--distance 1e20"),
        case(
            "sweep --param speed --from 0 --to 1e12 --step 1",
            2,
            "1000000",
        ),
        case("frf --response r_dz --points 1e12", 2, "whole number"),
        case("road --distance 1e7 --out o.csv", 2, "10000 m"),
        case("simulate --road iso8608 --speed 1e6", 2, "--speed 1000000"),
        case("simulate --road measured --road-csv /dev/zero", 2, "64 MiB"),
        case(
            "sweep --param speed --from 3 --to 50 --step 0.01 --duration 4000",
            2,
            "more than the 1e10",
        ),
        case("simulate --duration 100000", 2, "10000000"),
    ] {
        run_case(&c);
    }
}

#[test]
fn what_used_to_hang_is_refused_before_the_numerics() {
    for c in [
        // A search's whole work is refused before it starts (11 GB, or past a minute, before).
        case(
            "optimise --minimise a_wz_rms --vary c_wz=500:4000 --particles 100000000 --iterations 1",
            2,
            "one search may compute",
        ),
        case(
            "optimise --minimise a_wz_rms --vary c_wz=500:4000 --iterations 18446744073709551615",
            2,
            "one search may compute",
        ),
        case(
            "optimise --minimise a_wz_rms --vary c_wz=500:4000 --duration 6000",
            2,
            "one search may compute",
        ),
        case(
            "optimise --minimise a_wz_rms --vary c_wz=500:4000 --dt 1e-6",
            2,
            "one search may compute",
        ),
        case(
            "optimise --pareto --grid 300 --minimise a_wz_rms --vary c_wz=500:4000 --vary k_wz=15000:40000 --duration 60",
            2,
            "one search may compute",
        ),
        case("simulate --set e=1e308", 2, "e = 1e308"),
        case("simulate --set m_d=1e-50", 2, "m_d = 1e-50"),
        case("simulate --set k_r=1e100", 2, "k_r1 = 1e100"),
        case(
            "reproduce --road-set amplitude=1e308 --out r",
            2,
            "amplitude = 1e308",
        ),
        case(
            "frf --response r_dz --freqs 0.1:1e308 --plot f",
            2,
            "--freqs 0.1:1e308",
        ),
        case(
            "road --road iso8608 --road-set n_max=1e6",
            2,
            "n_max = 1000000",
        ),
        // The model's conditioning: a 1 g wheel on a 1e10 N/m tyre rings at 500 kHz.
        case("modes --set k_r=1e10 --set m_w=0.001", 2, "too stiff"),
        case(
            "simulate --set c_dz=1e9 --set m_d=0.001",
            2,
            "too strongly damped",
        ),
    ] {
        run_case(&c);
    }
}

#[test]
fn outputs_never_harm_what_was_there() {
    for c in [
        // An output that is an input, or another output.
        case(
            "simulate --config car.toml --out car.toml",
            2,
            "the input --config",
        ),
        case(
            "simulate --road measured --road-csv prof.csv --out prof.csv",
            2,
            "the input --road-csv",
        ),
        case(
            "simulate --road-file bump.toml --metrics bump.toml",
            2,
            "--road-file",
        ),
        // A profile a road file or a road setting names is an input too, however it is named.
        case(
            "simulate --road-file measured.toml --out prof.csv",
            2,
            "the input file of the road prof.csv",
        ),
        case(
            "simulate --road-file measured.toml --metrics ./prof.csv",
            2,
            "file of the road",
        ),
        case(
            "simulate --road measured --road-set file=prof.csv --out prof.csv",
            2,
            "file of the road",
        ),
        case(
            "sweep --param speed --values 10,20 --road-file measured.toml --out prof.csv",
            2,
            "file of the road",
        ),
        case(
            "road --road-file measured.toml --out prof.csv",
            2,
            "file of the road",
        ),
        case(
            "optimise --pareto --minimise a_wz_rms --vary c_wz=500:4000 --road-file measured.toml --out prof.csv",
            2,
            "file of the road",
        ),
        case("simulate --out o.csv --metrics o.csv", 2, "same file"),
        case("simulate --out o.csv --metrics ./o.csv", 2, "same file"),
        case(
            "frf --response r_dz --out out.png --plot out",
            2,
            "same file",
        ),
        // Every output checked before any is written.
        case("simulate --out old.csv --metrics nodir/m.json", 1, "nodir"),
        case(
            "frf --response r_dz --out old.csv --plot nodir/f",
            1,
            "nodir",
        ),
        case("road --out old.csv --plot nodir/f", 1, "nodir"),
        // A read-only file is refused, a directory is not a file.
        case("simulate --out ro.csv", 1, "read-only"),
        case("simulate --out res", 1, "directory"),
        case("reproduce --out res", 1, "res/fig5.csv"),
        case("reproduce --out old.csv", 1, "not a directory"),
        case(
            "fmu --config car.toml --out car.toml",
            2,
            "the input --config",
        ),
        case("fmu --out ro.csv", 1, "read-only"),
        case("fmu --out nodir/car.fmu", 1, "nodir"),
        case(
            "optimise --vary c_wz=500:4000 --minimise a_v --report old.csv",
            1,
            "not a directory",
        ),
        case(
            "optimise --vary c_wz=500:4000 --minimise a_v --report res --out res/best.toml",
            2,
            "same file",
        ),
        case(
            "optimise --pareto --vary c_wz=500:4000 --minimise a_v --out car.toml --config car.toml",
            2,
            "the input --config",
        ),
        // Devices are written in place, links followed to their target.
        case("simulate --out /dev/null", 0, "written to /dev/null"),
        writing(
            "simulate --out link.csv",
            0,
            "written to link.csv",
            &["target.csv"],
        ),
        case("simulate --out -", 0, "t,x,r_1"),
    ] {
        run_case(&c);
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        assert!(
            std::fs::metadata("/dev/null")
                .unwrap()
                .file_type()
                .is_char_device()
        );
    }
}

#[test]
fn silently_wrong_results_are_errors_or_warnings() {
    for c in [
        // optimise warns as simulate does.
        case(
            "optimise --minimise a_wz_rms --vary c_wz=500:4000 --speed 100 --dt 0.05 --duration 5 --iterations 1 --particles 4",
            0,
            "peaks read from the samples",
        ),
        // Settings that contradict each other, or do not act, are refused, not resolved.
        case(
            "simulate --set k_wz_stop=2e5 --set gap_wz_jounce=0 --set gap_wz_rebound=0",
            2,
            "engaged at rest",
        ),
        case(
            "simulate --config table.toml --set c_wz_rebound=3000",
            2,
            "c_w1z_rebound and damper_w1z are both given",
        ),
        case(
            "simulate --control skyhook --set alpha_wz=nan",
            2,
            "alpha_w1z = NaN",
        ),
        case(
            "simulate --control skyhook --set alpha_wz=0.5",
            2,
            "alpha_w1z does not act",
        ),
        case(
            "simulate --set c_wz_hook=5000",
            2,
            "c_w1z_hook does not act",
        ),
        case(
            "optimise --minimise a_wz_rms --vary c_wz=500:4000 --control skyhook",
            2,
            "c_wz does not act",
        ),
        case(
            "sweep --param c_wz --values 1000,2000 --config table.toml",
            2,
            "c_wz does not act",
        ),
        case(
            "optimise --minimise a_wz_rms --vary c_wz=500:4000 --vary c_wz=600:3000",
            2,
            "varied twice",
        ),
        case("sweep --param k_wz_stop --values 1,2", 2, "beyond Table 1"),
        // A car that cannot carry its weight is refused, not optimised or swept into NaN.
        case(
            "sweep --param speed --values 10 --set k_r=0",
            2,
            "cannot carry",
        ),
        case(
            "optimise --minimise a_wz_rms --vary k_r=0:100",
            2,
            "cannot carry",
        ),
        case(
            "simulate --speed 100 --dt 0.05 --duration 5",
            0,
            "peaks read from the samples",
        ),
        case("simulate --set k_r=1e10", 0, "fastest mode"),
        case(
            "simulate --method rk4 --dt 0.125 --duration 5",
            2,
            "RK4's stability limit",
        ),
        case(
            "simulate --method rk4 --set k_r=1e9",
            2,
            "RK4's stability limit",
        ),
        case("simulate --set m_d=1e-20", 2, "m_d = 1e-20"),
        case("simulate --set k_r=1e40", 2, "k_r1 = 1e40"),
        case("simulate --set c_dz=1e100", 2, "c_dz = 1e100"),
        case("simulate --speed 1e308", 2, "--speed 1e308"),
        case("modes --set k_r=1e40", 2, "k_r1 = 1e40"),
        case("frf --response r_dz --to 1e308", 2, "1e308"), // the old spelling, refused as the new
        // Groups first, then single values, whatever the order in the file.
        case("params --config order.toml", 0, "k_w1z = 2000.0"),
        case(
            "sweep --param speed --from -1e308 --to 1e308 --step 1e307",
            2,
            "-1e308",
        ),
        case(
            "sweep --param speed --values 10 --road iso8608 --seed 18446744073709551615 --seeds 1",
            0,
            "fullcar sweep",
        ),
        case(
            "sweep --param speed --values 10 --road iso8608 --seed 18446744073709551615 --seeds 2",
            2,
            "largest seed",
        ),
        case("simulate --road iso8608 --seed 1e30", 2, "whole number"),
        // A measured profile alone means the measured road.
        case(
            "simulate --road-csv prof.csv --speed 10 --duration 1",
            0,
            "measured road",
        ),
        case(
            "simulate --road bump --road-csv prof.csv",
            2,
            "only for the measured road",
        ),
    ] {
        run_case(&c);
    }
}

#[test]
fn messages_name_the_value_and_what_is_allowed() {
    run_case(&case(
        "optimise --minimise a_wz_rms --vary c_wz=500:4000 --speeds 0",
        2,
        "an operating speed of 0 m/s is not allowed",
    ));
    run_case(&case(
        "optimise --minimise a_wz_rms --vary =500:4000",
        2,
        "names no parameter",
    ));
    run_case(&case(
        "simulate --control lqr --set lqr_force=1e-300",
        2,
        "lqr_force = 1e-300 failed",
    ));
    // What a front does not use is refused, not ignored.
    for flag in ["--particles 8", "--iterations 3", "--search-seed 4"] {
        run_case(&case(
            &format!("optimise --pareto --minimise a_wz_rms --vary c_wz=500:4000 {flag}"),
            2,
            "cannot be used with",
        ));
    }
    // A damper's steep segment is named as the table's, not blamed on the step.
    run_case(&case(
        "simulate --config steep.toml",
        2,
        "has a slope of 1e302 N·s/m",
    ));
    // Numbers in messages are short, whatever their size.
    run_case(&case(
        "simulate --config hugepoint.toml",
        2,
        "point 1 (-1e300, -1)",
    ));
    run_case(&case(
        "optimise --minimise a_wz_rms --vary c_wz=500:4000 --constraint a_v>1e300 --iterations 1 --particles 4 --duration 0.5",
        3,
        "constraint a_v>1e300: worst",
    ));
    // A file name with a newline or a terminal escape gives one line, the characters escaped.
    let dir = tempfile::tempdir().unwrap();
    let output = fullcar(dir.path())
        .args(["simulate", "--config", "a\nb\u{1b}[31m.toml"])
        .output()
        .unwrap();
    let message = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{message}");
    assert_eq!(message.trim_end().lines().count(), 1, "{message}");
    assert!(message.contains(r"a\nb\u{1b}[31m.toml"), "{message}");
    let mut cases = vec![
        case("simulate --road-file missing.toml", 1, "missing.toml"),
        case(
            "simulate --road measured --road-csv badprof.csv",
            2,
            "badprof.csv: line 3",
        ),
        case("simulate --dt -inf", 2, "--dt -inf"),
        case("simulate --road iso8608 --seed -1", 2, "whole number"),
        case("frf --response r_dz --points -5", 2, "whole number from 2"),
        case("simulate --set e=1e308", 2, "e = 1e308 is not allowed"),
        case(
            "simulate --set k_wz=1e10 --method euler",
            2,
            "stability limit of 1",
        ),
        case("simulate --config hugekey.toml", 2, "characters)"),
        case("simulate --window 0.0001", 2, "--window 0.0001"),
        case("modes --set m_c=-1", 2, "m_c = -1"),
        // Found by the fuzz: the linear-only commands' note came before the error, two lines.
        case(
            "frf --response r_dz --set k_wz_stop=0.5 --freqs 0.1:1e7",
            2,
            "--freqs 0.1:10000000",
        ),
    ];
    #[cfg(unix)]
    {
        use std::os::unix::ffi::OsStringExt;
        let mut bad = case("simulate --set", 2, "not UTF-8");
        bad.args.push(OsString::from_vec(b"k_wz=\xff".to_vec()));
        cases.push(bad);
    }
    for c in cases {
        run_case(&c);
    }
    if Path::new("/dev/full").exists() {
        let full = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap();
        let status = std::process::Command::new(assert_cmd::cargo::cargo_bin("fullcar"))
            .arg("--help")
            .stdout(full)
            .stderr(std::process::Stdio::null())
            .status()
            .unwrap();
        assert_eq!(status.code(), Some(1), "--help > /dev/full");
    }
}

#[test]
fn a_printed_road_file_with_the_largest_seed_loads_back() {
    let dir = tempfile::tempdir().unwrap();
    let output = fullcar(dir.path())
        .args([
            "road",
            "--road",
            "iso8608",
            "--seed",
            "18446744073709551615",
        ])
        .timeout(HANG)
        .output()
        .unwrap();
    assert!(output.status.success());
    std::fs::write(dir.path().join("r.toml"), &output.stdout).unwrap();
    let again = fullcar(dir.path())
        .args(["road", "--road-file", "r.toml"])
        .timeout(HANG)
        .output()
        .unwrap();
    assert!(
        again.status.success(),
        "{}",
        String::from_utf8_lossy(&again.stderr)
    );
    assert_eq!(again.stdout, output.stdout);
}

#[cfg(unix)]
#[test]
fn a_fifo_is_written_into_not_replaced() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("pipe");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    if !made.is_ok_and(|s| s.success()) {
        return; // no mkfifo on this machine
    }
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read(fifo).unwrap())
    };
    let output = fullcar(dir.path())
        .args(["simulate", "--duration", "1", "--out", "pipe"])
        .timeout(HANG)
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let bytes = reader.join().unwrap();
    assert!(
        bytes.starts_with(b"t,x,r_1"),
        "the CSV came through the FIFO"
    );
    use std::os::unix::fs::FileTypeExt;
    assert!(std::fs::metadata(&fifo).unwrap().file_type().is_fifo());
}

#[cfg(unix)]
#[test]
fn an_interrupted_run_leaves_nothing_behind() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("old.csv"), "precious").unwrap();
    let binary = assert_cmd::cargo::cargo_bin("fullcar");
    for signal in ["TERM", "INT"] {
        let mut child = std::process::Command::new(&binary)
            .current_dir(dir.path())
            .args(["simulate", "--duration", "3000", "--out", "old.csv"])
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        // Wait until the temporary file is being written (or give up after a minute).
        let started = std::time::Instant::now();
        while started.elapsed() < HANG {
            let writing = std::fs::read_dir(dir.path()).unwrap().any(|e| {
                e.unwrap()
                    .file_name()
                    .to_string_lossy()
                    .starts_with(".fullcar-")
            });
            if writing {
                break;
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        std::process::Command::new("kill")
            .arg(format!("-{signal}"))
            .arg(child.id().to_string())
            .status()
            .unwrap();
        let status = child.wait().unwrap();
        assert!(!status.success(), "SIG{signal} ends the run");
        let names: Vec<String> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert_eq!(names, ["old.csv"], "SIG{signal} left {names:?}");
        assert_eq!(
            std::fs::read_to_string(dir.path().join("old.csv")).unwrap(),
            "precious"
        );
    }
}

#[cfg(unix)]
#[test]
fn file_names_that_are_not_utf8_work_for_every_output_and_input_flag() {
    // A file name is any bytes on Unix. Each output flag writes to such a name, and the run's
    // recorded command line quotes it as a shell reads it back ($'\xff.csv'); a parameter file
    // of such a name is read (a missing one is a failed read, exit 1).
    use std::os::unix::ffi::OsStringExt;
    let name = |suffix: &str| OsString::from_vec([b"\xff".as_slice(), suffix.as_bytes()].concat());
    let cases: Vec<(Vec<OsString>, OsString)> = vec![
        (
            vec![
                "simulate".into(),
                "--duration".into(),
                "0.5".into(),
                "--out".into(),
                name(".csv"),
            ],
            name(".csv"),
        ),
        (
            vec![
                "simulate".into(),
                "--duration".into(),
                "0.5".into(),
                "--metrics".into(),
                name(".json"),
            ],
            name(".json"),
        ),
        (
            vec![
                "sweep".into(),
                "--param".into(),
                "speed".into(),
                "--values".into(),
                "10,20".into(),
                "--duration".into(),
                "0.5".into(),
                "--out".into(),
                "s.csv".into(),
                "--meta".into(),
                name(".json"),
            ],
            name(".json"),
        ),
        (
            vec![
                "optimise".into(),
                "--minimise".into(),
                "a_wz_rms".into(),
                "--vary".into(),
                "c_wz=500:4000".into(),
                "--iterations".into(),
                "2".into(),
                "--particles".into(),
                "4".into(),
                "--duration".into(),
                "0.5".into(),
                "--out".into(),
                name(".toml"),
            ],
            name(".toml"),
        ),
        (
            vec!["reproduce".into(), "--out-dir".into(), name("dir")],
            name("dir"),
        ),
        (
            vec!["fmu".into(), "--out".into(), name(".fmu")],
            name(".fmu"),
        ),
    ];
    for (args, written) in cases {
        let dir = tempfile::tempdir().unwrap();
        let output = fullcar(dir.path())
            .args(&args)
            .timeout(HANG)
            .output()
            .unwrap();
        let message = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(0), "{args:?}: {message}");
        assert!(dir.path().join(&written).exists(), "{args:?} wrote nothing");
        if args[0] == "simulate" && written == name(".json") {
            let text = std::fs::read_to_string(dir.path().join(&written)).unwrap();
            assert!(
                text.contains(r"$'\\xff.json'"),
                "the command line as typed: {text}"
            );
        }
    }
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join(name(".toml")), "m_c = 500\n").unwrap();
    let read = fullcar(dir.path())
        .args([OsString::from("params"), "--config".into(), name(".toml")])
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&read.stdout).contains("m_c = 500.0"));
    let missing = fullcar(dir.path())
        .args([
            OsString::from("simulate"),
            "--config".into(),
            name("missing.toml"),
        ])
        .output()
        .unwrap();
    assert_eq!(missing.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&missing.stderr).contains("cannot read"));
}
