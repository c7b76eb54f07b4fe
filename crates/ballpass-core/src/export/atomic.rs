//! Files (and folders) written completely or not at all: written under a temporary name beside
//! the target, flushed and synced, then renamed over it (a rename is atomic within a file
//! system). A write that fails at any point — an error from the writer, a full disk at the final
//! flush, a failed rename, a writer dropped before commit — removes the temporary file and
//! leaves any existing target untouched; so does SIGINT or SIGTERM ([`super::interrupt`]).
//!
//! Fault injection for tests: `BALLPASS_FAULT_INJECT=disk-full-after:N` makes every atomic
//! write fail with "No space left on device" once N bytes have gone to it (the fault is counted
//! per process, across files), and `BALLPASS_FAULT_INJECT=rename` makes the final rename fail.

use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use thiserror::Error;

use super::interrupt;

/// An export failure, naming the file.
#[derive(Debug, Error)]
#[error("cannot write {path}: {cause}")]
pub struct ExportError {
    /// The target file or folder.
    pub path: String,
    /// Why (not a `source`: the message already holds it, and a chain would print it twice).
    pub cause: io::Error,
}

impl ExportError {
    fn new(path: &Path, cause: io::Error) -> Self {
        Self {
            path: path.display().to_string(),
            cause,
        }
    }
}

/// The injected fault, if any (see the module's documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Fault {
    DiskFullAfter(u64),
    Rename,
}

fn fault() -> Option<Fault> {
    let v = std::env::var("BALLPASS_FAULT_INJECT").ok()?;
    if v == "rename" {
        return Some(Fault::Rename);
    }
    v.strip_prefix("disk-full-after:")
        .and_then(|n| n.parse().ok())
        .map(Fault::DiskFullAfter)
}

/// Bytes written to atomic files so far in this process (for the disk-full fault).
static WRITTEN: AtomicU64 = AtomicU64::new(0);

/// The temporary file's writer: counts bytes for the disk-full fault.
#[derive(Debug)]
pub struct TempWriter {
    file: File,
    limit: Option<u64>,
}

impl Write for TempWriter {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        if let Some(limit) = self.limit {
            let before = WRITTEN.fetch_add(buf.len() as u64, Ordering::Relaxed);
            if before + buf.len() as u64 > limit {
                return Err(io::Error::new(
                    io::ErrorKind::StorageFull,
                    "No space left on device (injected fault)",
                ));
            }
        }
        self.file.write(buf)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.file.flush()
    }
}

/// The temporary sibling of `target`: `.NAME.tmp-PID` in the same folder.
fn temp_sibling(target: &Path) -> io::Result<PathBuf> {
    let name = target
        .file_name()
        .ok_or_else(|| io::Error::new(io::ErrorKind::InvalidInput, "the path names no file"))?;
    let dir = match target.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    if !dir.is_dir() {
        return Err(io::Error::new(
            io::ErrorKind::NotFound,
            format!("the folder {} does not exist", dir.display()),
        ));
    }
    Ok(dir.join(format!(
        ".{}.tmp-{}",
        name.to_string_lossy(),
        std::process::id()
    )))
}

/// The temporary sibling of `target` for a file another program writes (ffmpeg), registered so
/// that SIGINT or SIGTERM removes it; [`release_temp`] unregisters it once renamed or removed.
pub fn temp_path_for(target: &Path) -> PathBuf {
    let p = temp_sibling(target).unwrap_or_else(|_| target.with_extension("tmp"));
    interrupt::register(&p);
    p
}

/// Forgets a temporary of [`temp_path_for`] (renamed into place or removed).
pub fn release_temp(temp: &Path) {
    interrupt::unregister(temp);
}

/// A file being written; it appears at its path only on [`AtomicFile::commit`].
#[derive(Debug)]
pub struct AtomicFile {
    target: PathBuf,
    temp: PathBuf,
    writer: Option<BufWriter<TempWriter>>,
    done: bool,
}

impl AtomicFile {
    /// Creates the temporary file beside `target` (the target's folder must exist, and the
    /// target must not be a folder).
    pub fn create(target: &Path) -> Result<Self, ExportError> {
        let err = |e| ExportError::new(target, e);
        if target.is_dir() {
            return Err(err(io::Error::new(
                io::ErrorKind::IsADirectory,
                "it is a folder; give a file name",
            )));
        }
        let temp = temp_sibling(target).map_err(err)?;
        // Registered before it exists, so that a signal never finds an unregistered temp file.
        interrupt::register(&temp);
        let file = match File::create(&temp) {
            Ok(f) => f,
            Err(e) => {
                interrupt::unregister(&temp);
                return Err(err(e));
            }
        };
        let limit = match fault() {
            Some(Fault::DiskFullAfter(n)) => Some(n),
            _ => None,
        };
        Ok(Self {
            target: target.to_path_buf(),
            temp,
            writer: Some(BufWriter::new(TempWriter { file, limit })),
            done: false,
        })
    }

    /// The writer (buffered).
    pub fn writer(&mut self) -> &mut BufWriter<TempWriter> {
        // Only `commit` takes the writer, and it consumes self.
        self.writer
            .as_mut()
            .unwrap_or_else(|| unreachable!("AtomicFile writer used after commit"))
    }

    /// Flushes, syncs and renames the file into place. On any failure the temporary file is
    /// removed (by `Drop`) and the target is untouched.
    pub fn commit(mut self) -> Result<(), ExportError> {
        let err = |e| ExportError::new(&self.target, e);
        let Some(w) = self.writer.take() else {
            return Ok(());
        };
        let w = w.into_inner().map_err(|e| err(e.into_error()))?;
        w.file.sync_all().map_err(err)?;
        drop(w);
        if fault() == Some(Fault::Rename) {
            return Err(err(io::Error::other("rename failed (injected fault)")));
        }
        std::fs::rename(&self.temp, &self.target).map_err(err)?;
        self.done = true;
        interrupt::unregister(&self.temp);
        Ok(())
    }

    /// The target path.
    pub fn target(&self) -> &Path {
        &self.target
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if !self.done {
            self.writer = None;
            let _ = std::fs::remove_file(&self.temp);
            interrupt::unregister(&self.temp);
        }
    }
}

/// A folder being filled (a frame sequence); it appears at its path, whole, only on
/// [`AtomicDir::commit`]. The target must not exist, or be an empty folder.
#[derive(Debug)]
pub struct AtomicDir {
    target: PathBuf,
    temp: PathBuf,
    done: bool,
}

impl AtomicDir {
    /// Creates the temporary folder beside `target`.
    pub fn create(target: &Path) -> Result<Self, ExportError> {
        let err = |e| ExportError::new(target, e);
        check_output_dir(target).map_err(err)?;
        let temp = temp_sibling(target).map_err(err)?;
        interrupt::register(&temp);
        let _ = std::fs::remove_dir_all(&temp);
        if let Err(e) = std::fs::create_dir(&temp) {
            interrupt::unregister(&temp);
            return Err(err(e));
        }
        Ok(Self {
            target: target.to_path_buf(),
            temp,
            done: false,
        })
    }

    /// Where a file named `name` is written before the commit.
    pub fn path_of(&self, name: &str) -> PathBuf {
        self.temp.join(name)
    }

    /// Moves the folder into place (an empty target folder is replaced).
    pub fn commit(mut self) -> Result<(), ExportError> {
        let err = |e| ExportError::new(&self.target, e);
        if fault() == Some(Fault::Rename) {
            return Err(err(io::Error::other("rename failed (injected fault)")));
        }
        if self.target.is_dir() {
            std::fs::remove_dir(&self.target).map_err(err)?;
        }
        std::fs::rename(&self.temp, &self.target).map_err(err)?;
        self.done = true;
        interrupt::unregister(&self.temp);
        Ok(())
    }
}

impl Drop for AtomicDir {
    fn drop(&mut self) {
        if !self.done {
            let _ = std::fs::remove_dir_all(&self.temp);
            interrupt::unregister(&self.temp);
        }
    }
}

/// Whether a file can be written at `path`, checked before any work: it names a file (not a
/// folder), its folder exists, and a file can be created there. Nothing is left behind.
pub fn check_output_file(path: &Path) -> io::Result<()> {
    if path.is_dir() {
        return Err(io::Error::new(
            io::ErrorKind::IsADirectory,
            "it is a folder; give a file name",
        ));
    }
    if path.as_os_str().is_empty() || path.file_name().is_none() {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            "the path names no file",
        ));
    }
    probe_writable(&temp_sibling(path)?)
}

/// Whether a folder of output can be made at `path`: it does not exist or is an empty folder,
/// and its parent exists and is writable.
pub fn check_output_dir(path: &Path) -> io::Result<()> {
    if path.exists() {
        if !path.is_dir() {
            return Err(io::Error::new(
                io::ErrorKind::AlreadyExists,
                "it exists and is not a folder",
            ));
        }
        if std::fs::read_dir(path)?.next().is_some() {
            return Err(io::Error::new(
                io::ErrorKind::AlreadyExists,
                "the folder exists and is not empty; give a new or an empty folder, so that a \
                 sequence is never mixed with an older one",
            ));
        }
    }
    probe_writable(&temp_sibling(path)?)
}

/// Creates and removes `probe`, to learn that its folder accepts files.
fn probe_writable(probe: &Path) -> io::Result<()> {
    let probe = probe.with_extension("probe");
    File::create(&probe)?;
    std::fs::remove_file(&probe)
}

/// Writes `bytes` to `path` atomically.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), ExportError> {
    let mut f = AtomicFile::create(path)?;
    f.writer()
        .write_all(bytes)
        .map_err(|e| ExportError::new(path, e))?;
    f.commit()
}

/// Writes through `fill` into `path` atomically: the file appears only if `fill` succeeds. An
/// I/O error of `fill` names the file.
pub fn write_atomic_with<E, F>(path: &Path, fill: F) -> Result<(), anyhow::Error>
where
    F: FnOnce(&mut dyn Write) -> Result<(), E>,
    E: Into<anyhow::Error>,
{
    let mut f = AtomicFile::create(path)?;
    if let Err(e) = fill(f.writer()) {
        let e: anyhow::Error = e.into();
        return Err(match e.downcast::<io::Error>() {
            Ok(io) => ExportError::new(path, io).into(),
            Err(other) => other,
        });
    }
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

    /// A target that is a folder is refused before anything is created, and an I/O error from
    /// the filler names the file once (no "os error 21: os error 21").
    #[test]
    fn a_folder_target_is_refused_and_errors_name_the_file_once() {
        let d = tmpdir("folder");
        let e = write_atomic(&d, b"x").expect_err("a folder");
        let msg = e.to_string();
        assert!(msg.contains("is a folder"), "{msg}");
        assert_eq!(std::fs::read_dir(&d).expect("dir").count(), 0);
        let p = d.join("c.csv");
        let e = write_atomic_with(&p, |_| {
            Err::<(), _>(io::Error::new(io::ErrorKind::StorageFull, "No space left"))
        })
        .expect_err("fails");
        let msg = format!("{e:#}");
        assert_eq!(msg.matches("No space left").count(), 1, "{msg}");
        assert!(msg.contains("c.csv"), "{msg}");
    }

    #[test]
    fn missing_folder_is_a_clear_error() {
        let e = write_atomic(Path::new("/nonexistent-ballpass-dir/x.csv"), b"x").unwrap_err();
        assert!(e.to_string().contains("does not exist"), "{e}");
        assert!(check_output_file(Path::new("/nonexistent-ballpass-dir/x.csv")).is_err());
    }

    /// A folder appears whole on commit and not at all when dropped; a non-empty target is
    /// refused.
    #[test]
    fn folders_are_whole_or_absent() {
        let d = tmpdir("dir");
        let target = d.join("seq");
        let a = AtomicDir::create(&target).expect("create");
        std::fs::write(a.path_of("frame_0000.png"), b"1").expect("frame");
        drop(a);
        assert_eq!(
            std::fs::read_dir(&d).expect("dir").count(),
            0,
            "dropped: nothing"
        );
        let a = AtomicDir::create(&target).expect("create");
        std::fs::write(a.path_of("frame_0000.png"), b"1").expect("frame");
        a.commit().expect("commit");
        assert!(target.join("frame_0000.png").exists());
        assert_eq!(std::fs::read_dir(&d).expect("dir").count(), 1);
        assert!(AtomicDir::create(&target).is_err(), "not empty");
    }
}
