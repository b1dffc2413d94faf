//! Every command of the README and of the manual's pages runs as written, in order (the
//! README, then the pages as `docs/README.md` lists them), in a fresh directory holding what
//! the commands read (`examples/`, `docs/roads/measured_example.csv`): each line of their `sh`
//! blocks that starts with `fullcar` (or is the first screen's `cargo run --release --
//! reproduce`) is run by the shell with the built binary first on `PATH`, and must succeed.
//! Files a command writes stay for the ones after it (`fullcar params > car.toml`, then
//! `--config car.toml`).

use std::path::Path;

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_dir(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), target).unwrap();
        }
    }
}

/// A page's command lines, comments cut, in order.
fn commands(readme: &str) -> Vec<String> {
    let mut inside = false;
    let mut out = Vec::new();
    for line in readme.lines() {
        if line.starts_with("```") {
            inside = !inside && line.trim() == "```sh";
            continue;
        }
        if !inside {
            continue;
        }
        let command = match line.find("  #") {
            Some(i) => &line[..i],
            None => line,
        }
        .trim();
        if let Some(rest) = command.strip_prefix("cargo run --release -- ") {
            out.push(format!("fullcar {rest}"));
        } else if command.starts_with("fullcar ") {
            out.push(command.to_string());
        }
    }
    out
}

/// The manual's pages in the order its index lists them: its links to `.md` files of `docs/`.
fn pages(index: &str) -> Vec<String> {
    let mut out = Vec::new();
    for part in index.split("](").skip(1) {
        let Some(end) = part.find(')') else {
            continue;
        };
        let target = &part[..end];
        if target.ends_with(".md") && !target.contains('/') && !out.iter().any(|p| p == target) {
            out.push(target.to_string());
        }
    }
    out
}

#[test]
fn every_readme_and_manual_command_runs_as_written_in_order() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    let mut all = commands(&readme);
    let index = std::fs::read_to_string(root.join("docs/README.md")).unwrap();
    let pages = pages(&index);
    // Every page of docs/ is in the index, and the index names only pages that exist.
    let mut on_disk: Vec<String> = std::fs::read_dir(root.join("docs"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|name| name.ends_with(".md") && name != "README.md")
        .collect();
    on_disk.sort();
    let mut listed = pages.clone();
    listed.sort();
    assert_eq!(listed, on_disk, "docs/README.md lists every page");
    for page in &pages {
        let text = std::fs::read_to_string(root.join("docs").join(page)).unwrap();
        all.extend(commands(&text));
    }
    for extra in ["CONTRIBUTING.md", "ARCHITECTURE.md"] {
        let text = std::fs::read_to_string(root.join(extra)).unwrap();
        all.extend(commands(&text));
    }
    assert!(all.len() >= 30, "{} commands found", all.len());
    let dir = tempfile::tempdir().unwrap();
    copy_dir(&root.join("examples"), &dir.path().join("examples"));
    std::fs::create_dir_all(dir.path().join("docs/roads")).unwrap();
    std::fs::copy(
        root.join("docs/roads/measured_example.csv"),
        dir.path().join("docs/roads/measured_example.csv"),
    )
    .unwrap();
    let binary = assert_cmd::cargo::cargo_bin("fullcar");
    let path = format!(
        "{}:{}",
        binary.parent().unwrap().display(),
        std::env::var("PATH").unwrap_or_default()
    );
    for command in &all {
        let output = std::process::Command::new("sh")
            .arg("-c")
            .arg(command)
            .current_dir(dir.path())
            .env("PATH", &path)
            .output()
            .unwrap();
        assert!(
            output.status.success(),
            "`{command}` failed: {}",
            String::from_utf8_lossy(&output.stderr)
        );
    }
    numbers_the_pages_quote_are_their_commands(&root, dir.path());
}

/// A CSV the commands wrote: its header and its rows as text.
fn table(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut reader = csv::Reader::from_path(path).unwrap();
    let header = reader.headers().unwrap().iter().map(String::from).collect();
    let rows = reader
        .records()
        .map(|r| r.unwrap().iter().map(String::from).collect())
        .collect();
    (header, rows)
}

/// Every number the README and the pages quote from a command's result (timings aside, which
/// name the machine), computed again here from the files the walk above wrote, and looked
/// for in the text as the text writes it.
fn numbers_the_pages_quote_are_their_commands(root: &Path, dir: &Path) {
    // Whitespace as one space: a quoted number may sit across a line break.
    let page = |name: &str| {
        let text = std::fs::read_to_string(root.join(name)).unwrap();
        text.split_whitespace().collect::<Vec<_>>().join(" ")
    };
    let says = |text: &str, name: &str, quoted: &str| {
        assert!(
            text.contains(quoted),
            "{name} should say `{quoted}`, from its command's result"
        );
    };
    // README: the ledger's counts, from findings.json.
    let findings: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("results/findings.json")).unwrap())
            .unwrap();
    let counts = &findings["linear"]["counts"];
    let readme = page("README.md");
    says(
        &readme,
        "README.md",
        &format!("into {} atomic claims", counts["claims"]),
    );
    says(
        &readme,
        "README.md",
        &format!(
            "**{} hold, {} hold in part, {} do not**",
            counts["holds"], counts["partly"], counts["fails"]
        ),
    );
    // The Pareto front of docs/optimise.md, from front.csv.
    let optimise = page("docs/optimise.md");
    let (header, rows) = table(&dir.join("front.csv"));
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let number = |row: &Vec<String>, name: &str| row[col(name)].parse::<f64>().unwrap();
    let (base, grid) = (&rows[0], &rows[1..]);
    let better = grid
        .iter()
        .filter(|r| {
            number(r, "a_wz_rms") < number(base, "a_wz_rms")
                && number(r, "tyre_load_rms") < number(base, "tyre_load_rms")
        })
        .count();
    says(
        &optimise,
        "docs/optimise.md",
        &format!("{better} of the {} designs are better in both", grid.len()),
    );
    let front: Vec<&Vec<String>> = grid.iter().filter(|r| r[col("on_front")] == "1").collect();
    let springs: std::collections::BTreeSet<String> =
        front.iter().map(|r| r[col("k_wz")].clone()).collect();
    assert_eq!(
        springs.len(),
        1,
        "the front lies at one spring: {springs:?}"
    );
    says(
        &optimise,
        "docs/optimise.md",
        &format!(
            "softest spring of the grid, {}",
            springs.iter().next().unwrap()
        ),
    );
    let best = |metric: &str| {
        front
            .iter()
            .min_by(|a, b| number(a, metric).total_cmp(&number(b, metric)))
            .map(|r| number(r, "c_wz").round())
            .unwrap()
    };
    says(
        &optimise,
        "docs/optimise.md",
        &format!(
            "({} N·s/m is best for comfort, {} for the tyres)",
            best("a_wz_rms"),
            best("tyre_load_rms")
        ),
    );
    // The design report's class C changes, from design/report.csv.
    let (header, rows) = table(&dir.join("design/report.csv"));
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let class_c: Vec<&Vec<String>> = rows.iter().filter(|r| r[0].contains("8608")).collect();
    let value = |design: &str, metric: &str| {
        class_c
            .iter()
            .find(|r| r[col("design")].contains(design))
            .map(|r| r[col(metric)].parse::<f64>().unwrap())
            .unwrap()
    };
    let change = |design: &str, metric: &str| {
        (100.0 * (value(design, metric) / value("base car", metric) - 1.0))
            .round()
            .abs()
    };
    for quoted in [
        format!(
            "rides {} % better than Table 1's and holds the road {} % better",
            change("optimised", "a_wz_rms"),
            change("optimised", "tyre_load_rms")
        ),
        format!("skyhook rides {} % better", change("skyhook", "a_wz_rms")),
        format!(
            "loads the tyres {} % more",
            change("skyhook", "tyre_load_rms")
        ),
        format!(
            "the LQR rides {} % better, holds the road {} % better and uses {} % less travel",
            change("LQR", "a_wz_rms"),
            change("LQR", "tyre_load_rms"),
            change("LQR", "peak_travel")
        ),
        format!(
            "about {} N r.m.s. of actuator force",
            (value("LQR", "actuator_force_rms") / 100.0).round() * 100.0
        ),
    ] {
        says(&optimise, "docs/optimise.md", &quoted);
    }
    let best_toml = std::fs::read_to_string(dir.join("design/best.toml")).unwrap();
    let c_wz: f64 = best_toml
        .lines()
        .find_map(|l| l.strip_prefix("c_w1z = "))
        .and_then(|rest| rest.split_whitespace().next())
        .and_then(|v| v.parse().ok())
        .unwrap();
    says(
        &optimise,
        "docs/optimise.md",
        &format!("c_wz = {} N·s/m", c_wz.round()),
    );
}

/// The examples of a command's `--help` (its `after_help`): each line that starts with
/// `fullcar`, continuation lines (ending in `\`) joined, comments cut.
fn help_examples(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut pending = String::new();
    for line in text.lines() {
        let line = match line.find("  #") {
            Some(i) => &line[..i],
            None => line,
        }
        .trim();
        if pending.is_empty() && !line.starts_with("fullcar ") {
            continue;
        }
        match line.strip_suffix('\\') {
            Some(start) => {
                pending.push_str(start);
                pending.push(' ');
            }
            None => {
                pending.push_str(line);
                out.push(std::mem::take(&mut pending));
            }
        }
    }
    out
}

#[test]
fn every_example_of_every_command_s_help_runs_as_written() {
    use clap::CommandFactory;
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let binary = assert_cmd::cargo::cargo_bin("fullcar");
    let path = format!(
        "{}:{}",
        binary.parent().unwrap().display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let cli = fullcar_cli::cli::Cli::command();
    let mut count = 0;
    for command in cli.get_subcommands() {
        let name = command.get_name();
        let examples = help_examples(
            &command
                .get_after_help()
                .map(|h| h.to_string())
                .unwrap_or_default(),
        );
        if ["help"].contains(&name) {
            continue;
        }
        assert!(
            !examples.is_empty(),
            "`fullcar {name} --help` has no examples"
        );
        // Each command's examples in order in a fresh directory with the example files.
        let dir = tempfile::tempdir().unwrap();
        copy_dir(&root.join("examples"), &dir.path().join("examples"));
        for example in &examples {
            assert!(
                example.starts_with(&format!("fullcar {name} ")) || example.starts_with("fullcar "),
                "{example}"
            );
            if name == "serve" {
                serves(example, dir.path(), &path);
                count += 1;
                continue;
            }
            let output = std::process::Command::new("sh")
                .arg("-c")
                .arg(example)
                .current_dir(dir.path())
                .env("PATH", &path)
                .output()
                .unwrap();
            assert!(
                output.status.success(),
                "`{example}` (fullcar {name} --help) failed: {}",
                String::from_utf8_lossy(&output.stderr)
            );
            count += 1;
        }
    }
    assert!(count >= 30, "{count} examples");
}

/// A `fullcar serve` example runs until stopped: it passes when it prints where the explorer
/// is, and is then stopped. On a free port (`--port 0` added unless it names one), so that a
/// server already on the default port does not fail it.
fn serves(example: &str, dir: &Path, path: &str) {
    use std::io::BufRead;
    let command = example.split("  #").next().unwrap_or(example).trim();
    let mut args: Vec<&str> = command.split_whitespace().skip(1).collect();
    if !args.contains(&"--port") {
        args.extend(["--port", "0"]);
    }
    let binary = path.split(':').next().unwrap_or_default();
    let mut child = std::process::Command::new(Path::new(binary).join("fullcar"))
        .args(&args)
        .current_dir(dir)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let mut line = String::new();
    std::io::BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut line)
        .unwrap();
    let _ = child.kill();
    let _ = child.wait();
    assert!(
        line.starts_with("fullcar serve: the explorer is at http://127.0.0.1:"),
        "`{example}` printed {line:?}"
    );
}
