//! Writing a file so that a failing run leaves nothing behind and overwrites nothing.

use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// An output file could not be written.
#[derive(Debug, thiserror::Error)]
#[error("cannot write {}: {source}", path.display())]
pub struct OutputError {
    /// The file asked for.
    pub path: PathBuf,
    /// What the system said.
    pub source: std::io::Error,
}

/// Writes `path` through a temporary file in the same directory, renamed into place only when
/// `write` and the flush succeed. On any failure the temporary file is removed and whatever
/// was at `path` before is left untouched.
pub fn write_atomically<F>(path: &Path, write: F) -> Result<(), OutputError>
where
    F: FnOnce(&mut dyn Write) -> std::io::Result<()>,
{
    write_beside(path, ".partial", |temporary| {
        let mut writer = BufWriter::new(std::fs::File::create(temporary)?);
        write(&mut writer)?;
        writer.flush()
    })
}

/// The mechanism under every output file: `write` fills a temporary file beside `path` (named
/// with `suffix`, which some writers need, as the bitmap encoder needs `.png`), which is then
/// made readable and renamed onto `path`. Any failure removes the temporary file.
pub(crate) fn write_beside<F>(path: &Path, suffix: &str, write: F) -> Result<(), OutputError>
where
    F: FnOnce(&Path) -> std::io::Result<()>,
{
    let error = |source| OutputError {
        path: path.to_path_buf(),
        source,
    };
    let directory = match path.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent,
        _ => Path::new("."),
    };
    if path.is_dir() {
        return Err(error(std::io::Error::other("it is a directory")));
    }
    if !directory.is_dir() {
        let missing = format!("its directory {} does not exist", directory.display());
        return Err(error(std::io::Error::other(missing)));
    }
    // tempfile's errors name its temporary path, which means nothing to the user: keep the kind.
    let temporary = tempfile::Builder::new()
        .prefix(".fullcar-")
        .suffix(suffix)
        .tempfile_in(directory)
        .map_err(|e| error(std::io::Error::from(e.kind())))?;
    write(temporary.path()).map_err(error)?;
    // A temporary file is private (0600); a result file should be readable like any other.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let readable = std::fs::Permissions::from_mode(0o644);
        std::fs::set_permissions(temporary.path(), readable).map_err(error)?;
    }
    temporary.persist(path).map_err(|e| error(e.error))?;
    Ok(())
}

/// A directory of results written in full or not at all: files go to a staging directory
/// beside the target and are moved into it by [`StagedDirectory::commit`]. If the run fails
/// before then, the staging directory is removed and the target is untouched.
pub struct StagedDirectory {
    target: PathBuf,
    staging: tempfile::TempDir,
    files: Vec<String>,
}

impl StagedDirectory {
    /// Prepares to write into `target`, which must be a directory or not yet exist, in a
    /// directory that does.
    pub fn new(target: &Path) -> Result<Self, OutputError> {
        let error = |source| OutputError {
            path: target.to_path_buf(),
            source,
        };
        if target.exists() && !target.is_dir() {
            return Err(error(std::io::Error::other(
                "it exists and is not a directory",
            )));
        }
        let parent = match target.parent() {
            Some(parent) if !parent.as_os_str().is_empty() => parent,
            _ => Path::new("."),
        };
        if !parent.is_dir() {
            let missing = format!("its parent directory {} does not exist", parent.display());
            return Err(error(std::io::Error::other(missing)));
        }
        let staging = tempfile::Builder::new()
            .prefix(".fullcar-")
            .suffix(".partial")
            .tempdir_in(parent)
            .map_err(|e| error(std::io::Error::from(e.kind())))?;
        Ok(Self {
            target: target.to_path_buf(),
            staging,
            files: Vec::new(),
        })
    }

    /// The staging path for a file called `name`; the file will be moved on commit.
    pub fn file(&mut self, name: &str) -> PathBuf {
        self.files.push(name.to_string());
        self.staging.path().join(name)
    }

    /// The names of the files staged so far.
    pub fn files(&self) -> &[String] {
        &self.files
    }

    /// Creates the target if needed and moves every staged file into it, replacing files of the
    /// same name and leaving any others there.
    pub fn commit(self) -> Result<(), OutputError> {
        let error = |path: &Path, source| OutputError {
            path: path.to_path_buf(),
            source,
        };
        std::fs::create_dir_all(&self.target).map_err(|e| error(&self.target, e))?;
        for name in &self.files {
            let destination = self.target.join(name);
            std::fs::rename(self.staging.path().join(name), &destination)
                .map_err(|e| error(&destination, e))?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failing_write_leaves_the_old_file_and_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.csv");
        std::fs::write(&path, "old").unwrap();
        let result = write_atomically(&path, |w| {
            w.write_all(b"half")?;
            Err(std::io::Error::other("disk full"))
        });
        assert!(result.is_err());
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "old");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);

        write_atomically(&path, |w| w.write_all(b"new")).unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "new");
    }

    #[test]
    fn a_staged_directory_appears_only_on_commit() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("results");
        let mut staged = StagedDirectory::new(&target).unwrap();
        std::fs::write(staged.file("a.txt"), "a").unwrap();
        assert!(!target.exists());
        staged.commit().unwrap();
        assert_eq!(std::fs::read_to_string(target.join("a.txt")).unwrap(), "a");
        let mut dropped = StagedDirectory::new(&target).unwrap();
        std::fs::write(dropped.file("a.txt"), "b").unwrap();
        drop(dropped);
        assert_eq!(std::fs::read_to_string(target.join("a.txt")).unwrap(), "a");
        assert_eq!(
            std::fs::read_dir(dir.path()).unwrap().count(),
            1,
            "no staging left"
        );
    }
}
