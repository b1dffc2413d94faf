//! `fullcar serve`: each endpoint of the API against the command line's result for the same
//! car, road and speed (the same bits, where both compute the same thing), bad bodies refused
//! in one line with the server still up, and the bounds on work, bodies and time.

mod common;

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::path::Path;
use std::process::{Child, Command, Stdio};

use serde_json::{Value, json};

/// A server on a free port, stopped when dropped.
struct Server {
    child: Child,
    port: u16,
}

impl Server {
    fn start(extra: &[&str]) -> Self {
        let mut child = Command::new(assert_cmd::cargo::cargo_bin("fullcar"))
            .args(["serve", "--port", "0"])
            .args(extra)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let mut line = String::new();
        BufReader::new(child.stdout.take().unwrap())
            .read_line(&mut line)
            .unwrap();
        // "fullcar serve: the explorer is at http://127.0.0.1:PORT/ (Ctrl-C stops it)"
        let port = line
            .split("127.0.0.1:")
            .nth(1)
            .and_then(|rest| rest.split('/').next())
            .and_then(|p| p.parse().ok())
            .unwrap_or_else(|| panic!("no address in {line:?}"));
        Self { child, port }
    }

    /// One request, answered: its status and body.
    fn request(
        &self,
        method: &str,
        path: &str,
        headers: &[(&str, &str)],
        body: &[u8],
    ) -> (u16, Vec<u8>) {
        let mut stream = TcpStream::connect(("127.0.0.1", self.port)).unwrap();
        let mut head = format!(
            "{method} {path} HTTP/1.1\r\nHost: 127.0.0.1:{}\r\nContent-Length: {}\r\nConnection: close\r\n",
            self.port,
            body.len()
        );
        for (name, value) in headers {
            head.push_str(&format!("{name}: {value}\r\n"));
        }
        head.push_str("\r\n");
        stream.write_all(head.as_bytes()).unwrap();
        // A body over the limit is refused before it is all read: the rest may not be taken.
        let _ = stream.write_all(body);
        let mut answer = Vec::new();
        stream.read_to_end(&mut answer).unwrap();
        let split = answer
            .windows(4)
            .position(|w| w == b"\r\n\r\n")
            .expect("an HTTP answer");
        let status_line = String::from_utf8_lossy(&answer[..split]).to_string();
        let status = status_line.split(' ').nth(1).unwrap().parse().unwrap();
        (status, answer[split + 4..].to_vec())
    }

    /// A POST of JSON, its status and answer.
    fn post(&self, path: &str, body: &Value) -> (u16, Value) {
        let (status, bytes) = self.request(
            "POST",
            path,
            &[("Content-Type", "application/json")],
            body.to_string().as_bytes(),
        );
        (status, serde_json::from_slice(&bytes).unwrap())
    }

    /// A POST that must succeed.
    fn answer(&self, path: &str, body: &Value) -> Value {
        let (status, answer) = self.post(path, body);
        assert_eq!(status, 200, "{path} {body}: {answer}");
        answer
    }

    /// Whether the server still answers.
    fn alive(&self) -> bool {
        self.request("GET", "/api/settings", &[], b"").0 == 200
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn read_json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

use common::read_csv;

/// `fullcar ARGS --metrics m.json` run in `dir`: the document it writes.
fn cli_metrics(dir: &Path, args: &[&str]) -> Value {
    let mut args = args.to_vec();
    args.extend(["--metrics", "m.json"]);
    common::succeeds(dir, &args);
    read_json(&dir.join("m.json"))
}

fn numbers(value: &Value) -> Vec<f64> {
    value
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect()
}

/// The run's metadata without the command line, which names a different face.
fn without_command(mut document: Value) -> Value {
    document["run"].as_object_mut().unwrap().remove("command");
    document
}

#[test]
fn a_run_is_the_command_line_s_to_the_last_bit_and_its_command_reproduces_it() {
    let server = Server::start(&[]);
    let dir = tempfile::tempdir().unwrap();
    let body = json!({
        "car": {"c_wz": 1200, "contact": "unilateral", "m_c": 900},
        "road": {"type": "bump", "height": 0.08, "side": "left"},
        "speed": 10,
        "duration": 3,
        "signals": ["t", "a_wz", "r_dz_ddot", "tyre_force_w2"],
    });
    let answer = server.answer("/api/simulate", &body);
    common::succeeds(
        dir.path(),
        &[
            "simulate",
            "--set",
            "c_wz=1200",
            "--set",
            "m_c=900",
            "--contact",
            "unilateral",
            "--road",
            "bump",
            "--road-set",
            "height=0.08",
            "--road-set",
            "side=left",
            "--speed",
            "10",
            "--duration",
            "3",
            "--metrics",
            "m.json",
            "--out",
            "run.csv",
        ],
    );
    let cli = read_json(&dir.path().join("m.json"));
    // Every section of `simulate --metrics`, the same numbers (JSON's shortest round-trip
    // form reads back to the same bits).
    for key in ["model", "comfort", "road_holding", "working_space"] {
        assert_eq!(answer[key], cli[key], "{key}");
    }
    assert_eq!(
        without_command(answer.clone())["run"],
        without_command(cli)["run"]
    );
    // The arrays the plots draw are the history's columns.
    let (header, rows) = read_csv(&dir.path().join("run.csv"));
    for name in ["t", "a_wz", "r_dz_ddot", "tyre_force_w2"] {
        let c = header.iter().position(|h| h == name).unwrap();
        let column: Vec<f64> = rows.iter().map(|r| r[c]).collect();
        assert_eq!(numbers(&answer["history"][name]), column, "{name}");
    }
    // The command line the answer gives, run, writes the same metrics.
    let command = answer["run"]["command"].as_str().unwrap();
    assert!(command.contains("--set c_wz=1200"), "{command}");
    let args: Vec<&str> = command.split(' ').skip(1).collect();
    let mut args = args.clone();
    args.extend(["--metrics", "again.json"]);
    common::succeeds(dir.path(), &args);
    let again = read_json(&dir.path().join("again.json"));
    for key in ["comfort", "road_holding", "working_space"] {
        assert_eq!(answer[key], again[key], "{key} of `{command}`");
    }
}

#[test]
fn a_sweep_is_the_command_line_s_csv_and_an_ensemble_its_statistics() {
    let server = Server::start(&[]);
    let dir = tempfile::tempdir().unwrap();
    let answer = server.answer(
        "/api/sweep",
        &json!({"param": "speed", "values": [5, 12.5, 30], "outputs": ["peaks", "comfort"]}),
    );
    common::succeeds(
        dir.path(),
        &[
            "sweep",
            "--speeds",
            "5,12.5,30",
            "--outputs",
            "peaks,comfort",
            "--out",
            "s.csv",
        ],
    );
    let (header, rows) = read_csv(&dir.path().join("s.csv"));
    assert_eq!(answer["columns"], json!(header));
    let answered: Vec<Vec<f64>> = answer["rows"]
        .as_array()
        .unwrap()
        .iter()
        .map(numbers)
        .collect();
    assert_eq!(answered, rows);

    // A parameter over a random road, repeated on three seeds from the road's own.
    let answer = server.answer(
        "/api/sweep",
        &json!({
            "param": "c_wz", "values": [800, 1600], "speed": 15, "distance": 60,
            "road": {"type": "iso8608", "class": "D", "seed": 4}, "seeds": 3,
            "outputs": ["road-holding"],
        }),
    );
    common::succeeds(
        dir.path(),
        &[
            "sweep",
            "--param",
            "c_wz",
            "--values",
            "800,1600",
            "--speed",
            "15",
            "--distance",
            "60",
            "--road",
            "iso8608",
            "--road-set",
            "class=D",
            "--seed",
            "4",
            "--seeds",
            "3",
            "--outputs",
            "road-holding",
            "--out",
            "e.csv",
        ],
    );
    let (header, rows) = read_csv(&dir.path().join("e.csv"));
    assert_eq!(answer["columns"], json!(header));
    assert!(header.iter().any(|h| h.ends_with("_se")), "{header:?}");
    let answered: Vec<Vec<f64>> = answer["rows"]
        .as_array()
        .unwrap()
        .iter()
        .map(numbers)
        .collect();
    assert_eq!(answered, rows);
}

#[test]
fn modes_and_frequency_responses_are_the_command_line_s() {
    let server = Server::start(&[]);
    let dir = tempfile::tempdir().unwrap();
    let answer = server.answer("/api/modes", &json!({"car": {"k_dz": 30000}}));
    let output = common::succeeds(
        dir.path(),
        &["modes", "--set", "k_dz=30000", "--format", "json"],
    );
    let cli: Value = serde_json::from_slice(&output.stdout).unwrap();
    assert_eq!(answer["modes"], cli["modes"]);
    assert_eq!(answer["coordinates"], cli["coordinates"]);
    // One drawable shape per undamped mode, scaled to 1 at its largest coordinate.
    let undamped = cli["modes"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|m| m["kind"] == "undamped")
        .count();
    let shapes = answer["shapes"].as_array().unwrap();
    assert_eq!(shapes.len(), undamped);
    for shape in shapes {
        let largest = numbers(shape).iter().fold(0.0f64, |m, x| m.max(x.abs()));
        assert!((largest - 1.0).abs() < 1e-15, "{largest}");
    }

    let answer = server.answer(
        "/api/frf",
        &json!({"car": {"c_wz": 2000}, "response": "theta_cx", "input": "paper-road", "speed": 12, "freqs": [0.5, 20], "points": 50}),
    );
    common::succeeds(
        dir.path(),
        &[
            "frf",
            "--set",
            "c_wz=2000",
            "--response",
            "theta_cx",
            "--input",
            "paper-road",
            "--speed",
            "12",
            "--freqs",
            "0.5:20",
            "--points",
            "50",
            "--out",
            "f.csv",
        ],
    );
    let (header, rows) = read_csv(&dir.path().join("f.csv"));
    assert_eq!(header, ["f_hz", "magnitude", "phase_deg"]);
    for (c, name) in header.iter().enumerate() {
        let column: Vec<f64> = rows.iter().map(|r| r[c]).collect();
        assert_eq!(numbers(&answer["columns"][name]), column, "{name}");
    }
    // Its command line writes the same CSV.
    let command = answer["command"].as_str().unwrap().to_string();
    let mut args: Vec<&str> = command.split(' ').skip(1).collect();
    args.extend(["--out", "again.csv"]);
    common::succeeds(dir.path(), &args);
    assert_eq!(read_csv(&dir.path().join("again.csv")).1, rows, "{command}");
}

#[test]
fn a_spectral_response_is_the_command_line_s_r_m_s_and_psds() {
    let server = Server::start(&[]);
    let dir = tempfile::tempdir().unwrap();
    let answer = server.answer(
        "/api/spectral",
        &json!({"car": {"c_wz": 1500}, "road": {"type": "iso8608", "class": "D", "correlation": 0.5}, "speed": 25}),
    );
    common::succeeds(
        dir.path(),
        &[
            "spectral",
            "--set",
            "c_wz=1500",
            "--road-set",
            "class=D",
            "--road-set",
            "correlation=0.5",
            "--speed",
            "25",
            "--out",
            "s.csv",
            "--psd",
            "p",
        ],
    );
    let (header, rows) = read_csv(&dir.path().join("s.csv"));
    assert_eq!(header[0], "speed");
    assert_eq!(answer["names"], json!(header[1..]));
    for (c, name) in header.iter().enumerate().skip(1) {
        assert_eq!(
            answer["columns"][name].as_f64().unwrap(),
            rows[0][c],
            "{name}"
        );
    }
    let (header, rows) = read_csv(&dir.path().join("p.csv"));
    assert_eq!(answer["psd"].as_object().unwrap().len(), header.len());
    for (c, name) in header.iter().enumerate() {
        let column: Vec<f64> = rows.iter().map(|r| r[c]).collect();
        assert_eq!(numbers(&answer["psd"][name]), column, "{name}");
    }
    // Its command line writes the same r.m.s.
    let command = answer["command"].as_str().unwrap().to_string();
    let again = tempfile::tempdir().unwrap();
    common::succeeds(
        again.path(),
        &command.split(' ').skip(1).collect::<Vec<_>>(),
    );
    assert_eq!(
        read_csv(&again.path().join("spectral.csv")).1,
        read_csv(&dir.path().join("s.csv")).1
    );
    // A road that is not random, and a car that is not linear, are refused.
    let (status, answer) = server.post("/api/spectral", &json!({"road": {"type": "bump"}}));
    assert_eq!(status, 400);
    assert!(
        answer["error"]
            .as_str()
            .unwrap()
            .contains("not a random road"),
        "{answer}"
    );
    let (status, answer) = server.post("/api/spectral", &json!({"car": {"contact": "unilateral"}}));
    assert_eq!(status, 400);
    assert!(
        answer["error"].as_str().unwrap().contains("linear car"),
        "{answer}"
    );
}

#[test]
fn uploads_are_read_in_memory_as_the_command_line_reads_their_files() {
    let server = Server::start(&[]);
    let dir = tempfile::tempdir().unwrap();
    // A measured profile: a 40 mm ramp on the right, the left flat.
    let profile = "distance,right,left\n0,0,0\n5,0,0\n6,0.04,0\n30,0.04,0\n";
    std::fs::write(dir.path().join("profile.csv"), profile).unwrap();
    let answer = server.answer(
        "/api/simulate",
        &json!({"road": {"type": "measured", "profile_csv": profile}, "speed": 8, "duration": 2}),
    );
    let cli = cli_metrics(
        dir.path(),
        &[
            "simulate",
            "--road-csv",
            "profile.csv",
            "--speed",
            "8",
            "--duration",
            "2",
        ],
    );
    assert_eq!(answer["comfort"], cli["comfort"]);
    assert_eq!(answer["road_holding"], cli["road_holding"]);

    // An OpenCRG surface, its text uploaded.
    let crg =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/roads/crg/handmade_sloped.crg");
    let text = std::fs::read_to_string(&crg).unwrap();
    let answer = server.answer(
        "/api/simulate",
        &json!({"road": {"type": "crg", "crg": text, "crg_name": "handmade_sloped.crg"}, "speed": 5, "duration": 2}),
    );
    let crg = crg.to_str().unwrap();
    let cli = cli_metrics(
        dir.path(),
        &[
            "simulate",
            "--road-file",
            crg,
            "--speed",
            "5",
            "--duration",
            "2",
        ],
    );
    assert_eq!(answer["comfort"], cli["comfort"]);
    assert_eq!(answer["working_space"], cli["working_space"]);

    // A parameter file's text, as the car: the CLI's --config of the same file.
    let file =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/light_car_unilateral.toml");
    let toml = std::fs::read_to_string(&file).unwrap();
    let answer = server.answer("/api/simulate", &json!({"car": toml, "duration": 2}));
    let file = file.to_str().unwrap();
    let cli = cli_metrics(
        dir.path(),
        &["simulate", "--config", file, "--duration", "2"],
    );
    assert_eq!(answer["model"], cli["model"]);
    assert_eq!(answer["road_holding"], cli["road_holding"]);
    assert_eq!(answer["run"]["vehicle"], cli["run"]["vehicle"]);
}

/// A refusal: the status, one line, and the server still up.
fn assert_refused(
    server: &Server,
    path: &str,
    body: &[u8],
    content_type: &str,
    status: u16,
    needle: &str,
) {
    let (got, bytes) = server.request("POST", path, &[("Content-Type", content_type)], body);
    let answer: Value = serde_json::from_slice(&bytes)
        .unwrap_or_else(|_| panic!("{}", String::from_utf8_lossy(&bytes)));
    let message = answer["error"]
        .as_str()
        .unwrap_or_else(|| panic!("{answer}"));
    assert_eq!(
        got,
        status,
        "{}: {message}",
        String::from_utf8_lossy(&body[..body.len().min(80)])
    );
    assert!(!message.contains('\n'), "{message}");
    assert!(message.contains(needle), "`{needle}` not in `{message}`");
    assert!(server.alive(), "the server went down after {message}");
}

#[test]
fn bad_bodies_are_refused_in_one_line_and_the_server_stays_up() {
    let server = Server::start(&[]);
    let json = "application/json";
    let refused = |body: &str, status, needle| {
        assert_refused(
            &server,
            "/api/simulate",
            body.as_bytes(),
            json,
            status,
            needle,
        )
    };
    refused("{\"speed\": 20,", 400, "not JSON");
    refused("{\"speed\": NaN}", 400, "not JSON");
    refused("[1, 2]", 400, "not allowed");
    refused("{\"sped\": 20}", 400, "unknown key `sped`");
    refused("{\"speed\": \"fast\"}", 400, "not allowed");
    refused(
        "{\"car\": {\"c_wzz\": 1}}",
        400,
        "unknown parameter `c_wzz`",
    );
    refused("{\"car\": {\"m_c\": null}}", 400, "m_c is null");
    refused("{\"car\": {\"contact\": \"glue\"}}", 400, "glue");
    refused(
        "{\"road\": {\"type\": \"iso8608\", \"class\": \"Q\"}}",
        400,
        "Q",
    );
    refused(
        "{\"road\": {\"type\": \"measured\", \"file\": \"/etc/passwd\"}}",
        400,
        "file on the server",
    );
    refused("{\"duration\": 1e300}", 400, "duration");
    refused("{\"duration\": 1e999}", 400, "not JSON");
    refused(
        "{\"duration\": 500}",
        400,
        "more than the 200000 one request may",
    );
    refused("{\"speed\": 150, \"duration\": 150}", 400, "of road");
    refused("{\"signals\": [\"t\", \"nope\"]}", 400, "signal `nope`");
    refused("{\"method\": \"leapfrog\"}", 400, "leapfrog");
    let huge = vec![b' '; 9 << 20];
    assert_refused(
        &server,
        "/api/simulate",
        &huge,
        json,
        413,
        "over 8388608 bytes",
    );
    assert_refused(
        &server,
        "/api/simulate",
        b"{}",
        "text/plain",
        415,
        "Content-Type: application/json",
    );
    let sweep = |body: &str, status, needle| {
        assert_refused(&server, "/api/sweep", body.as_bytes(), json, status, needle)
    };
    sweep(
        "{\"values\": [1, 2], \"from\": 1, \"to\": 2, \"step\": 1}",
        400,
        "one or the other",
    );
    sweep(
        "{\"from\": 1, \"to\": 5000, \"step\": 1}",
        400,
        "more than the 1000",
    );
    sweep("{\"values\": [1, 2], \"param\": \"k_zz\"}", 400, "k_zz");
    sweep(
        "{\"from\": 3, \"to\": 50, \"step\": 0.1, \"duration\": 50}",
        400,
        "samples together",
    );
    sweep(
        "{\"values\": [20], \"road\": {\"type\": \"iso8608\"}, \"seeds\": 40, \"duration\": 30}",
        400,
        "random roads",
    );
    let modes = |body: &str, status, needle| {
        assert_refused(&server, "/api/modes", body.as_bytes(), json, status, needle)
    };
    modes("{\"lambda\": -1}", 400, "lambda");
    modes(
        "{\"response\": \"r_dz\"}",
        400,
        "response is not one of the modes'",
    );
    let frf = |body: &str, status, needle| {
        assert_refused(&server, "/api/frf", body.as_bytes(), json, status, needle)
    };
    frf("{}", 400, "response is missing");
    frf("{\"response\": \"r_zz\"}", 400, "r_zz");
    frf(
        "{\"response\": \"r_dz\", \"points\": 100000000}",
        400,
        "points",
    );

    // The message of a bad value is the command line's.
    let dir = tempfile::tempdir().unwrap();
    let output = common::fullcar(dir.path())
        .args(["simulate", "--set", "c_wz=-5"])
        .output()
        .unwrap();
    let cli = String::from_utf8_lossy(&output.stderr);
    let (_, answer) = server.post("/api/simulate", &json!({"car": {"c_wz": -5}}));
    let message = answer["error"].as_str().unwrap();
    let rule = message.split_once(": ").map_or(message, |(_, rule)| rule);
    assert!(cli.contains(rule), "`{rule}` not in the CLI's `{cli}`");

    // Nothing else is served; the wrong method and an unknown path are refused, and a request
    // to another host name (a site pointing its name at 127.0.0.1) too.
    assert_eq!(server.request("GET", "/api/simulate", &[], b"").0, 405);
    assert_eq!(server.request("GET", "/../../etc/passwd", &[], b"").0, 404);
    let mut stream = TcpStream::connect(("127.0.0.1", server.port)).unwrap();
    stream
        .write_all(b"GET / HTTP/1.1\r\nHost: attacker.example:80\r\nConnection: close\r\n\r\n")
        .unwrap();
    let mut answer = String::new();
    stream.read_to_string(&mut answer).unwrap();
    assert!(answer.starts_with("HTTP/1.1 421"), "{answer}");
    assert!(server.alive());
}

#[test]
fn the_page_and_its_files_are_served_from_the_binary() {
    let server = Server::start(&[]);
    let (status, page) = server.request("GET", "/", &[], b"");
    assert_eq!(status, 200);
    let page = String::from_utf8(page).unwrap();
    for file in [
        "/app.js",
        "/style.css",
        "/uPlot.iife.min.js",
        "/uPlot.min.css",
        "/uPlot-LICENSE.txt",
    ] {
        if file != "/uPlot-LICENSE.txt" {
            assert!(
                page.contains(&format!("\"{file}\"")),
                "{file} is not on the page"
            );
        }
        let (status, bytes) = server.request("GET", file, &[], b"");
        assert_eq!(status, 200, "{file}");
        assert!(bytes.len() > 500, "{file}");
    }
    // The settings the page is made from are the core's table.
    let (_, bytes) = server.request("GET", "/api/settings", &[], b"");
    let settings: Value = serde_json::from_slice(&bytes).unwrap();
    let names: Vec<&str> = settings["settings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["name"].as_str().unwrap())
        .collect();
    let core: Vec<&str> = fullcar::model::settings::SETTINGS
        .iter()
        .map(|s| s.name)
        .collect();
    assert_eq!(names, core);
}

#[test]
fn concurrent_requests_are_all_answered_and_a_slow_one_is_given_up() {
    let server = Server::start(&["--timeout", "0.3"]);
    // 50 requests at once from localhost (a bounded load test): every one answered, the same.
    let answers: Vec<(u16, Value)> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..50)
            .map(|i| {
                let server = &server;
                scope.spawn(move || {
                    server.post("/api/simulate", &json!({"car": {"c_wz": 1000 + 10 * (i % 5)}, "duration": 1, "signals": ["t"]}))
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for (i, (status, answer)) in answers.iter().enumerate() {
        assert_eq!(*status, 200, "request {i}: {answer}");
        assert_eq!(answer["comfort"], answers[i % 5].1["comfort"]);
    }
    // A sweep longer than the timeout is refused, and the server answers the next request.
    let (status, answer) = server.post(
        "/api/sweep",
        &json!({"param": "speed", "from": 3, "to": 50, "step": 0.1, "duration": 20}),
    );
    assert_eq!(status, 503, "{answer}");
    assert!(
        answer["error"]
            .as_str()
            .unwrap()
            .contains("longer than 0.3 s"),
        "{answer}"
    );
    assert!(server.alive());
}

#[test]
fn the_command_line_of_serve_refuses_bad_flags_and_a_taken_port_in_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let output = common::fullcar(dir.path())
        .args(["serve", "--timeout", "-1"])
        .output()
        .unwrap();
    let message = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{message}");
    assert_eq!(message.trim_end().lines().count(), 1, "{message}");
    assert!(message.contains("--timeout -1 is not allowed"), "{message}");
    // A port another server holds: a failure at run time, exit 1, one line.
    let server = Server::start(&[]);
    let output = common::fullcar(dir.path())
        .args(["serve", "--port", &server.port.to_string()])
        .output()
        .unwrap();
    let message = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{message}");
    assert_eq!(message.trim_end().lines().count(), 1, "{message}");
    assert!(
        message.contains(&format!("cannot listen on 127.0.0.1:{}", server.port)),
        "{message}"
    );
    assert!(server.alive());
}

#[test]
fn a_server_off_loopback_is_warned_about_and_answers_any_host_name() {
    let mut child = Command::new(assert_cmd::cargo::cargo_bin("fullcar"))
        .args(["serve", "--host", "0.0.0.0", "--port", "0"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut warning = String::new();
    BufReader::new(child.stderr.take().unwrap())
        .read_line(&mut warning)
        .unwrap();
    let mut line = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut line)
        .unwrap();
    assert!(warning.contains("not on loopback"), "{warning}");
    let port: u16 = line
        .split("0.0.0.0:")
        .nth(1)
        .and_then(|rest| rest.split('/').next())
        .and_then(|p| p.parse().ok())
        .unwrap_or_else(|| panic!("no address in {line:?}"));
    let mut stream = TcpStream::connect(("127.0.0.1", port)).unwrap();
    stream
        .write_all(
            b"GET /api/settings HTTP/1.1\r\nHost: explorer.lab:80\r\nConnection: close\r\n\r\n",
        )
        .unwrap();
    let mut answer = String::new();
    stream.read_to_string(&mut answer).unwrap();
    let _ = child.kill();
    let _ = child.wait();
    assert!(
        answer.starts_with("HTTP/1.1 200"),
        "{}",
        &answer[..answer.len().min(200)]
    );
}
