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
        .suffix(".partial")
        .tempfile_in(directory)
        .map_err(|e| error(std::io::Error::from(e.kind())))?;
    {
        let mut writer = BufWriter::new(temporary.as_file());
        write(&mut writer).map_err(error)?;
        writer.flush().map_err(error)?;
    }
    temporary.persist(path).map_err(|e| error(e.error))?;
    Ok(())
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
}
