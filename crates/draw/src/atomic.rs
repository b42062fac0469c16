//! Crash-safe file output, for every file mobman writes: the figures, pages and GIFs of this
//! crate, and a front end's own files (the CLI's CSV and JSON), so that one registry of
//! temporary files serves the signal handler.
//!
//! The new content goes to a [`tempfile::NamedTempFile`] in the target's directory, is synced to
//! disk and renamed over the target, and then the directory is synced. A rename within one
//! directory is atomic, so a crash or an error leaves either the old file or the complete new
//! one, never a truncated mix; a temporary file dropped uncommitted removes itself; and a
//! committed file survives a crash. The one trick kept (it measurably pays): a replaced large
//! file is freed on a thread.
//!
//! A signal (Ctrl-C, `kill`) ends the process without running destructors, so every temporary
//! file is registered while it exists, and [`remove_temp_files_on_signal`] installs a handler
//! that removes them before the process exits. SIGKILL (or a crash) runs no handler: each
//! writer holds an exclusive `flock` on its temporary file, which the kernel releases with the
//! process, so that [`remove_stale_temp_files`] can tell the files of a dead writer from those
//! of a live one.

use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard, PoisonError};

use anyhow::{Context, Result};
use tempfile::NamedTempFile;

/// The temporary files that exist now, for the signal handler.
static PENDING: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn pending() -> MutexGuard<'static, Vec<PathBuf>> {
    PENDING.lock().unwrap_or_else(PoisonError::into_inner)
}

/// Installs a handler of SIGINT, SIGTERM and SIGHUP that removes the temporary files being
/// written and exits with 128 + the signal's number (130, 143, 129), as a shell reports a
/// process killed by it. The files already committed stay.
pub fn remove_temp_files_on_signal() -> Result<()> {
    #[cfg(unix)]
    {
        use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
        let mut signals = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP])
            .context("cannot install a signal handler")?;
        std::thread::spawn(move || {
            if let Some(signal) = signals.forever().next() {
                // The lock is kept until the exit: no file is created or renamed meanwhile.
                let pending = pending();
                for path in pending.iter() {
                    let _ = std::fs::remove_file(path);
                }
                std::process::exit(128 + signal);
            }
        });
    }
    Ok(())
}

/// A temporary file's entry in the registry, which leaves it when dropped.
struct Registered(PathBuf);

impl Drop for Registered {
    fn drop(&mut self) {
        let mut pending = pending();
        if let Some(i) = pending.iter().position(|p| *p == self.0) {
            pending.swap_remove(i);
        }
    }
}

/// A file being written atomically: the content goes to a temporary file beside the target;
/// [`AtomicFile::commit`] makes it durable and renames it over the target, and dropping it
/// uncommitted (an error, a diverged run, a panic) removes it and leaves the target untouched.
pub struct AtomicFile {
    /// Declared before `registered`, so dropped first: a signal in between the removal and
    /// the unregistering finds the file registered, never unregistered but present.
    out: BufWriter<NamedTempFile>,
    registered: Registered,
    path: PathBuf,
}

impl AtomicFile {
    /// Starts writing `path`: a new, empty `.<name>.XXXXXX[.<ext>]` beside it, with the
    /// permissions of a plain new file (tempfile's own default, 0600, would make results
    /// unreadable to a group sharing them), locked while it exists (see
    /// [`remove_stale_temp_files`]).
    pub fn create(path: &Path) -> Result<Self> {
        let name = path
            .file_name()
            .with_context(|| format!("{} does not name a file", path.display()))?
            .to_string_lossy();
        let ext = dot_extension(path);
        let prefix = format!(".{name}.");
        let mut builder = tempfile::Builder::new();
        builder.prefix(&prefix).suffix(&ext).rand_bytes(RANDOM_LEN);
        #[cfg(unix)]
        builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666));
        let dir = parent_dir(path);
        // Registered under the lock it is created under: a signal finds it either absent or
        // registered.
        let mut pending = pending();
        let file = builder
            .tempfile_in(dir)
            .with_context(|| format!("cannot create a temporary file in {}", dir.display()))?;
        // Best effort: on a file system without locks the file is only not told from a dead one.
        #[cfg(unix)]
        try_lock(file.as_file());
        pending.push(file.path().to_path_buf());
        Ok(Self {
            registered: Registered(file.path().to_path_buf()),
            out: BufWriter::with_capacity(1 << 16, file),
            path: path.to_path_buf(),
        })
    }

    /// The temporary file's path.
    fn temp_path(&self) -> &Path {
        self.out.get_ref().path()
    }

    /// Syncs the content to disk, renames it over the target and makes the rename durable.
    pub fn commit(self) -> Result<()> {
        // `registered` is declared before `tmp`, so an error below drops (removes) the
        // temporary file before it leaves the registry.
        let Self {
            out,
            registered,
            path,
        } = self;
        let cannot_write = || format!("cannot write {}", path.display());
        let tmp = out
            .into_inner()
            .map_err(io::IntoInnerError::into_error)
            .with_context(cannot_write)?;
        tmp.as_file()
            .sync_all()
            .with_context(|| format!("cannot flush {} to disk", tmp.path().display()))
            .with_context(cannot_write)?;
        // Renaming over a large file frees its blocks inside the rename (3-5 ms for a 4.5 MB
        // trajectory on this VM's disk); with a handle opened before, the rename only drops a
        // name, and a thread that closes the handle frees the blocks while the caller goes on.
        let replaced = File::open(&path)
            .ok()
            .filter(|old| old.metadata().is_ok_and(|m| m.len() >= 1 << 20));
        // A failed rename drops the temporary file with the error, which removes it; the file
        // leaves the registry once renamed or removed.
        tmp.persist(&path)
            .map_err(|e| e.error)
            .with_context(|| format!("cannot rename a temporary file to {}", path.display()))?;
        drop(registered);
        if let Some(old) = replaced {
            std::thread::spawn(move || drop(old));
        }
        // Best effort: the new content is complete either way, and some platforms and file
        // systems cannot sync a directory.
        #[cfg(unix)]
        let _ = File::open(parent_dir(&path)).and_then(|dir| dir.sync_all());
        Ok(())
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.out.write(buf)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.out.flush()
    }
}

/// Creates the output directory `dir` and its parents. A file already at `dir` is an error
/// that says so (the operating system's own is "File exists").
pub fn create_output_dir(dir: &Path) -> Result<()> {
    if dir.exists() && !dir.is_dir() {
        anyhow::bail!(
            "cannot create output directory {}: it exists and is not a directory",
            dir.display()
        );
    }
    std::fs::create_dir_all(dir)
        .with_context(|| format!("cannot create output directory {}", dir.display()))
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
/// the format from it), and must overwrite the file there in place (not replace it by another).
pub(crate) fn write_atomic_via_path(
    path: &Path,
    write: impl FnOnce(&Path) -> Result<()>,
) -> Result<()> {
    let file = AtomicFile::create(path)?;
    write(file.temp_path()).with_context(|| format!("cannot write {}", path.display()))?;
    // Our handle is on the same file the library wrote, so it can sync it.
    file.commit()
}

/// The number of random letters and digits in a temporary file's name.
const RANDOM_LEN: usize = 6;

/// Whether `file` is the name [`AtomicFile::create`] gives a temporary file of the target `name`:
/// `.<name>.`, [`RANDOM_LEN`] ASCII letters or digits, and the target's extension if it has one.
fn is_temp_name(file: &str, name: &str) -> bool {
    let ext = dot_extension(Path::new(name));
    let random = file
        .strip_prefix('.')
        .and_then(|f| f.strip_prefix(name))
        .and_then(|f| f.strip_prefix('.'))
        .and_then(|f| f.strip_suffix(ext.as_str()));
    random.is_some_and(|r| r.len() == RANDOM_LEN && r.bytes().all(|b| b.is_ascii_alphanumeric()))
}

/// Removes from `dir` the temporary files of the targets `names` that a writer killed by
/// SIGKILL or a crash left there: only files named as this module names them (`.<name>.`, six
/// random letters or digits, the target's extension), and only those that no live process
/// holds locked (a concurrent writer's file stays). A file that cannot be removed gets a
/// warning; the caller goes on.
pub fn remove_stale_temp_files(dir: &Path, names: &[String]) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.filter_map(io::Result::ok) {
        let file = entry.file_name().to_string_lossy().into_owned();
        let path = entry.path();
        if names.iter().any(|name| is_temp_name(&file, name)) && unlocked(&path) {
            remove_or_warn(&path);
        }
    }
}

/// Removes the file at `path` if there is one; one that cannot be removed gets a warning.
pub(crate) fn remove_or_warn(path: &Path) {
    if let Err(e) = std::fs::remove_file(path)
        && e.kind() != io::ErrorKind::NotFound
    {
        eprintln!("warning: cannot remove {}: {e}", path.display());
    }
}

/// Locks `file` exclusively without waiting, for as long as the handle lives; whether it could.
#[cfg(unix)]
fn try_lock(file: &File) -> bool {
    use rustix::fs::{FlockOperation, flock};
    flock(file, FlockOperation::NonBlockingLockExclusive).is_ok()
}

/// Whether the file at `path` is held by no writer: it can be locked (on a platform without
/// `flock`, whether it can be opened).
fn unlocked(path: &Path) -> bool {
    let Ok(file) = File::open(path) else {
        return false;
    };
    #[cfg(unix)]
    return try_lock(&file);
    #[cfg(not(unix))]
    {
        drop(file);
        true
    }
}

/// `path`'s extension with its dot (`.csv`), empty if it has none: the suffix of its temporary
/// files.
fn dot_extension(path: &Path) -> String {
    path.extension()
        .map(|e| format!(".{}", e.to_string_lossy()))
        .unwrap_or_default()
}

/// The directory holding `path`, `.` for a bare file name.
fn parent_dir(path: &Path) -> &Path {
    match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => dir,
        _ => Path::new("."),
    }
}

#[cfg(test)]
mod tests {
    use std::fs;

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
    fn replaces_a_large_file_freed_on_a_thread() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("rows.csv");
        write_bytes_atomic(&path, &vec![b'x'; 3 << 20]).unwrap();
        write_bytes_atomic(&path, &vec![b'y'; 2 << 20]).unwrap();
        assert_eq!(fs::read(&path).unwrap(), vec![b'y'; 2 << 20]);
        assert_eq!(entries(dir.path()), ["rows.csv"]);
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
        drop(file);
        assert_eq!(fs::read(&path).unwrap(), b"old");
        assert_eq!(entries(dir.path()), ["rows.csv"]);

        // More than the buffer holds, so that most of it is in the temporary file before the
        // commit.
        let mut file = AtomicFile::create(&path).unwrap();
        for i in 0..10_000 {
            writeln!(file, "{i},{}", i * i).unwrap();
        }
        assert_eq!(fs::read(&path).unwrap(), b"old");
        assert_eq!(entries(dir.path()).len(), 2, "the temporary file is beside");
        file.commit().unwrap();
        let text = fs::read_to_string(&path).unwrap();
        assert_eq!(text.lines().count(), 10_000);
        assert_eq!(text.lines().last(), Some("9999,99980001"));
        assert_eq!(entries(dir.path()), ["rows.csv"]);
    }

    #[cfg(unix)]
    #[test]
    fn a_committed_file_has_the_permissions_of_a_plain_new_file() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let (atomic, plain) = (dir.path().join("a.txt"), dir.path().join("b.txt"));
        write_bytes_atomic(&atomic, b"x").unwrap();
        fs::write(&plain, b"x").unwrap();
        let mode = |p: &Path| fs::metadata(p).unwrap().permissions().mode();
        assert_eq!(mode(&atomic), mode(&plain));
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
    fn temporary_files_are_registered_while_they_exist() {
        let dir = tempfile::tempdir().unwrap();
        let registered = |dir: &Path| pending().iter().filter(|p| p.starts_with(dir)).count();
        let mut file = AtomicFile::create(&dir.path().join("a.csv")).unwrap();
        let dropped = AtomicFile::create(&dir.path().join("b.csv")).unwrap();
        file.write_all(b"x").unwrap();
        assert_eq!(registered(dir.path()), 2);
        drop(dropped);
        assert_eq!(registered(dir.path()), 1);
        file.commit().unwrap();
        assert_eq!(registered(dir.path()), 0);
        assert_eq!(entries(dir.path()), ["a.csv"]);
    }

    #[test]
    fn temporary_names_are_recognised_by_their_target() {
        let dir = tempfile::tempdir().unwrap();
        let temp = AtomicFile::create(&dir.path().join("trajectory.csv")).unwrap();
        let made = temp
            .temp_path()
            .file_name()
            .unwrap()
            .to_string_lossy()
            .into_owned();
        drop(temp);
        assert!(is_temp_name(&made, "trajectory.csv"), "{made}");
        for name in [".trajectory.csv.aB3xY9.csv", ".animation.html.000000.html"] {
            assert!(
                is_temp_name(name, "trajectory.csv") || is_temp_name(name, "animation.html"),
                "{name}"
            );
        }
        for other in [
            "trajectory.csv",
            ".trajectory.csv.aB3xY9",
            ".trajectory.csv.aB3xY.csv",
            ".trajectory.csv.aB3x-9.csv",
            ".trajectory.csv.aB3xY9.csv.bak",
            ".summary.json.aB3xY9.json",
        ] {
            assert!(!is_temp_name(other, "trajectory.csv"), "{other}");
        }
    }

    #[test]
    fn stale_temporary_files_are_removed_and_live_ones_kept() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        let stale = d.join(".trajectory.csv.Zq81xK.csv");
        fs::write(&stale, b"rows of a killed run").unwrap();
        let live = AtomicFile::create(&d.join("summary.json")).unwrap();
        let others = [".other.csv.Zq81xK.csv", "notes.txt", ".trajectory.csv.keep"];
        for other in others {
            fs::write(d.join(other), b"x").unwrap();
        }
        let names = ["trajectory.csv", "summary.json", "other.txt"].map(String::from);
        remove_stale_temp_files(d, &names);
        assert!(!stale.exists());
        assert_eq!(entries(d).len(), others.len() + 1, "{:?}", entries(d));
        live.commit().unwrap();
        assert!(d.join("summary.json").exists());
    }

    #[test]
    fn missing_directory_is_reported_with_the_path() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("no-such-dir").join("out.txt");
        let err = write_bytes_atomic(&path, b"x").unwrap_err();
        assert!(format!("{err:#}").contains("no-such-dir"), "{err:#}");
    }
}
