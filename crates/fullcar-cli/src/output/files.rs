//! A command's output files, checked before any is written and landed together or not at all.
//!
//! Every output of a command is declared first ([`OutputFiles::add`]): its path is resolved (a
//! symbolic link to its target, `-` to standard output, a device or FIFO written in place) and
//! refused if it cannot be written (a directory, a read-only file, a missing directory), if it is
//! one of the command's inputs, or if two outputs are the same file. Files are then written to
//! temporary files beside their targets, and [`OutputFiles::commit`] renames them all into place
//! under a lock on their directories (so two runs into one place do not mix their files),
//! putting back what was there if a rename fails. A failing or interrupted run removes its
//! temporary files (see [`interrupts`]) and leaves every target as it was.

use std::collections::BTreeSet;
use std::fs::{File, OpenOptions};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, Ordering};

/// An output file could not be written.
#[derive(Debug, thiserror::Error)]
#[error("cannot write {}: {source}", path.display())]
pub struct OutputError {
    /// The file asked for.
    pub path: PathBuf,
    /// What the system said.
    pub source: std::io::Error,
}

/// Two of a command's files are one: an output that is an input, or two outputs on one file.
/// Bad input, exit code 2.
#[derive(Debug, thiserror::Error)]
#[error("{what} {} is the same file as {other}: choose another", path.display())]
pub struct SameFile {
    /// The output refused, as the flag that named it (`--out`).
    pub what: String,
    /// Its path.
    pub path: PathBuf,
    /// What it collides with (`the input --config car.toml`).
    pub other: String,
}

/// Temporary files and directories of runs in progress, removed if the process is interrupted.
static PENDING: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn pending() -> std::sync::MutexGuard<'static, Vec<PathBuf>> {
    PENDING
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner())
}

fn remove_path(path: &Path) {
    if path.is_dir() {
        let _ = std::fs::remove_dir_all(path);
    } else {
        let _ = std::fs::remove_file(path);
    }
}

/// On SIGINT, SIGTERM or SIGHUP: remove every temporary file of the run and exit with
/// 128 + the signal. Renames into place hold the same lock, so an interrupt never lands half a
/// set of outputs.
pub mod interrupts {
    /// Starts the thread that waits for the signals; call once, first thing.
    pub fn install() {
        use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
        let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP]) else {
            return;
        };
        std::thread::spawn(move || {
            if let Some(signal) = signals.forever().next() {
                let paths = super::pending();
                for path in paths.iter() {
                    super::remove_path(path);
                }
                eprintln!("fullcar: interrupted: nothing was written");
                std::process::exit(128 + signal);
            }
        });
    }
}

/// A name for a temporary file or directory beside a target: hidden, unique to this process.
fn temporary_name(directory: &Path, suffix: &str) -> PathBuf {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    directory.join(format!(".fullcar-{}-{n}{suffix}", std::process::id()))
}

/// Where an output goes.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Target {
    /// `-`: standard output.
    Stdout,
    /// A device or FIFO, written in place (`/dev/null` discards).
    InPlace(PathBuf),
    /// A regular file (or none yet), replaced by a temporary file renamed onto it.
    File(PathBuf),
}

/// The identity of an existing file: device and inode.
#[cfg(unix)]
fn identity(path: &Path) -> Option<(u64, u64)> {
    use std::os::unix::fs::MetadataExt;
    std::fs::metadata(path).ok().map(|m| (m.dev(), m.ino()))
}

#[cfg(not(unix))]
fn identity(path: &Path) -> Option<(u64, u64)> {
    let _ = path;
    None
}

/// `path` with every symbolic link followed to what it names (which need not exist yet).
fn follow_links(path: &Path) -> std::io::Result<PathBuf> {
    let mut path = path.to_path_buf();
    for _ in 0..40 {
        match std::fs::symlink_metadata(&path) {
            Ok(meta) if meta.file_type().is_symlink() => {
                let link = std::fs::read_link(&path)?;
                path = match path.parent() {
                    Some(parent) if link.is_relative() => parent.join(link),
                    _ => link,
                };
            }
            _ => return Ok(path),
        }
    }
    Err(std::io::Error::other("too many levels of symbolic links"))
}

/// The directory a file is written in (`.` for a bare name).
fn directory_of(path: &Path) -> &Path {
    match path.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent,
        _ => Path::new("."),
    }
}

/// One declared output.
struct Entry {
    /// As the user named it.
    shown: PathBuf,
    target: Target,
    /// Its temporary file once written, for a [`Target::File`].
    temporary: Option<PathBuf>,
    /// Create the target's directory at commit (a results directory that does not exist yet);
    /// the temporary file is then in a staging directory beside it.
    staging: Option<PathBuf>,
}

/// The output files of one command.
#[derive(Default)]
pub struct OutputFiles {
    entries: Vec<Entry>,
    /// The command's input files: their identities and how to name them.
    inputs: Vec<((u64, u64), String)>,
    /// Labels of the outputs, for messages, in the order of `entries`.
    labels: Vec<String>,
    /// Staging directories made for results directories that did not exist: `(created, staging)`.
    stagings: Vec<(PathBuf, PathBuf)>,
}

/// An output declared to [`OutputFiles`], to write to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Slot(usize);

impl OutputFiles {
    /// No outputs yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// Records an input file (`--config`, `--road-file`, `--road-csv`): no output may be it.
    pub fn input(&mut self, label: &str, path: &Path) {
        if let Some(id) = identity(path) {
            self.inputs
                .push((id, format!("the input {label} {}", path.display())));
        }
    }

    /// Declares the output `path`, named by `label` in messages (`--out`), and checks it.
    pub fn add(&mut self, label: &str, path: &Path) -> anyhow::Result<Slot> {
        self.declare(label, path, false)
    }

    /// Declares the output of an optional flag: none when the flag was not given.
    pub fn add_optional(
        &mut self,
        label: &str,
        path: Option<&PathBuf>,
    ) -> anyhow::Result<Option<Slot>> {
        path.map(|p| self.add(label, p)).transpose()
    }

    /// Declares the two files of a figure drawn to `STEM.png` and `STEM.svg` (`--plot STEM`),
    /// with their paths. The extensions are added to the stem (`front_0.5` → `front_0.5.png`);
    /// a stem given with `.png` or `.svg` has it taken off first.
    pub fn add_plots(
        &mut self,
        label: &str,
        stem: Option<&PathBuf>,
    ) -> anyhow::Result<Vec<(Slot, PathBuf)>> {
        let Some(stem) = stem else {
            return Ok(Vec::new());
        };
        let stem = match stem.extension().and_then(|e| e.to_str()) {
            Some("png" | "svg") => stem.with_extension(""),
            _ => stem.clone(),
        };
        ["png", "svg"]
            .iter()
            .map(|extension| {
                let mut name = stem.clone().into_os_string();
                name.push(format!(".{extension}"));
                let path = PathBuf::from(name);
                self.add(label, &path).map(|slot| (slot, path))
            })
            .collect()
    }

    /// Declares a file of a results directory that may not exist yet: it is created at commit.
    pub fn add_in_directory(&mut self, label: &str, path: &Path) -> anyhow::Result<Slot> {
        self.declare(label, path, true)
    }

    fn declare(&mut self, label: &str, path: &Path, create: bool) -> anyhow::Result<Slot> {
        let error = |source| OutputError {
            path: path.to_path_buf(),
            source,
        };
        let target = if path.as_os_str() == "-" {
            Target::Stdout
        } else {
            let real = follow_links(path).map_err(error)?;
            match std::fs::metadata(&real) {
                Ok(meta) if meta.is_dir() => {
                    return Err(error(std::io::Error::other("it is a directory")).into());
                }
                Ok(meta) if !meta.is_file() => Target::InPlace(real),
                Ok(meta) => {
                    if meta.permissions().readonly() {
                        return Err(error(std::io::Error::other(
                            "it is read-only (fullcar does not replace a file you protected)",
                        ))
                        .into());
                    }
                    Target::File(real)
                }
                Err(_) => Target::File(real),
            }
        };
        let mut staging = None;
        if let Target::File(real) = &target {
            let directory = directory_of(real);
            if !directory.is_dir() {
                let parent = directory_of(directory);
                if !(create && parent.is_dir()) {
                    let missing = format!("its directory {} does not exist", directory.display());
                    return Err(error(std::io::Error::other(missing)).into());
                }
                staging = Some(directory.to_path_buf());
            }
        }
        // The same file twice: by identity when it exists, by its resolved path when not.
        let id = match &target {
            Target::Stdout => None,
            Target::InPlace(real) | Target::File(real) => identity(real),
        };
        if let Some(id) = id
            && let Some((_, input)) = self.inputs.iter().find(|(i, _)| *i == id)
        {
            return Err(SameFile {
                what: label.into(),
                path: path.to_path_buf(),
                other: input.clone(),
            }
            .into());
        }
        let canonical = |t: &Target| match t {
            Target::Stdout => Some(PathBuf::from("-")),
            Target::InPlace(real) | Target::File(real) => {
                let name = real.file_name()?;
                let directory = std::fs::canonicalize(directory_of(real))
                    .unwrap_or_else(|_| directory_of(real).to_path_buf());
                Some(directory.join(name))
            }
        };
        let mine = canonical(&target);
        for (other, other_label) in self.entries.iter().zip(&self.labels) {
            let same_id = id.is_some() && id == other_identity(&other.target);
            if same_id || (mine.is_some() && mine == canonical(&other.target)) {
                // A device such as /dev/null may take several outputs.
                if matches!(target, Target::InPlace(_)) {
                    continue;
                }
                return Err(SameFile {
                    what: label.into(),
                    path: path.to_path_buf(),
                    other: format!("{other_label} {}", other.shown.display()),
                }
                .into());
            }
        }
        self.entries.push(Entry {
            shown: path.to_path_buf(),
            target,
            temporary: None,
            staging,
        });
        self.labels.push(label.to_string());
        Ok(Slot(self.entries.len() - 1))
    }

    /// Whether any output is standard output (so that a report goes to standard error).
    pub fn uses_stdout(&self) -> bool {
        self.entries.iter().any(|e| e.target == Target::Stdout)
    }

    /// The path an output was asked as.
    pub fn shown(&self, slot: Slot) -> &Path {
        &self.entries[slot.0].shown
    }

    /// Writes an output through a stream.
    pub fn write<F>(&mut self, slot: Slot, write: F) -> Result<(), OutputError>
    where
        F: FnOnce(&mut dyn Write) -> std::io::Result<()>,
    {
        let entry = &self.entries[slot.0];
        let error = |source| OutputError {
            path: entry.shown.clone(),
            source,
        };
        match &entry.target {
            Target::Stdout | Target::InPlace(_) => {
                let mut write = Some(write);
                write_in_place(&entry.target, &mut |out| match write.take() {
                    Some(write) => write(out),
                    None => Ok(()),
                })
                .map_err(error)
            }
            Target::File(_) => self.write_path(slot, "", |path| {
                let mut out = BufWriter::new(File::create(path)?);
                write(&mut out)?;
                out.flush()
            }),
        }
    }

    /// Writes an output through a path, for writers that open their own file (the bitmap
    /// encoder, which also wants the file's extension as `suffix`). Standard output and devices
    /// get the bytes of a temporary file written so.
    pub fn write_path<F>(&mut self, slot: Slot, suffix: &str, write: F) -> Result<(), OutputError>
    where
        F: FnOnce(&Path) -> std::io::Result<()>,
    {
        let shown = self.entries[slot.0].shown.clone();
        let error = |source| OutputError {
            path: shown.clone(),
            source,
        };
        let (is_file, created) = match &self.entries[slot.0].target {
            Target::File(_) => (true, self.entries[slot.0].staging.clone()),
            _ => (false, None),
        };
        let directory = match (&self.entries[slot.0].target, created) {
            (Target::File(_), Some(created)) => self.staging_directory(&created).map_err(error)?,
            (Target::File(real), None) => directory_of(real).to_path_buf(),
            _ => std::env::temp_dir(),
        };
        let temporary = temporary_name(&directory, suffix);
        pending().push(temporary.clone());
        if let Err(e) = write(&temporary).and_then(|()| make_readable(&temporary)) {
            forget(&temporary);
            return Err(error(e));
        }
        if is_file {
            if let Some(old) = self.entries[slot.0].temporary.replace(temporary) {
                forget(&old);
            }
            return Ok(());
        }
        // Standard output and devices get the bytes of the temporary file, which then goes.
        let copied = File::open(&temporary).and_then(|mut from| {
            write_in_place(&self.entries[slot.0].target, &mut |out| {
                std::io::copy(&mut from, out).map(|_| ())
            })
        });
        forget(&temporary);
        copied.map_err(error)
    }

    /// The staging directory for files of a results directory that does not exist yet: one
    /// per such directory, beside it.
    fn staging_directory(&mut self, created: &Path) -> std::io::Result<PathBuf> {
        if let Some((_, staging)) = self.stagings.iter().find(|(c, _)| c == created) {
            return Ok(staging.clone());
        }
        let staging = temporary_name(directory_of(created), ".partial");
        pending().push(staging.clone());
        if let Err(e) = std::fs::create_dir(&staging) {
            pending().retain(|p| *p != staging);
            return Err(e);
        }
        self.stagings.push((created.to_path_buf(), staging.clone()));
        Ok(staging)
    }

    /// Moves every written file into place, together: under a lock on each target directory,
    /// the old files kept aside until all renames have succeeded, and put back if one fails.
    pub fn commit(mut self) -> Result<(), OutputError> {
        let error = |path: &Path, source| OutputError {
            path: path.to_path_buf(),
            source,
        };
        for (created, _) in &self.stagings {
            std::fs::create_dir_all(created).map_err(|e| error(created, e))?;
        }
        let directories: BTreeSet<PathBuf> = self
            .entries
            .iter()
            .filter(|e| e.temporary.is_some())
            .filter_map(|e| match &e.target {
                Target::File(real) => Some(directory_of(real).to_path_buf()),
                _ => None,
            })
            .collect();
        // Locks in a fixed order, held to the end of the commit (a dropped file releases its
        // lock); another fullcar committing into the same directory waits.
        let mut locks = Vec::new();
        for directory in &directories {
            if let Ok(handle) = File::open(directory) {
                let _ = handle.lock();
                locks.push(handle);
            }
        }
        // The interrupt handler waits for this lock: it cannot run in the middle of the renames.
        let mut paths = pending();
        // Each target renamed so far: whether a file was there, and where it is kept.
        let mut done: Vec<(PathBuf, bool, Option<PathBuf>)> = Vec::new();
        let mut failure = None;
        for entry in &mut self.entries {
            let (Target::File(real), Some(temporary)) = (&entry.target, &entry.temporary) else {
                continue;
            };
            let existed = real.is_file();
            let backup = existed
                .then(|| temporary_name(directory_of(real), ".old"))
                .filter(|backup| std::fs::hard_link(real, backup).is_ok());
            if let Some(backup) = &backup {
                paths.push(backup.clone());
            }
            match std::fs::rename(temporary, real) {
                Ok(()) => {
                    paths.retain(|p| p != temporary);
                    entry.temporary = None;
                    done.push((real.clone(), existed, backup));
                }
                Err(e) => {
                    if let Some(backup) = &backup {
                        let _ = std::fs::remove_file(backup);
                        paths.retain(|p| p != backup);
                    }
                    failure = Some(error(&entry.shown, e));
                    break;
                }
            }
        }
        // Put back what was there, or take away what was not; drop the kept copies.
        for (real, existed, backup) in done.iter().rev() {
            if let Some(backup) = backup {
                if failure.is_some() {
                    let _ = std::fs::rename(backup, real);
                } else {
                    let _ = std::fs::remove_file(backup);
                }
                paths.retain(|p| p != backup);
            } else if failure.is_some() && !existed {
                let _ = std::fs::remove_file(real);
            }
        }
        drop(paths);
        drop(locks);
        match failure {
            Some(failure) => Err(failure),
            None => Ok(()),
        }
    }
}

impl Drop for OutputFiles {
    /// A run that did not commit leaves no temporary file behind; staging directories go.
    fn drop(&mut self) {
        for entry in &mut self.entries {
            if let Some(temporary) = entry.temporary.take() {
                forget(&temporary);
            }
        }
        for (_, staging) in self.stagings.drain(..) {
            forget(&staging);
        }
    }
}

/// Writes to standard output or into a device or FIFO, in place.
fn write_in_place(
    target: &Target,
    write: &mut dyn FnMut(&mut dyn Write) -> std::io::Result<()>,
) -> std::io::Result<()> {
    match target {
        Target::Stdout => {
            let mut out = std::io::stdout().lock();
            write(&mut out)?;
            out.flush()
        }
        Target::InPlace(real) | Target::File(real) => {
            let mut out = BufWriter::new(OpenOptions::new().write(true).open(real)?);
            write(&mut out)?;
            out.flush()
        }
    }
}

fn other_identity(target: &Target) -> Option<(u64, u64)> {
    match target {
        Target::Stdout => None,
        Target::InPlace(real) | Target::File(real) => identity(real),
    }
}

/// Removes a temporary file and its entry among the pending ones.
fn forget(path: &Path) {
    remove_path(path);
    pending().retain(|p| p != path);
}

/// A result file should be readable like any other (a new file is made with the process's
/// umask, but a writer may have made it private).
fn make_readable(path: &Path) -> std::io::Result<()> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        if path.is_file() {
            std::fs::set_permissions(path, std::fs::Permissions::from_mode(0o644))?;
        }
    }
    let _ = path;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn outputs_land_together_and_a_failure_keeps_the_old_files() {
        let dir = tempfile::tempdir().unwrap();
        let a = dir.path().join("a.csv");
        let b = dir.path().join("b.json");
        std::fs::write(&a, "old a").unwrap();
        let mut outputs = OutputFiles::new();
        let sa = outputs.add("--out", &a).unwrap();
        let sb = outputs.add("--metrics", &b).unwrap();
        outputs.write(sa, |w| w.write_all(b"new a")).unwrap();
        assert_eq!(
            std::fs::read_to_string(&a).unwrap(),
            "old a",
            "nothing lands early"
        );
        let failed = outputs.write(sb, |w| {
            w.write_all(b"half")?;
            Err(std::io::Error::other("disk full"))
        });
        assert!(failed.is_err());
        drop(outputs);
        assert_eq!(std::fs::read_to_string(&a).unwrap(), "old a");
        assert!(!b.exists());
        assert_eq!(
            std::fs::read_dir(dir.path()).unwrap().count(),
            1,
            "no temporaries"
        );

        let mut outputs = OutputFiles::new();
        let sa = outputs.add("--out", &a).unwrap();
        let sb = outputs.add("--metrics", &b).unwrap();
        outputs.write(sa, |w| w.write_all(b"new a")).unwrap();
        outputs.write(sb, |w| w.write_all(b"new b")).unwrap();
        outputs.commit().unwrap();
        assert_eq!(std::fs::read_to_string(&a).unwrap(), "new a");
        assert_eq!(std::fs::read_to_string(&b).unwrap(), "new b");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 2);
    }

    #[test]
    fn a_rename_that_fails_puts_the_earlier_ones_back() {
        let dir = tempfile::tempdir().unwrap();
        let a = dir.path().join("a.csv");
        let b = dir.path().join("b.csv");
        std::fs::write(&a, "old a").unwrap();
        let mut outputs = OutputFiles::new();
        let sa = outputs.add("--out", &a).unwrap();
        let sb = outputs.add("--metrics", &b).unwrap();
        outputs.write(sa, |w| w.write_all(b"new a")).unwrap();
        outputs.write(sb, |w| w.write_all(b"new b")).unwrap();
        // Between the checks and the commit, b becomes a directory that is not empty.
        std::fs::create_dir(&b).unwrap();
        std::fs::write(b.join("x"), "x").unwrap();
        assert!(outputs.commit().is_err());
        assert_eq!(std::fs::read_to_string(&a).unwrap(), "old a");
        let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(
            names.len(),
            2,
            "a and the directory b, no temporaries: {names:?}"
        );
    }

    #[test]
    fn the_same_file_twice_and_an_input_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        let a = dir.path().join("a.toml");
        std::fs::write(&a, "m_c = 500").unwrap();
        let mut outputs = OutputFiles::new();
        outputs.input("--config", &a);
        let error = outputs.add("--out", &a).err().unwrap();
        assert!(error.to_string().contains("the input --config"), "{error}");
        let b = dir.path().join("b.csv");
        outputs.add("--out", &b).unwrap();
        let again = dir.path().join(".").join("b.csv");
        assert!(outputs.add("--metrics", &again).is_err());
        assert!(outputs.add("--metrics", Path::new("/dev/null")).is_ok());
        assert!(
            outputs.add("--plot", Path::new("/dev/null")).is_ok(),
            "a device takes several"
        );
    }
}
