//! `fullcar completions` and `fullcar man`: shell completions and manual pages generated from
//! the same clap definitions the commands parse, so that they never drift from them.

use std::io::Write;
use std::path::PathBuf;

use clap::{Args, CommandFactory};

use crate::output::OutputFiles;

pub const COMPLETION_EXAMPLES: &str = "Examples:
  fullcar completions bash > fullcar.bash    # then: source fullcar.bash
  fullcar completions zsh > _fullcar         # into a directory on $fpath
  fullcar completions fish > fullcar.fish    # into ~/.config/fish/completions/";

pub const MAN_EXAMPLES: &str = "Examples:
  fullcar man > fullcar.1                    # then: man ./fullcar.1
  fullcar man --out-dir man                  # fullcar.1 and fullcar-<command>.1 for each command";

#[derive(Debug, Args)]
pub struct CompletionsArgs {
    /// The shell to complete for.
    #[arg(value_enum)]
    shell: clap_complete::Shell,
}

#[derive(Debug, Args)]
pub struct ManArgs {
    /// Write fullcar.1 and a page per command (fullcar-simulate.1, …) into this directory,
    /// instead of fullcar.1 to standard output.
    #[arg(long = "out-dir", value_name = "DIR")]
    out_dir: Option<PathBuf>,
}

pub fn completions(args: &CompletionsArgs) -> anyhow::Result<()> {
    let mut command = super::Cli::command();
    let mut text = Vec::new();
    clap_complete::generate(args.shell, &mut command, "fullcar", &mut text);
    std::io::stdout().lock().write_all(&text)?;
    Ok(())
}

/// One page in roff.
fn page(command: clap::Command) -> std::io::Result<Vec<u8>> {
    let mut roff = Vec::new();
    clap_mangen::Man::new(command).render(&mut roff)?;
    Ok(roff)
}

pub fn man(args: &ManArgs) -> anyhow::Result<()> {
    let mut command = super::Cli::command();
    command.build();
    let Some(dir) = &args.out_dir else {
        std::io::stdout().lock().write_all(&page(command)?)?;
        return Ok(());
    };
    let mut pages = vec![("fullcar.1".to_string(), page(command.clone())?)];
    for sub in command.get_subcommands().filter(|s| s.get_name() != "help") {
        // A command's page is named as man names it: fullcar-simulate(1).
        let name = format!("fullcar-{}", sub.get_name());
        pages.push((format!("{name}.1"), page(sub.clone().display_name(name))?));
    }
    if dir.as_os_str() == "-" || (dir.exists() && !dir.is_dir()) {
        return Err(crate::output::OutputError {
            path: dir.clone(),
            source: std::io::Error::other("it is not a directory, and man --out-dir writes pages"),
        }
        .into());
    }
    let mut outputs = OutputFiles::new();
    let mut slots = Vec::new();
    for (file, _) in &pages {
        slots.push(outputs.add_in_directory("--out-dir", &dir.join(file))?);
    }
    for (slot, (_, roff)) in slots.into_iter().zip(&pages) {
        outputs.write(slot, |out| out.write_all(roff))?;
    }
    outputs.commit()?;
    println!(
        "{} manual pages written to {}",
        pages.len(),
        super::shown(dir)
    );
    Ok(())
}
