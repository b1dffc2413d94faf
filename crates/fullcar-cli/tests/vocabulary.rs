//! The vocabulary table of `docs/vocabulary.md` holds for every subcommand: each flag clap
//! defines is in it, with its value's name and exactly the commands that take it, and the
//! rules it states hold (the main output is `--out FILE`, a directory of outputs `--out-dir
//! DIR`, a figure `STEM`, speeds `--speeds` in m/s, a band of frequencies `--freqs` in Hz).

use std::collections::{BTreeMap, BTreeSet};

use clap::CommandFactory;

/// Per flag (`--out`): its value's name (`—` for a switch) and the commands that take it.
fn defined() -> BTreeMap<String, (BTreeSet<String>, BTreeSet<String>)> {
    let mut flags: BTreeMap<String, (BTreeSet<String>, BTreeSet<String>)> = BTreeMap::new();
    // A global flag (`--quiet`) is taken by every command, listed as such.
    for arg in fullcar_cli::cli::Cli::command().get_arguments() {
        if let Some(long) = arg.get_long().filter(|_| arg.is_global_set()) {
            let entry = flags.entry(format!("--{long}")).or_default();
            entry.0.insert("—".to_string());
            entry.1.insert("every command".to_string());
        }
    }
    for command in fullcar_cli::cli::Cli::command().get_subcommands() {
        for arg in command.get_arguments() {
            let Some(long) = arg.get_long() else {
                continue;
            };
            if arg.is_hide_set() || ["help", "version"].contains(&long) {
                continue;
            }
            let value = if arg.get_action().takes_values() {
                arg.get_value_names()
                    .map(|names| {
                        names
                            .iter()
                            .map(|n| n.to_string())
                            .collect::<Vec<_>>()
                            .join(" ")
                    })
                    .unwrap_or_else(|| arg.get_id().as_str().to_uppercase())
            } else {
                "—".to_string()
            };
            let entry = flags.entry(format!("--{long}")).or_default();
            entry.0.insert(value);
            entry.1.insert(command.get_name().to_string());
        }
    }
    flags
}

/// The table's rows: flag → (value, commands).
fn documented() -> BTreeMap<String, (String, BTreeSet<String>)> {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let page = std::fs::read_to_string(root.join("docs/vocabulary.md")).unwrap();
    let mut rows = BTreeMap::new();
    for line in page.lines().filter(|l| l.starts_with("| `--")) {
        let cells: Vec<&str> = line.trim_matches('|').split(" | ").map(str::trim).collect();
        assert_eq!(cells.len(), 4, "four cells: {line}");
        let flag = cells[0].trim_matches('`').to_string();
        let value = cells[1].trim_matches('`').to_string();
        let commands = cells[3]
            .split(',')
            .map(|c| c.trim().trim_matches('`').to_string())
            .collect();
        assert!(
            rows.insert(flag.clone(), (value, commands)).is_none(),
            "{flag} twice"
        );
    }
    rows
}

#[test]
fn the_vocabulary_table_holds_for_every_subcommand() {
    let defined = defined();
    let documented = documented();
    let mut wrong = Vec::new();
    for (flag, (values, commands)) in &defined {
        // One flag, one kind of value, in every command that takes it.
        assert_eq!(
            values.len(),
            1,
            "{flag} takes {values:?} in different commands"
        );
        let value = values.iter().next().unwrap();
        match documented.get(flag) {
            None => wrong.push(format!(
                "| `{flag}` | `{value}` | … | {} |",
                commands
                    .iter()
                    .map(|c| format!("`{c}`"))
                    .collect::<Vec<_>>()
                    .join(", ")
            )),
            Some((v, c)) => {
                if v != value || c != commands {
                    wrong.push(format!(
                        "{flag}: the table says {v} in {c:?}; clap defines {value} in {commands:?}"
                    ));
                }
            }
        }
    }
    for flag in documented.keys() {
        if !defined.contains_key(flag) {
            wrong.push(format!("{flag} is in the table but no command defines it"));
        }
    }
    assert!(
        wrong.is_empty(),
        "docs/vocabulary.md:\n{}",
        wrong.join("\n")
    );
}

#[test]
fn the_rules_of_the_vocabulary_hold() {
    let defined = defined();
    let value = |flag: &str| defined[flag].0.iter().next().unwrap().clone();
    assert_eq!(value("--out"), "FILE");
    assert_eq!(value("--out-dir"), "DIR");
    assert_eq!(value("--speeds"), fullcar_cli::cli::SPEEDS);
    assert_eq!(value("--freqs"), "LO:HI");
    for (flag, (values, _)) in &defined {
        let value = values.iter().next().unwrap();
        // A directory of outputs is --out-dir, or the design report's --report; a figure
        // is a STEM (both .png and .svg) of --plot or --psd; nothing else.
        if value == "DIR" {
            assert!(
                ["--out-dir", "--report"].contains(&flag.as_str()),
                "{flag} DIR"
            );
        }
        if value == "STEM" {
            assert!(["--plot", "--psd"].contains(&flag.as_str()), "{flag} STEM");
        }
    }
    // Hz and m/s are never behind one flag: the frequency band and the speeds are two.
    for command in fullcar_cli::cli::Cli::command().get_subcommands() {
        let longs: Vec<&str> = command
            .get_arguments()
            .filter_map(|a| a.get_long())
            .collect();
        if longs.contains(&"freqs") {
            assert!(
                !longs.contains(&"from")
                    || command
                        .get_arguments()
                        .any(|a| a.get_long() == Some("from") && a.is_hide_set())
            );
        }
    }
}
