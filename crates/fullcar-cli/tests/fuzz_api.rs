//! A fuzz of the explorer's API (`fullcar serve`), called in process: bodies assembled from the
//! real keys of each endpoint, near misses and garbage, with values of every JSON type (the
//! extreme doubles, huge integers, empty and long strings, nested objects), and raw bytes.
//! Every body must be answered or refused with one line and a status of 400 (500 would be a
//! bug), never a panic. The bounds are small here so that the bodies that pass run quickly.
//! The number of cases is proptest's (`PROPTEST_CASES`, 64 here by default).

use fullcar::numerics::Stop;
use fullcar_cli::serve::api::{self, ApiError, Limits};
use proptest::prelude::*;
use serde_json::{Map, Value, json};

fn any_value() -> impl Strategy<Value = Value> {
    let leaf = prop_oneof![
        4 => proptest::sample::select(vec![0.5, 1.0, 2.0, 10.0, 0.001, 0.01, 3.0, 25000.0, 0.1, 20.0])
            .prop_map(|x| json!(x)),
        2 => proptest::sample::select(vec![
            json!(0), json!(-1), json!(1e308), json!(-1e308), json!(5e-324), json!(u64::MAX),
            json!(i64::MIN), json!(null), json!(true), json!(""), json!("C"), json!("nan"),
            json!("unilateral"), json!("skyhook"), json!("bump"), json!("iso8608"), json!("x".repeat(300)),
            json!([1, 2]), json!([[0.0, 0.0], [1.0, 1000.0]]), json!({}), json!({"a": 1}),
        ]),
        1 => (-10.0f64..10.0).prop_map(|x| json!(x)),
    ];
    leaf.prop_recursive(2, 8, 3, |inner| {
        prop_oneof![
            proptest::collection::vec(inner.clone(), 0..3).prop_map(Value::Array),
            proptest::collection::vec(("[a-z_]{1,8}", inner), 0..3)
                .prop_map(|pairs| Value::Object(pairs.into_iter().collect())),
        ]
    })
}

/// A key of the endpoints' bodies, of their cars and roads, or a near miss.
fn any_key() -> impl Strategy<Value = String> {
    prop_oneof![
        8 => proptest::sample::select(vec![
            "car", "road", "speed", "duration", "dt", "method", "model", "k_z", "k_y", "window",
            "signals", "param", "values", "from", "to", "step", "distance", "outputs", "seeds",
            "lambda", "response", "input", "freqs", "points",
        ])
        .prop_map(String::from),
        1 => "[a-z_]{1,10}",
    ]
}

fn car() -> impl Strategy<Value = Value> {
    let key = proptest::sample::select(vec![
        "m_c",
        "c_wz",
        "k_wz",
        "k_w1z",
        "contact",
        "control",
        "k_wz_stop",
        "c_r",
        "R_0",
        "damper_wz",
        "lqr_force",
        "c_wz_min",
        "alpha_wz",
        "k_arb_front",
        "m_cc",
    ]);
    proptest::collection::vec((key, any_value()), 0..3).prop_map(|pairs| {
        Value::Object(pairs.into_iter().map(|(k, v)| (k.to_string(), v)).collect())
    })
}

fn road() -> impl Strategy<Value = Value> {
    // Every kind the core knows, and one it does not.
    let mut kinds = fullcar::road::RoadSpec::NAMES.to_vec();
    kinds.push("moon");
    let kind = proptest::sample::select(kinds);
    let key = proptest::sample::select(vec![
        "height",
        "length",
        "start",
        "side",
        "class",
        "seed",
        "amplitude",
        "lambda",
        "correlation",
        "file",
        "profile_csv",
        "crg",
        "depth",
        "n_max",
    ]);
    (kind, proptest::collection::vec((key, any_value()), 0..3)).prop_map(|(kind, pairs)| {
        let mut map: Map<String, Value> =
            pairs.into_iter().map(|(k, v)| (k.to_string(), v)).collect();
        map.insert("type".into(), json!(kind));
        Value::Object(map)
    })
}

fn body() -> impl Strategy<Value = Vec<u8>> {
    prop_oneof![
        6 => (proptest::option::of(car()), proptest::option::of(road()),
              proptest::collection::vec((any_key(), any_value()), 0..4))
            .prop_map(|(car, road, rest)| {
                let mut map: Map<String, Value> = rest.into_iter().collect();
                if let Some(car) = car { map.insert("car".into(), car); }
                if let Some(road) = road { map.insert("road".into(), road); }
                Value::Object(map).to_string().into_bytes()
            }),
        1 => proptest::collection::vec(any::<u8>(), 0..40),
        1 => "[\\[\\]{}\":,0-9a-z. ]{0,40}".prop_map(String::into_bytes),
    ]
}

fn check(endpoint: &str, result: Result<Value, ApiError>) -> Result<(), TestCaseError> {
    if let Err(error) = result {
        prop_assert_eq!(error.status, 400, "{}: {}", endpoint, error.message);
        prop_assert!(
            !error.message.contains('\n'),
            "{}: {}",
            endpoint,
            error.message
        );
        prop_assert!(!error.message.is_empty(), "{}", endpoint);
    }
    Ok(())
}

proptest! {
    #[test]
    fn every_body_is_answered_or_refused_in_one_line(body in body()) {
        let limits = Limits { samples: 7000, distance: 200.0, sweep_values: 4, sweep_samples: 20_000.0 };
        let stop = Stop::default();
        check("simulate", api::simulate(&body, &limits, &stop))?;
        check("sweep", api::sweep(&body, &limits, &stop))?;
        check("modes", api::modes(&body))?;
        check("frf", api::frf(&body))?;
        check("spectral", api::spectral(&body))?;
        check("car", api::car(&body))?;
    }
}
