//! The linear peaks-only sweep against a plain dense C kernel (issue 25's yardstick): the
//! paper's 471 speeds (3 to 50 m/s, 6.25 s at dt = 1 ms each), 28 peaks, on all cores.
//!
//! `dense_c/kernel.c` steps each speed on its own by dense products of the same exact map,
//! its speeds spread over the cores by OpenMP; this driver writes the map and the road into
//! `model.h`, compiles the kernel with the system's C compiler (`cc`, or `$CC`) twice, as
//! plain `-O3 -fopenmp` and with `-march=native` as well, runs each five times and the
//! library's sweep twenty, and prints the medians and their ratios. Before timing anything it
//! checks that the kernel's peaks equal the library's to 1e-11 of each peak (the two sum in
//! different orders, so they agree to rounding, not bit for bit). Without a C compiler with
//! OpenMP it says so and stops.
//!
//! Run with `cargo bench --bench dense_c`.

use std::fmt::Write as _;
use std::path::Path;
use std::process::Command;
use std::time::Instant;

use fullcar::analysis::{ComfortSettings, Outputs, RunLength, SweepBase, range, sweep};
use fullcar::model::{FullCar, ModelVariant, Params};
use fullcar::numerics::{Discrete, Method, N_STATE, System};
use fullcar::road::{PaperSine, RoadSpec};

const DT: f64 = 0.001;
const DURATION: f64 = 6.25;

fn main() {
    let params = Params::default();
    let speeds = range(3.0, 50.0, 0.1).expect("the paper's speeds");
    let base = SweepBase {
        params: params.clone(),
        road: RoadSpec::default(),
        speed: 20.0,
        length: RunLength::Duration(DURATION),
        dt: DT,
        method: Method::Exact,
        variant: ModelVariant::Energy,
        nonlinear: Default::default(),
        comfort: ComfortSettings::default(),
        outputs: Outputs {
            peaks: true,
            ..Outputs::none()
        },
    };
    let ours = sweep(&base, "speed", &speeds, &|_| {}).expect("the sweep runs");
    let header = model_header(&params, &speeds);
    let dir = tempfile::tempdir().expect("a temporary directory");
    std::fs::write(dir.path().join("model.h"), header).expect("model.h written");
    let source = dir.path().join("kernel.c");
    std::fs::write(&source, include_str!("dense_c/kernel.c")).expect("kernel.c written");

    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    println!("471-speed sweep, 28 peaks, {cores} cores");
    let mut kernels = Vec::new();
    for (name, flags) in [
        ("C -O3 -fopenmp", &["-O3", "-fopenmp"][..]),
        (
            "C -O3 -march=native -fopenmp",
            &["-O3", "-march=native", "-fopenmp"][..],
        ),
    ] {
        match compile(dir.path(), &source, flags, kernels.len()) {
            Some(binary) => kernels.push((name, binary)),
            None => {
                println!(
                    "no C compiler with OpenMP (cc {}): nothing to compare",
                    flags.join(" ")
                );
                return;
            }
        }
    }
    for (name, binary) in &kernels {
        let (_, peaks) = run_kernel(binary, cores);
        let worst = ours
            .iter()
            .zip(peaks.chunks_exact(28))
            .flat_map(|(summary, theirs)| {
                let p = summary.peaks.expect("peaks asked for");
                p.displacement
                    .into_iter()
                    .chain(p.acceleration)
                    .zip(theirs.iter().copied())
                    .collect::<Vec<_>>()
            })
            .map(|(a, b)| (a - b).abs() / a.abs().max(1e-300))
            .fold(0.0, f64::max);
        assert!(
            worst <= 1e-11,
            "{name}: peaks differ from the library's by {worst:e} of a peak"
        );
        println!("{name}: peaks equal the library's to {worst:.1e} of each peak");
    }

    let mut ours_times: Vec<f64> = (0..20)
        .map(|_| {
            let start = Instant::now();
            let out = sweep(std::hint::black_box(&base), "speed", &speeds, &|_| {});
            std::hint::black_box(out).expect("the sweep runs");
            start.elapsed().as_secs_f64()
        })
        .collect();
    let ours_median = median(&mut ours_times);
    println!(
        "fullcar batched sweep: median {:.1} ms (of 20)",
        ours_median * 1e3
    );
    for (name, binary) in &kernels {
        let mut times: Vec<f64> = (0..5).map(|_| run_kernel(binary, cores).0).collect();
        let theirs = median(&mut times);
        println!(
            "{name}: median {:.1} ms (of 5), {:.1}× the library's time",
            theirs * 1e3,
            theirs / ours_median
        );
    }
}

/// The car's exact step map without filters, the rows of its accelerations, the paper's road
/// and the speeds, as C constants.
fn model_header(params: &Params, speeds: &[f64]) -> String {
    let car = FullCar::new(params).expect("Table 1 assembles");
    let system = System::new(&car, &[]);
    let discrete = Discrete::new(&system, DT, Method::Exact).expect("the map");
    let ss = system.state_space();
    let road = PaperSine::paper(params.a + params.b).expect("the paper's road");
    let dof = N_STATE / 2;
    let matrix = |name: &str, rows: usize, cols: usize, at: &dyn Fn(usize, usize) -> f64| {
        let mut s = format!("static const double {name}[{rows}][{cols}] = {{\n");
        for i in 0..rows {
            let row: Vec<String> = (0..cols).map(|j| format!("{:e}", at(i, j))).collect();
            let _ = writeln!(s, "  {{{}}},", row.join(", "));
        }
        s + "};\n"
    };
    let mut h = String::new();
    let _ = writeln!(h, "#define N {N_STATE}\n#define W 4\n#define DT {DT:e}");
    let steps = (DURATION / DT).round() as usize;
    let _ = writeln!(h, "#define STEPS {steps}\n#define SPEEDS {}", speeds.len());
    let _ = writeln!(
        h,
        "#define AMPLITUDE {:e}\n#define LAMBDA {:e}\n#define LENGTH {:e}",
        road.amplitude(),
        road.lambda(),
        road.length()
    );
    let lags: Vec<String> = road.lags().iter().map(|l| format!("{l:e}")).collect();
    let _ = writeln!(h, "static const double LAGS[4] = {{{}}};", lags.join(", "));
    let list: Vec<String> = speeds.iter().map(|v| format!("{v:e}")).collect();
    let _ = writeln!(
        h,
        "static const double SPEED[SPEEDS] = {{{}}};",
        list.join(", ")
    );
    h += &matrix("PHI", N_STATE, N_STATE, &|i, j| discrete.phi()[(i, j)]);
    h += &matrix("G0", N_STATE, 4, &|i, j| discrete.gamma0()[(i, j)]);
    h += &matrix("G1", N_STATE, 4, &|i, j| discrete.gamma1()[(i, j)]);
    h += &matrix("ACC_X", dof, N_STATE, &|i, j| ss.a()[(dof + i, j)]);
    h += &matrix("ACC_U", dof, 4, &|i, j| ss.b()[(dof + i, j)]);
    h
}

/// The kernel compiled with `flags` into `dir`, or `None` without a compiler that takes them.
fn compile(dir: &Path, source: &Path, flags: &[&str], index: usize) -> Option<std::path::PathBuf> {
    let binary = dir.join(format!("kernel{index}"));
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let status = Command::new(cc)
        .args(flags)
        .arg("-o")
        .arg(&binary)
        .arg(source)
        .arg("-lm")
        .status()
        .ok()?;
    status.success().then_some(binary)
}

/// One run of the kernel on `cores` threads: its own time of the sweep, s, and its peaks.
fn run_kernel(binary: &Path, cores: usize) -> (f64, Vec<f64>) {
    let out = Command::new(binary)
        .env("OMP_NUM_THREADS", cores.to_string())
        .output()
        .expect("the kernel runs");
    assert!(out.status.success(), "the kernel failed");
    let text = String::from_utf8(out.stdout).expect("text");
    let mut numbers = text.lines().map(|l| l.parse::<f64>().expect("a number"));
    let time = numbers.next().expect("its time");
    (time, numbers.collect())
}

fn median(times: &mut [f64]) -> f64 {
    times.sort_by(f64::total_cmp);
    times[times.len() / 2]
}
