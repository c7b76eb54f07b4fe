//! Files written completely or not at all: write to a temporary file beside the target, flush
//! and sync it, then rename it over the target (rename is atomic within a file system). A write
//! that fails, or a writer dropped before [`AtomicFile::commit`], removes the temporary file and
//! leaves any existing target untouched.

use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

use thiserror::Error;

/// An export failure, naming the file.
#[derive(Debug, Error)]
#[error("cannot write {path}: {source}")]
pub struct ExportError {
    /// The target file.
    pub path: String,
    /// Why.
    #[source]
    pub source: io::Error,
}

/// A file being written; it appears at its path only on [`AtomicFile::commit`].
#[derive(Debug)]
pub struct AtomicFile {
    target: PathBuf,
    temp: PathBuf,
    writer: Option<BufWriter<File>>,
}

impl AtomicFile {
    /// Creates the temporary file beside `target` (the target's folder must exist).
    pub fn create(target: &Path) -> Result<Self, ExportError> {
        let err = |source| ExportError {
            path: target.display().to_string(),
            source,
        };
        let name = target
            .file_name()
            .ok_or_else(|| err(io::Error::new(io::ErrorKind::InvalidInput, "no file name")))?;
        let dir = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        if !dir.is_dir() {
            return Err(err(io::Error::new(
                io::ErrorKind::NotFound,
                format!("the folder {} does not exist", dir.display()),
            )));
        }
        let temp = dir.join(format!(
            ".{}.tmp-{}",
            name.to_string_lossy(),
            std::process::id()
        ));
        let file = File::create(&temp).map_err(err)?;
        Ok(Self {
            target: target.to_path_buf(),
            temp,
            writer: Some(BufWriter::new(file)),
        })
    }

    /// The writer (buffered).
    pub fn writer(&mut self) -> &mut BufWriter<File> {
        // Only `commit` takes the writer, and it consumes self.
        self.writer
            .as_mut()
            .unwrap_or_else(|| unreachable!("AtomicFile writer used after commit"))
    }

    /// Flushes, syncs and renames the file into place.
    pub fn commit(mut self) -> Result<(), ExportError> {
        let err = |source| ExportError {
            path: self.target.display().to_string(),
            source,
        };
        let w = match self.writer.take() {
            Some(w) => w,
            None => return Ok(()),
        };
        let file = w.into_inner().map_err(|e| err(e.into_error()))?;
        file.sync_all().map_err(err)?;
        drop(file);
        std::fs::rename(&self.temp, &self.target).map_err(err)?;
        Ok(())
    }

    /// The target path.
    pub fn target(&self) -> &Path {
        &self.target
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if self.writer.take().is_some() {
            let _ = std::fs::remove_file(&self.temp);
        }
    }
}

/// Writes `bytes` to `path` atomically.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), ExportError> {
    let mut f = AtomicFile::create(path)?;
    f.writer().write_all(bytes).map_err(|source| ExportError {
        path: path.display().to_string(),
        source,
    })?;
    f.commit()
}

/// Writes through `fill` into `path` atomically: the file appears only if `fill` succeeds.
pub fn write_atomic_with<E, F>(path: &Path, fill: F) -> Result<(), anyhow::Error>
where
    F: FnOnce(&mut dyn Write) -> Result<(), E>,
    E: Into<anyhow::Error>,
{
    let mut f = AtomicFile::create(path)?;
    fill(f.writer()).map_err(Into::into)?;
    f.commit()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tmpdir(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("ballpass-export-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).expect("temp dir");
        d
    }

    #[test]
    fn commit_writes_the_whole_file() {
        let d = tmpdir("commit");
        let p = d.join("a.csv");
        write_atomic(&p, b"hello").expect("write");
        assert_eq!(std::fs::read(&p).expect("read"), b"hello");
        assert_eq!(
            std::fs::read_dir(&d).expect("dir").count(),
            1,
            "no temp left"
        );
    }

    /// A failing fill leaves neither a partial target nor a temporary file, and an existing
    /// target keeps its old content.
    #[test]
    fn failure_leaves_nothing_half_written() {
        let d = tmpdir("fail");
        let p = d.join("b.csv");
        std::fs::write(&p, b"old").expect("seed");
        let r = write_atomic_with(&p, |w| {
            w.write_all(b"partial")?;
            Err::<(), _>(anyhow::anyhow!("simulated failure"))
        });
        assert!(r.is_err());
        assert_eq!(std::fs::read(&p).expect("read"), b"old");
        assert_eq!(std::fs::read_dir(&d).expect("dir").count(), 1);
    }

    #[test]
    fn missing_folder_is_a_clear_error() {
        let e = write_atomic(Path::new("/nonexistent-ballpass-dir/x.csv"), b"x").unwrap_err();
        assert!(e.to_string().contains("does not exist"), "{e}");
    }
}
