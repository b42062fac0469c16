//! Crash-safe file output, for every file the CLI writes.
//!
//! The new content is written to a temporary file in the target's directory, flushed to disk
//! and renamed over the target. A rename within one directory is atomic, so a crash or an error
//! leaves either the old file or the complete new one, never a truncated mix, and a failed write
//! removes its temporary file.

use std::fs::{self, File, OpenOptions};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use anyhow::{Context, Result};

/// A file being written atomically: the content goes to a temporary file beside the target;
/// [`AtomicFile::commit`] flushes it to disk and renames it over the target, and dropping it
/// uncommitted (an error, a diverged run, a panic) removes it and leaves the target untouched.
pub struct AtomicFile {
    out: BufWriter<File>,
    tmp: RemoveOnDrop,
    path: PathBuf,
    writeback: Option<std::thread::JoinHandle<io::Result<()>>>,
}

impl AtomicFile {
    /// Starts writing `path`.
    pub fn create(path: &Path) -> Result<Self> {
        let (file, tmp) = create_temp(path)?;
        Ok(Self {
            out: BufWriter::with_capacity(1 << 16, file),
            tmp: RemoveOnDrop(tmp),
            path: path.to_path_buf(),
            writeback: None,
        })
    }

    /// Starts flushing what has been written so far to disk, on a thread that waits for the
    /// disk while the caller goes on writing, so that [`AtomicFile::commit`] has little left to
    /// sync. Does nothing while the previous flush is still running. A failed flush is
    /// reported here or by `commit` (the handle is shared, so the final sync would not see it).
    pub fn flush_in_background(&mut self) -> io::Result<()> {
        match self.writeback.take() {
            Some(w) if !w.is_finished() => {
                self.writeback = Some(w);
                return Ok(());
            }
            Some(w) => join_flush(w)?,
            None => {}
        }
        self.out.flush()?;
        let file = self.out.get_ref().try_clone()?;
        self.writeback = Some(std::thread::spawn(move || file.sync_data()));
        Ok(())
    }

    /// Flushes the content to disk and renames it over the target.
    pub fn commit(self) -> Result<()> {
        self.prepare()?.rename()?.finish();
        Ok(())
    }

    /// Flushes the content to disk under the temporary name: complete, not yet in place.
    pub fn prepare(self) -> Result<Prepared> {
        let Self {
            out,
            tmp,
            path,
            writeback,
        } = self;
        // The final sync also covers what a background flush may still be syncing: the two
        // waits for the disk overlap instead of following each other.
        out.into_inner()
            .map_err(io::IntoInnerError::into_error)
            .and_then(|file| file.sync_all())
            .and_then(|()| writeback.map_or(Ok(()), join_flush))
            .with_context(|| format!("cannot flush {} to disk", tmp.0.display()))
            .with_context(|| format!("cannot write {}", path.display()))?;
        Ok(Prepared { tmp, path })
    }
}

/// A complete file on disk under its temporary name; dropping it removes it.
pub struct Prepared {
    tmp: RemoveOnDrop,
    path: PathBuf,
}

impl Prepared {
    /// Renames the file over its target. Freeing the replaced file's blocks takes a
    /// millisecond or two for a few megabytes; for a file that large it happens on a background
    /// thread that holds the last handle to it, so that the caller can go on writing.
    /// [`Renamed::finish`] waits for it.
    pub fn rename(self) -> Result<Renamed> {
        /// Replaced files smaller than this are freed in the rename itself.
        const LARGE: u64 = 1 << 20;
        // Open before the rename: then the rename only drops a name, and closing this handle
        // frees the old content.
        let replaced = File::open(&self.path)
            .ok()
            .filter(|file| file.metadata().is_ok_and(|m| m.len() >= LARGE));
        fs::rename(&self.tmp.0, &self.path).with_context(|| {
            format!(
                "cannot rename {} to {}",
                self.tmp.0.display(),
                self.path.display()
            )
        })?;
        self.tmp.keep();
        Ok(Renamed {
            release: replaced.map(|file| std::thread::spawn(move || drop(file))),
            path: self.path,
        })
    }
}

/// A file renamed into place whose rename is not yet durable.
pub struct Renamed {
    path: PathBuf,
    release: Option<std::thread::JoinHandle<()>>,
}

impl Renamed {
    /// Makes the rename durable and waits until the replaced file is freed.
    pub fn finish(self) {
        sync_dir(&self.path);
        self.finish_synced();
    }

    /// Waits until the replaced file is freed, when the rename is durable already: another file
    /// was committed in the same directory since (its commit syncs the directory).
    pub fn finish_synced(self) {
        if let Some(release) = self.release {
            // Closing a file cannot fail in a way that concerns the new content.
            let _ = release.join();
        }
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.out.write(buf)
    }

    fn write_all(&mut self, buf: &[u8]) -> io::Result<()> {
        self.out.write_all(buf)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.out.flush()
    }
}

/// The result of a background flush.
fn join_flush(w: std::thread::JoinHandle<io::Result<()>>) -> io::Result<()> {
    w.join()
        .unwrap_or_else(|_| Err(io::Error::other("the flush to disk panicked")))
}

/// Writes `path` atomically with the bytes that `write` produces.
///
/// `write` gets a buffered writer on the temporary file; if it fails, the target is untouched.
pub fn write_atomic(path: &Path, write: impl FnOnce(&mut dyn Write) -> Result<()>) -> Result<()> {
    let mut file = AtomicFile::create(path)?;
    write(&mut file).with_context(|| format!("cannot write {}", path.display()))?;
    file.commit()
}

/// Writes `bytes` to `path` atomically.
pub fn write_bytes_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    write_atomic(path, |out| Ok(out.write_all(bytes)?))
}

/// Writes `path` atomically through a library that can only write to a path of its own.
///
/// `write` gets the temporary path, which ends in the target's extension (some libraries pick
/// the format from it), and must create or overwrite the file there.
pub fn write_atomic_via_path(path: &Path, write: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
    // The library opens the file itself; our handle only reserved the name.
    let (reserved, tmp) = create_temp(path)?;
    drop(reserved);
    let tmp = RemoveOnDrop(tmp);
    write(&tmp.0)
        .and_then(|()| {
            OpenOptions::new()
                .write(true)
                .open(&tmp.0)
                .and_then(|file| file.sync_all())
                .with_context(|| format!("cannot flush {} to disk", tmp.0.display()))
        })
        .with_context(|| format!("cannot write {}", path.display()))?;
    Prepared {
        tmp,
        path: path.to_path_buf(),
    }
    .rename()?
    .finish();
    Ok(())
}

/// Opens a new, empty file `.<stem>.tmp-<pid>-<n>[.<ext>]` beside `path`.
fn create_temp(path: &Path) -> Result<(File, PathBuf)> {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let stem = path
        .file_stem()
        .with_context(|| format!("{} does not name a file", path.display()))?
        .to_string_lossy();
    let ext = path
        .extension()
        .map(|e| format!(".{}", e.to_string_lossy()))
        .unwrap_or_default();
    let dir = parent_dir(path);
    loop {
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let tmp = dir.join(format!(".{stem}.tmp-{}-{n}{ext}", std::process::id()));
        match OpenOptions::new().write(true).create_new(true).open(&tmp) {
            Ok(file) => return Ok((file, tmp)),
            // Left behind by a crashed process that had our pid: take the next number.
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => continue,
            Err(e) => {
                return Err(e).with_context(|| format!("cannot create {}", tmp.display()));
            }
        }
    }
}

/// The directory holding `path`, `.` for a bare file name.
fn parent_dir(path: &Path) -> &Path {
    match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => dir,
        _ => Path::new("."),
    }
}

/// Makes the rename itself durable. Best effort: the new content is complete either way, and
/// some platforms and file systems cannot sync a directory.
fn sync_dir(path: &Path) {
    #[cfg(unix)]
    let _ = File::open(parent_dir(path)).and_then(|dir| dir.sync_all());
    #[cfg(not(unix))]
    let _ = path;
}

/// A temporary file, removed when dropped unless kept.
struct RemoveOnDrop(PathBuf);

impl RemoveOnDrop {
    /// Keeps the file (it has been renamed to its final name).
    fn keep(mut self) {
        self.0 = PathBuf::new();
    }
}

impl Drop for RemoveOnDrop {
    fn drop(&mut self) {
        if !self.0.as_os_str().is_empty() {
            let _ = fs::remove_file(&self.0);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entries(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn writes_content_and_leaves_no_temp_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.json");
        write_atomic(&path, |out| Ok(out.write_all(b"{\"a\": 1}")?)).unwrap();
        assert_eq!(fs::read(&path).unwrap(), b"{\"a\": 1}");
        assert_eq!(entries(dir.path()), ["out.json"]);
    }

    #[test]
    fn replaces_an_existing_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.txt");
        write_bytes_atomic(&path, b"old, and longer than the new content").unwrap();
        write_bytes_atomic(&path, b"new").unwrap();
        assert_eq!(fs::read(&path).unwrap(), b"new");
        assert_eq!(entries(dir.path()), ["out.txt"]);
    }

    #[test]
    fn failing_writer_leaves_neither_target_nor_temp_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.txt");
        let err = write_atomic(&path, |out| {
            out.write_all(b"partial")?;
            anyhow::bail!("simulated failure")
        })
        .unwrap_err();
        assert!(format!("{err:#}").contains("out.txt"), "{err:#}");
        assert!(format!("{err:#}").contains("simulated failure"), "{err:#}");
        assert!(entries(dir.path()).is_empty(), "{:?}", entries(dir.path()));
    }

    #[test]
    fn failing_writer_keeps_the_old_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.txt");
        write_bytes_atomic(&path, b"old").unwrap();
        let result = write_atomic(&path, |_| anyhow::bail!("simulated failure"));
        assert!(result.is_err());
        assert_eq!(fs::read(&path).unwrap(), b"old");
        assert_eq!(entries(dir.path()), ["out.txt"]);
    }

    #[test]
    fn a_streamed_file_appears_only_when_committed() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("rows.csv");
        write_bytes_atomic(&path, b"old").unwrap();

        let mut file = AtomicFile::create(&path).unwrap();
        file.write_all(b"a,b\n").unwrap();
        file.flush_in_background().unwrap();
        drop(file);
        assert_eq!(fs::read(&path).unwrap(), b"old");
        assert_eq!(entries(dir.path()), ["rows.csv"]);

        let mut file = AtomicFile::create(&path).unwrap();
        for i in 0..1000 {
            writeln!(file, "{i},{}", i * i).unwrap();
            if i % 100 == 0 {
                file.flush_in_background().unwrap();
            }
        }
        assert_eq!(fs::read(&path).unwrap(), b"old");
        file.commit().unwrap();
        let text = fs::read_to_string(&path).unwrap();
        assert_eq!(text.lines().count(), 1000);
        assert_eq!(text.lines().last(), Some("999,998001"));
        assert_eq!(entries(dir.path()), ["rows.csv"]);
    }

    #[test]
    fn a_renamed_file_is_in_place_before_its_rename_is_finished() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("rows.csv");
        write_bytes_atomic(&path, &vec![b'x'; 1 << 20]).unwrap();
        let mut file = AtomicFile::create(&path).unwrap();
        file.write_all(b"new").unwrap();
        let renamed = file.prepare().unwrap().rename().unwrap();
        assert_eq!(fs::read(&path).unwrap(), b"new");
        assert_eq!(entries(dir.path()), ["rows.csv"]);
        renamed.finish();
        assert_eq!(fs::read(&path).unwrap(), b"new");
    }

    #[test]
    fn a_prepared_file_dropped_unrenamed_leaves_the_target() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.txt");
        write_bytes_atomic(&path, b"old").unwrap();
        let mut file = AtomicFile::create(&path).unwrap();
        file.write_all(b"new").unwrap();
        drop(file.prepare().unwrap());
        assert_eq!(fs::read(&path).unwrap(), b"old");
        assert_eq!(entries(dir.path()), ["out.txt"]);
    }

    #[test]
    fn via_path_keeps_the_extension_and_cleans_up() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("plot.png");
        write_atomic_via_path(&path, |tmp| {
            assert_eq!(tmp.extension().unwrap(), "png");
            assert_eq!(tmp.parent(), path.parent());
            Ok(fs::write(tmp, b"image")?)
        })
        .unwrap();
        assert_eq!(fs::read(&path).unwrap(), b"image");
        assert_eq!(entries(dir.path()), ["plot.png"]);

        let result = write_atomic_via_path(&dir.path().join("other.png"), |tmp| {
            fs::write(tmp, b"half")?;
            anyhow::bail!("simulated failure")
        });
        assert!(result.is_err());
        assert_eq!(entries(dir.path()), ["plot.png"]);
    }

    #[test]
    fn missing_directory_is_reported_with_the_path() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("no-such-dir").join("out.txt");
        let err = write_bytes_atomic(&path, b"x").unwrap_err();
        assert!(format!("{err:#}").contains("no-such-dir"), "{err:#}");
    }
}
