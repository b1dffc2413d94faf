//! A fuzz of the command line's argument values: each case takes a short, valid command and
//! adds up to three flags with hostile values (NaN, infinities, the extreme doubles, integers
//! past `u64::MAX`, negative counts, unknown names, any text), then runs the built binary.
//! Every case must end with exit code 0, 1 or 2, never a panic, an abort or a hang, and a
//! refusal must be one line.
//!
//! Values that are valid but large (an hour-long run) are left out on purpose: they are slow,
//! not wrong. The number of cases is proptest's (`PROPTEST_CASES`, 64 here by default).

mod common;

use std::time::Duration;

use proptest::prelude::*;

/// A number as a user might type it: special values, small ones, and ones far out of range;
/// plausible ones too, so that cases also get past the checks into the runs.
fn any_number() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => proptest::sample::select(vec!["0.5", "1", "2", "10", "0.001", "0.01", "3", "25000", "0.1"])
            .prop_map(String::from),
        3 => proptest::sample::select(vec![
            "nan", "NaN", "inf", "-inf", "infinity", "1e308", "-1e308", "1.8e308", "5e-324",
            "-0", "0", "-1", "18446744073709551616", "18446744073709551615", "-9223372036854775809",
            "1e-300", "0x10", "1_000", "", " 3", "1e", ".", "--", "-",
        ])
        .prop_map(String::from),
        1 => (-10.0f64..10.0).prop_map(|x| format!("{x}")),
        1 => (12.0f64..308.0).prop_map(|e| format!("1e{e:.0}")),
    ]
}

/// A word: a real one for some flag, or any text.
fn any_word() -> impl Strategy<Value = String> {
    prop_oneof![
        proptest::sample::select(vec![
            "exact",
            "euler",
            "rk4",
            "linear",
            "unilateral",
            "paper-sine",
            "bump",
            "step",
            "pothole",
            "iso8608",
            "measured",
            "speed",
            "m_c",
            "k_wz",
            "k_w1z_stop",
            "r_dz",
            "theta_cx_ddot",
            "peaks",
            "all",
            "json",
            "csv",
            "table",
            "r_1",
            "paper-road",
            "skyhook",
            "groundhook",
            "hybrid",
            "lqr",
            "passive",
        ])
        .prop_map(String::from),
        "\\PC{0,12}",
    ]
}

/// `NAME=VALUE` for `--set` and `--road-set`.
fn any_assignment() -> impl Strategy<Value = String> {
    let name = prop_oneof![
        proptest::sample::select(vec![
            "m_c",
            "m_w",
            "k_r",
            "k_wz",
            "c_dz",
            "e",
            "h",
            "a",
            "k_wz_stop",
            "gap_wz_jounce",
            "c_w2z_rebound",
            "amplitude",
            "lambda",
            "length",
            "height",
            "class",
            "n_max",
            "seed",
            "s_2",
            "side",
            "c_wz_min",
            "c_w1z_max",
            "c_wz_hook",
            "alpha_wz",
            "lqr_force",
            "lqr_travel",
            "lqr_acceleration",
            "alpha_w2z",
            "c_wz_rebound",
            "gap_w3z_rebound",
            "k_r1",
            "control",
            "contact",
            "c_wz",
        ])
        .prop_map(String::from),
        "\\PC{0,6}",
    ];
    (name, prop_oneof![any_number(), any_word()]).prop_map(|(n, v)| format!("{n}={v}"))
}

/// One flag of `flags` (numeric, wordy, assignments) with a hostile value.
fn any_flag(
    numeric: &'static [&'static str],
    wordy: &'static [&'static str],
    assigned: &'static [&'static str],
) -> impl Strategy<Value = Vec<String>> {
    let numeric = proptest::sample::select(numeric);
    let wordy = proptest::sample::select(wordy);
    let assigned = proptest::sample::select(assigned);
    prop_oneof![
        6 => (numeric, any_number()).prop_map(|(f, v)| vec![f.to_string(), v]),
        2 => (wordy, any_word()).prop_map(|(f, v)| vec![f.to_string(), v]),
        3 => (assigned, any_assignment()).prop_map(|(f, v)| vec![f.to_string(), v]),
        1 => "\\PC{0,10}".prop_map(|s| vec![s]),
    ]
}

const RUN_NUMBERS: &[&str] = &[
    "--speed",
    "--duration",
    "--dt",
    "--window",
    "--k-z",
    "--k-y",
    "--seed",
];
const RUN_WORDS: &[&str] = &["--method", "--road", "--contact", "--model"];
const ASSIGNMENTS: &[&str] = &["--set", "--road-set"];

/// A short valid command and up to three of its own flags with hostile values.
fn any_case() -> impl Strategy<Value = Vec<String>> {
    let with = |base: &'static [&'static str], flags: BoxedStrategy<Vec<String>>| {
        proptest::collection::vec(flags, 1..4).prop_map(move |flags| {
            let mut args: Vec<String> = base.iter().map(|s| s.to_string()).collect();
            args.extend(flags.into_iter().flatten());
            args
        })
    };
    let run = any_flag(RUN_NUMBERS, RUN_WORDS, ASSIGNMENTS).boxed();
    let sweep = prop_oneof![
        any_flag(
            &["--seeds", "--speed", "--dt", "--window", "--seed"],
            &["--param", "--outputs", "--road", "--contact"],
            ASSIGNMENTS
        ),
        proptest::collection::vec(any_number(), 1..4)
            .prop_map(|v| vec!["--values".to_string(), v.join(",")]),
    ]
    .boxed();
    let range = (any_number(), any_number(), any_number()).prop_map(|(a, b, c)| {
        [
            "sweep",
            "--param",
            "speed",
            "--duration",
            "0.2",
            "--from",
            &a,
            "--to",
            &b,
            "--step",
            &c,
        ]
        .map(String::from)
        .to_vec()
    });
    let frf = any_flag(
        &[
            "--from", "--to", "--points", "--speed", "--step", "--freqs", "--speeds",
        ],
        &["--response", "--input"],
        &["--set"],
    )
    .boxed();
    let road = any_flag(&["--distance", "--seed"], &["--road"], ASSIGNMENTS).boxed();
    let modes = any_flag(&["--lambda"], &["--format", "--contact"], &["--set"]).boxed();
    let params = any_flag(&["--set"], &["--contact", "--control"], &["--set"]).boxed();
    // The controls on short runs only (a semi-active car is stepped event by event).
    let controlled = any_flag(&["--k-z"], &["--control", "--contact"], ASSIGNMENTS).boxed();
    let fmu = any_flag(&["--set"], &["--contact", "--control"], &["--set"]).boxed();
    // The design surfaces on small searches: hostile speeds and steps, columns, controls,
    // settings and varied ranges (a search's whole work is checked before it starts).
    let design = prop_oneof![
        any_flag(
            &["--speed", "--dt"],
            &["--minimise", "--control", "--contact"],
            &["--set", "--vary", "--constraint"]
        ),
        proptest::collection::vec(any_number(), 1..3)
            .prop_map(|v| vec!["--speeds".to_string(), v.join(",")]),
        (any_word(), any_number(), any_number())
            .prop_map(|(n, lo, hi)| vec!["--vary".to_string(), format!("{n}={lo}:{hi}")]),
    ]
    .boxed();
    const SEARCH: &[&str] = &[
        "optimise",
        "--minimise",
        "a_wz_rms",
        "--vary",
        "c_wz=500:4000",
        "--particles",
        "4",
        "--iterations",
        "1",
        "--duration",
        "0.3",
    ];
    prop_oneof![
        with(&["simulate"], run.clone()),
        with(&["simulate", "--road", "bump"], run),
        with(
            &["sweep", "--param", "speed", "--values", "10,20"],
            sweep.clone()
        ),
        with(&["sweep", "--param", "k_wz", "--values", "2e4,3e4"], sweep),
        range,
        with(&["frf", "--response", "r_dz", "--points", "20"], frf),
        with(&["road", "--distance", "5"], road),
        with(&["modes"], modes),
        with(&["params"], params),
        with(&["simulate", "--duration", "0.5"], controlled),
        with(&["fmu", "--out", "car.fmu"], fmu),
        with(
            &[
                "optimise",
                "--pareto",
                "--grid",
                "3",
                "--minimise",
                "a_wz_rms",
                "--vary",
                "c_wz=500:4000",
                "--duration",
                "0.3"
            ],
            design.clone()
        ),
        (proptest::collection::vec(design, 1..3), proptest::bool::ANY).prop_map(
            |(flags, report)| {
                // The search, with a design report half the time.
                let mut args: Vec<String> = SEARCH.iter().map(|s| s.to_string()).collect();
                if report {
                    args.extend(["--report".to_string(), "rep".to_string()]);
                }
                args.extend(flags.into_iter().flatten());
                args
            }
        ),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: std::env::var("PROPTEST_CASES").ok().and_then(|c| c.parse().ok()).unwrap_or(64),
        ..ProptestConfig::default()
    })]

    #[test]
    fn hostile_argument_values_never_panic(args in any_case()) {
        let dir = tempfile::tempdir().unwrap();
        let output = common::fullcar(dir.path())
            .args(&args)
            .timeout(Duration::from_secs(120))
            .output()
            .unwrap();
        let message = String::from_utf8_lossy(&output.stderr);
        let code = output.status.code();
        prop_assert!(matches!(code, Some(0..=2)), "{args:?}: exit {code:?}\n{message}");
        prop_assert!(!message.contains("panicked"), "{args:?}: {message}");
        if code != Some(0) {
            let lines = message.lines().filter(|l| !l.starts_with("fullcar: warning")).count();
            prop_assert_eq!(lines, 1, "{:?}: {}", args, message);
        }
    }
}
