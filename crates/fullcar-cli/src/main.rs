//! The `fullcar` command. Thin by design: parse, run, report the error and pick the exit code
//! (0 ok, 1 failure at run time, 2 bad usage or bad input, 3 an optimisation no design of
//! which meets its constraints; a closed pipe counts as success).

use std::process::ExitCode;

use clap::Parser;
use clap::error::ErrorKind;

fn main() -> ExitCode {
    fullcar_cli::output::interrupts::install();
    let arguments = match fullcar_cli::cli::Cli::try_parse() {
        Ok(arguments) => arguments,
        Err(error) => return clap_exit(error),
    };
    match fullcar_cli::cli::run(arguments) {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            if is_broken_pipe(&error) {
                return ExitCode::SUCCESS;
            }
            // Each error of ours already names its cause in its message, so the chain is not
            // repeated. The library's errors are bad input (2) unless a file could not be read
            // (1); the command line's own are failures to write (1).
            match error.downcast_ref::<fullcar::Error>() {
                Some(error) => {
                    eprintln!(
                        "fullcar: error: {}",
                        one_line(&fullcar_cli::cli::words::describe(error))
                    );
                    match error.kind() {
                        fullcar::ErrorKind::BadInput => ExitCode::from(2),
                        fullcar::ErrorKind::Io => ExitCode::FAILURE,
                    }
                }
                None => {
                    eprintln!("fullcar: error: {}", one_line(&error.to_string()));
                    if error
                        .downcast_ref::<fullcar_cli::cli::Infeasible>()
                        .is_some()
                    {
                        return ExitCode::from(3);
                    }
                    if error.downcast_ref::<fullcar_cli::cli::Usage>().is_some()
                        || error
                            .downcast_ref::<fullcar_cli::output::SameFile>()
                            .is_some()
                    {
                        ExitCode::from(2)
                    } else {
                        ExitCode::FAILURE
                    }
                }
            }
        }
    }
}

/// A message as one line of plain text: control characters a user's text brought in (a newline
/// in a file name, a terminal escape) shown escaped, never acted on.
fn one_line(message: &str) -> String {
    message
        .chars()
        .map(|c| {
            if c.is_control() {
                c.escape_default().to_string()
            } else {
                c.to_string()
            }
        })
        .collect()
}

/// Help and version go to standard output as clap renders them; a usage error becomes one
/// line (clap's first line, plus its tip when it has one) and exit code 2.
fn clap_exit(error: clap::Error) -> ExitCode {
    match error.kind() {
        ErrorKind::DisplayHelp | ErrorKind::DisplayVersion => {
            use std::io::IsTerminal;
            use std::io::Write;
            let mut out = std::io::stdout().lock();
            let rendered = error.render();
            let text = if out.is_terminal() {
                rendered.ansi().to_string()
            } else {
                rendered.to_string()
            };
            match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
                Ok(()) => ExitCode::SUCCESS,
                Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
                Err(e) => {
                    eprintln!("fullcar: error: cannot write the help to standard output: {e}");
                    ExitCode::FAILURE
                }
            }
        }
        ErrorKind::InvalidUtf8 => {
            // clap does not say which: name the first argument that is not UTF-8 text.
            let bad = std::env::args_os()
                .enumerate()
                .skip(1)
                .find(|(_, a)| a.to_str().is_none())
                .map(|(i, a)| format!("argument {i} `{}`", a.to_string_lossy()));
            eprintln!(
                "fullcar: error: {} is not UTF-8 text: names, numbers and settings must be (file paths need not)",
                bad.unwrap_or_else(|| "an argument".into())
            );
            ExitCode::from(2)
        }
        _ => {
            // clap's message is its first line plus, for missing arguments, the indented lines
            // that name them; the usage block and tips follow. Keep all but the usage, on one line.
            let rendered = error.render().to_string();
            let mut message = Vec::new();
            let mut tip = None;
            for line in rendered.lines().map(str::trim).filter(|l| !l.is_empty()) {
                if line.starts_with("Usage:") || line.starts_with("For more information") {
                    break;
                }
                if line.starts_with("tip:") {
                    tip = Some(line.to_string());
                } else {
                    message.push(line.strip_prefix("error: ").unwrap_or(line).to_string());
                }
            }
            let message = message.join(" ");
            match tip {
                Some(tip) => eprintln!("fullcar: error: {message} ({tip}; see --help)"),
                None => eprintln!("fullcar: error: {message} (see --help)"),
            }
            ExitCode::from(2)
        }
    }
}

fn is_broken_pipe(error: &anyhow::Error) -> bool {
    error.chain().any(cause_is_broken_pipe)
}

/// A closed pipe, also when a writer wrapped it (the CSV writer's error inside an I/O error).
fn cause_is_broken_pipe(cause: &(dyn std::error::Error + 'static)) -> bool {
    if let Some(e) = cause.downcast_ref::<std::io::Error>() {
        return e.kind() == std::io::ErrorKind::BrokenPipe
            || e.get_ref().is_some_and(|inner| cause_is_broken_pipe(inner));
    }
    if let Some(csv::ErrorKind::Io(e)) = cause.downcast_ref::<csv::Error>().map(csv::Error::kind) {
        return e.kind() == std::io::ErrorKind::BrokenPipe;
    }
    cause.source().is_some_and(cause_is_broken_pipe)
}
