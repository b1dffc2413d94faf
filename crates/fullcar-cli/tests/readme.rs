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
