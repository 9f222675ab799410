//! Writing output files so that they cannot be hijacked, cannot clobber an
//! input, and appear all together or not at all.
//!
//! # Guarantees
//! - **No hijack.** Each file is first written to a temporary file created
//!   exclusively (`O_EXCL`, an unpredictable name, by the [`tempfile`]
//!   crate) in the target's own folder, then renamed over the target. A
//!   symlink planted at the target is replaced, never followed; a symlink
//!   planted at a guessed temporary name cannot exist, since the name is not
//!   guessable and creation refuses existing paths.
//! - **No clobbering.** [`Outputs::reserve`] refuses a target that is the
//!   same file as an input (same device and inode, symlinks followed) or as
//!   another output of the run (same canonical path).
//! - **All or nothing.** Nothing reaches a target until
//!   [`Outputs::commit`]; dropping an uncommitted [`Outputs`] removes its
//!   temporary files. The commit writes and syncs every temporary file
//!   first, then renames them into place one by one, keeping each replaced
//!   file aside until all are in place and putting them back if a rename
//!   fails.
//! - **Devices stay devices.** A target that is a character device or a
//!   named pipe (`/dev/null`, `/dev/stdout`, a FIFO), symlinks followed, is
//!   written in place: renaming over it would replace the device with a
//!   plain file. Devices are written after every temporary file is ready and
//!   before any rename, so a device that refuses the bytes (`/dev/full`)
//!   leaves no file behind.
//! - **Folders as a unit.** [`replace_dir`] swaps a freshly built folder for
//!   an old one in one `renameat2(RENAME_EXCHANGE)` (Linux), so a reader, or
//!   a run killed at any instant, sees the complete old set or the complete
//!   new set of files.
//! - **Interrupted, nothing left.** Every temporary file and staged folder
//!   is recorded for the process; [`remove_staged`], called from a signal
//!   handler, waits for a commit under way to finish (so that no target is
//!   left set aside) and removes them all.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard, PoisonError};

/// What this process has made that an interrupted run must take away:
/// temporary files and staged folders (some may since be gone: renamed
/// into place or removed), and folders the run created for its outputs
/// (taken away only while empty).
static STAGING: Mutex<Vec<Made>> = Mutex::new(Vec::new());
/// Held while files are created in a staging place or moved into place: an
/// interrupting signal's cleanup takes it, so that no file appears in a
/// folder being removed, and keeps it until the process exits.
static MOVING: Mutex<()> = Mutex::new(());

enum Made {
    Staging(PathBuf),
    Folder(PathBuf),
}

fn lock<T>(m: &'static Mutex<T>) -> MutexGuard<'static, T> {
    m.lock().unwrap_or_else(PoisonError::into_inner)
}

fn record(path: &Path) {
    lock(&STAGING).push(Made::Staging(path.to_path_buf()));
}

/// Records a folder this run created for its outputs, to be removed by
/// [`remove_staged`] if it is empty then (folders that hold anything else
/// stay).
pub fn record_created_folder(path: &Path) {
    lock(&STAGING).push(Made::Folder(path.to_path_buf()));
}

/// Removes every temporary file and staged folder of this process's
/// outputs, then the folders recorded by [`record_created_folder`] that are
/// empty, after any commit under way has finished (its outputs are then in
/// place); for a handler of interrupting signals (SIGINT, SIGTERM), which
/// then exits.
///
/// Returns a guard that keeps further outputs from being staged or
/// committed: hold it until the process exits. Paths already gone are
/// skipped.
///
/// The integration tests interrupt real runs (`tests/it/outputs.rs`): a
/// unit test cannot call it beside others that stage files.
pub fn remove_staged() -> MutexGuard<'static, ()> {
    let hold = lock(&MOVING);
    let made = std::mem::take(&mut *lock(&STAGING));
    for m in &made {
        if let Made::Staging(path) = m {
            match std::fs::symlink_metadata(path) {
                Ok(meta) if meta.is_dir() => {
                    let _ = std::fs::remove_dir_all(path);
                }
                Ok(_) => {
                    let _ = std::fs::remove_file(path);
                }
                Err(_) => {}
            }
        }
    }
    // Deepest first, so that a folder emptied of its subfolder goes too.
    let mut folders: Vec<&PathBuf> = made
        .iter()
        .filter_map(|m| match m {
            Made::Folder(path) => Some(path),
            Made::Staging(_) => None,
        })
        .collect();
    folders.sort_by_key(|p| std::cmp::Reverse(p.components().count()));
    for path in folders {
        let _ = std::fs::remove_dir(path);
    }
    hold
}

/// Why an output cannot be written.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// The folder the file would go into does not exist.
    #[error("{path}: folder {folder} does not exist")]
    NoFolder {
        /// The target.
        path: String,
        /// Its folder.
        folder: String,
    },
    /// The target is a folder.
    #[error("{0}: is a folder")]
    IsFolder(String),
    /// The target is one of the run's input files.
    #[error("{path}: is the input file {input}; refusing to overwrite an input")]
    IsInput {
        /// The target.
        path: String,
        /// The input it names.
        input: String,
    },
    /// Two outputs of the run name the same file.
    #[error("{path}: named twice as an output (also as {other})")]
    Twice {
        /// The target.
        path: String,
        /// The other name for it.
        other: String,
    },
    /// An I/O error, with the file it concerns.
    #[error("{path}: cannot write: {error}")]
    Io {
        /// The file.
        path: String,
        /// The error (its message; the error itself is not a `source`, so
        /// that reports do not repeat it).
        error: std::io::Error,
    },
}

fn io_error(path: &Path, error: std::io::Error) -> OutputError {
    OutputError::Io {
        path: path.display().to_string(),
        error,
    }
}

/// The folder a file path lives in (`.` for a bare name).
fn folder_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// True when `path` (symlinks followed) is a character device or a FIFO.
fn is_device(path: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        std::fs::metadata(path).is_ok_and(|m| {
            let t = m.file_type();
            t.is_char_device() || t.is_fifo() || t.is_socket()
        })
    }
    #[cfg(not(unix))]
    {
        let _ = path;
        false
    }
}

/// A file's identity: device and inode (symlinks followed), when it exists.
fn identity(path: &Path) -> Option<(u64, u64)> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        std::fs::metadata(path).ok().map(|m| (m.dev(), m.ino()))
    }
    #[cfg(not(unix))]
    {
        std::fs::canonicalize(path).ok().map(|p| {
            use std::hash::{Hash, Hasher};
            let mut h = std::collections::hash_map::DefaultHasher::new();
            p.hash(&mut h);
            (0, h.finish())
        })
    }
}

/// Where `path` would be once created: its folder made canonical, joined
/// with its name.
fn canonical_target(path: &Path) -> PathBuf {
    let folder = std::fs::canonicalize(folder_of(path)).unwrap_or_else(|_| folder_of(path));
    match path.file_name() {
        Some(name) => folder.join(name),
        None => folder,
    }
}

enum Target {
    /// Written in place at commit.
    Device,
    /// Staged in a temporary file beside the target.
    File(tempfile::NamedTempFile),
}

struct Staged {
    path: PathBuf,
    target: Target,
    bytes: Option<Vec<u8>>,
    /// Written into its temporary file directly ([`Outputs::staged_file`]).
    streamed: bool,
}

/// A handle to one reserved output of an [`Outputs`] set.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct OutputId(usize);

/// The output files of one run, written together by [`Outputs::commit`]
/// (an input cannot be one of them: see the unit test
/// `an_input_is_no_output`).
pub struct Outputs {
    inputs: Vec<(PathBuf, (u64, u64))>,
    staged: Vec<Staged>,
}

impl Outputs {
    /// An empty set for a run that reads `inputs` and the files a scenario
    /// among them names ([`cofre::plan::scenario::field::files_named_by`]:
    /// a field, a fleet, a Shapefile's parts); files that do not exist are
    /// ignored (reading them fails on its own).
    pub fn new(inputs: &[&Path]) -> Outputs {
        let named = inputs
            .iter()
            .flat_map(|p| cofre::plan::scenario::field::files_named_by(p));
        Outputs {
            inputs: inputs
                .iter()
                .map(|p| p.to_path_buf())
                .chain(named)
                .filter_map(|p| identity(&p).map(|id| (p, id)))
                .collect(),
            staged: Vec::new(),
        }
    }

    /// Reserves `path` as an output: checks that its folder exists, that it
    /// is not a folder, an input or another output, and creates its
    /// temporary file (so an unwritable folder fails before any work).
    ///
    /// # Errors
    /// [`OutputError`] naming the path and the reason.
    pub fn reserve(&mut self, path: &Path) -> Result<OutputId, OutputError> {
        let shown = path.display().to_string();
        let folder = folder_of(path);
        if !folder.is_dir() {
            return Err(OutputError::NoFolder {
                path: shown,
                folder: folder.display().to_string(),
            });
        }
        // `out/` names a folder even when there is none yet.
        let trailing = path
            .as_os_str()
            .as_encoded_bytes()
            .last()
            .is_some_and(|&b| std::path::is_separator(b as char));
        if path.is_dir() || trailing {
            return Err(OutputError::IsFolder(shown));
        }
        let device = is_device(path);
        if !device
            && let Some(id) = identity(path)
            && let Some((input, _)) = self.inputs.iter().find(|(_, i)| *i == id)
        {
            return Err(OutputError::IsInput {
                path: shown,
                input: input.display().to_string(),
            });
        }
        if !device {
            let here = canonical_target(path);
            let mine = identity(path);
            if let Some(other) = self.staged.iter().find(|s| {
                matches!(s.target, Target::File(_))
                    && (canonical_target(&s.path) == here
                        || (mine.is_some() && identity(&s.path) == mine))
            }) {
                return Err(OutputError::Twice {
                    path: shown,
                    other: other.path.display().to_string(),
                });
            }
        }
        let target = if device {
            Target::Device
        } else {
            let _creating = lock(&MOVING);
            let temp = file_builder()
                .prefix(".cofre-")
                .suffix(".tmp")
                .tempfile_in(&folder)
                .map_err(|e| io_error(path, e))?;
            record(temp.path());
            Target::File(temp)
        };
        self.staged.push(Staged {
            path: path.to_path_buf(),
            target,
            bytes: None,
            streamed: false,
        });
        Ok(OutputId(self.staged.len() - 1))
    }

    /// Refuses standard output when it is one of the run's inputs (a
    /// shell's `1<>input`, which does not truncate it): what is printed
    /// would overwrite the input.
    ///
    /// # Errors
    /// [`OutputError::IsInput`], naming standard output and the input.
    pub fn check_stdout(&self) -> Result<(), OutputError> {
        let stdout = Path::new("/dev/stdout");
        if cfg!(unix)
            && !is_device(stdout)
            && let Some(id) = identity(stdout)
            && let Some((input, _)) = self.inputs.iter().find(|(_, i)| *i == id)
        {
            return Err(OutputError::IsInput {
                path: "standard output".into(),
                input: input.display().to_string(),
            });
        }
        Ok(())
    }

    /// Sets the contents of a reserved output (replacing earlier ones).
    pub fn set(&mut self, id: OutputId, bytes: Vec<u8>) {
        self.staged[id.0].bytes = Some(bytes);
    }

    /// The temporary file staged for a reserved output, to write its
    /// contents into directly (a large archive, say); the output then
    /// counts as given, and [`Outputs::commit`] puts the file in place as
    /// written. `None` for a device, which has no temporary file: give it
    /// its bytes with [`Outputs::set`].
    pub fn staged_file(&mut self, id: OutputId) -> Option<&mut std::fs::File> {
        let s = &mut self.staged[id.0];
        match &mut s.target {
            Target::File(temp) => {
                s.streamed = true;
                Some(temp.as_file_mut())
            }
            Target::Device => None,
        }
    }

    /// Writes every output that was given contents, as one unit (see the
    /// module docs); reserved outputs without contents are dropped.
    ///
    /// # Errors
    /// The first I/O error, naming its file; then no target has changed
    /// (devices aside: bytes a device accepted stay written).
    pub fn commit(self) -> Result<(), OutputError> {
        let mut files = Vec::new();
        let mut devices = Vec::new();
        for s in self.staged {
            if s.bytes.is_none() && !s.streamed {
                continue;
            }
            let bytes = s.bytes.unwrap_or_default();
            match s.target {
                Target::Device => devices.push((s.path, bytes)),
                Target::File(mut temp) => {
                    // A file replaced keeps its permissions (a read-only
                    // file stays read-only); a symlink's target's are not
                    // taken, since the link itself is replaced.
                    if let Ok(meta) = std::fs::symlink_metadata(&s.path)
                        && meta.is_file()
                    {
                        let _ = temp.as_file().set_permissions(meta.permissions());
                    }
                    temp.write_all(&bytes)
                        .and_then(|()| temp.as_file().sync_all())
                        .map_err(|e| io_error(&s.path, e))?;
                    files.push((s.path, temp));
                }
            }
        }
        for (path, bytes) in &devices {
            std::fs::OpenOptions::new()
                .write(true)
                .open(path)
                .and_then(|mut f| f.write_all(bytes))
                .map_err(|e| io_error(path, e))?;
        }
        // Rename into place, keeping what each replaces until all are in
        // (an interrupting signal waits for this).
        let _moving = lock(&MOVING);
        let mut done: Vec<(PathBuf, Option<tempfile::TempPath>)> = Vec::new();
        let mut failure = None;
        for (path, temp) in files {
            let backup = match std::fs::symlink_metadata(&path) {
                Ok(_) => match set_aside(&path) {
                    Ok(b) => Some(b),
                    Err(e) => {
                        failure = Some(io_error(&path, e));
                        break;
                    }
                },
                Err(_) => None,
            };
            match temp.persist(&path) {
                Ok(_) => done.push((path, backup)),
                Err(e) => {
                    if let Some(b) = backup {
                        let _ = std::fs::rename(&b, &path);
                    }
                    failure = Some(io_error(&path, e.error));
                    break;
                }
            }
        }
        match failure {
            None => Ok(()), // the backups are removed as they drop
            Some(e) => {
                for (path, backup) in done.into_iter().rev() {
                    match backup {
                        Some(b) => {
                            let _ = std::fs::rename(&b, &path);
                        }
                        None => {
                            let _ = std::fs::remove_file(&path);
                        }
                    }
                }
                Err(e)
            }
        }
    }
}

/// A temporary-file builder whose files get the usual mode (`0666` less
/// the umask, as `File::create` gives), not `tempfile`'s private `0600`:
/// the outputs are ordinary files once renamed into place.
fn file_builder() -> tempfile::Builder<'static, 'static> {
    let mut builder = tempfile::Builder::new();
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(std::fs::Permissions::from_mode(0o666));
    }
    builder
}

/// Moves an existing file (or symlink) aside to a fresh temporary name in
/// its folder; the returned path removes it when dropped.
fn set_aside(path: &Path) -> std::io::Result<tempfile::TempPath> {
    let aside = tempfile::Builder::new()
        .prefix(".cofre-old-")
        .tempfile_in(folder_of(path))?
        .into_temp_path();
    std::fs::rename(path, &aside)?;
    Ok(aside)
}

/// Writes `bytes` to `path` as a one-file [`Outputs`] set (for tests).
///
/// # Errors
/// As [`Outputs::reserve`] and [`Outputs::commit`].
#[cfg(test)]
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let mut outputs = Outputs::new(&[]);
    let id = outputs.reserve(path)?;
    outputs.set(id, bytes.to_vec());
    outputs.commit()
}

/// A folder being built beside its final place, to be swapped in whole by
/// [`StagedDir::replace`].
pub struct StagedDir {
    temp: tempfile::TempDir,
    target: PathBuf,
}

impl StagedDir {
    /// Starts a hidden sibling folder of `target` (`.NAME.cofre-XXXXXX`).
    ///
    /// # Errors
    /// When the parent folder is missing or not writable.
    pub fn beside(target: &Path) -> Result<StagedDir, OutputError> {
        let parent = folder_of(target);
        if !parent.is_dir() {
            return Err(OutputError::NoFolder {
                path: target.display().to_string(),
                folder: parent.display().to_string(),
            });
        }
        let name = target
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let mut builder = tempfile::Builder::new();
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            builder.permissions(std::fs::Permissions::from_mode(0o755));
        }
        let _creating = lock(&MOVING);
        let temp = builder
            .prefix(&format!(".{name}.cofre-"))
            .tempdir_in(&parent)
            .map_err(|e| io_error(target, e))?;
        record(temp.path());
        Ok(StagedDir {
            temp,
            target: target.to_path_buf(),
        })
    }

    /// Creates one file in the staged folder, to write into directly
    /// (call `sync_all` when done).
    ///
    /// # Errors
    /// The I/O error, naming the file.
    pub fn create(&self, name: &str) -> Result<std::fs::File, OutputError> {
        let path = self.temp.path().join(name);
        let _creating = lock(&MOVING);
        std::fs::File::create(&path).map_err(|e| io_error(&path, e))
    }

    /// Writes one file into the staged folder.
    ///
    /// # Errors
    /// The I/O error, naming the file.
    pub fn write(&self, name: &str, bytes: &[u8]) -> Result<(), OutputError> {
        let path = self.temp.path().join(name);
        let _creating = lock(&MOVING);
        std::fs::File::create(&path)
            .and_then(|mut f| f.write_all(bytes).and_then(|()| f.sync_all()))
            .map_err(|e| io_error(&path, e))
    }

    /// Puts the staged folder at the target in one step (see
    /// [`replace_dir`]).
    ///
    /// # Errors
    /// As [`replace_dir`]; the staged folder is then removed.
    pub fn replace(self) -> Result<(), OutputError> {
        let _moving = lock(&MOVING);
        replace_dir(self.temp.path(), &self.target).map_err(|e| io_error(&self.target, e))?;
        // The old folder now sits at the staged path; dropping removes it.
        drop(self.temp);
        Ok(())
    }
}

/// Swaps folder `new` into `target`: when `target` exists, the two are
/// exchanged atomically (`renameat2` with `RENAME_EXCHANGE`, so `new` then
/// holds the old folder); otherwise `new` is renamed to `target`.
///
/// # Errors
/// The I/O error; on systems without an atomic exchange, an existing
/// `target` is refused with [`std::io::ErrorKind::Unsupported`].
pub fn replace_dir(new: &Path, target: &Path) -> std::io::Result<()> {
    if std::fs::symlink_metadata(target).is_err() {
        return std::fs::rename(new, target);
    }
    #[cfg(target_os = "linux")]
    {
        rustix::fs::renameat_with(
            rustix::fs::CWD,
            new,
            rustix::fs::CWD,
            target,
            rustix::fs::RenameFlags::EXCHANGE,
        )
        .map_err(std::io::Error::from)
    }
    #[cfg(not(target_os = "linux"))]
    {
        Err(std::io::Error::new(
            std::io::ErrorKind::Unsupported,
            "replacing an existing folder atomically needs Linux's renameat2",
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn an_input_is_no_output() {
        let dir = tempfile::tempdir().unwrap();
        let input = dir.path().join("scenario.json");
        std::fs::write(&input, "{}").unwrap();
        let mut outputs = Outputs::new(&[input.as_path()]);
        assert!(outputs.reserve(&input).is_err());
        let plan = outputs.reserve(&dir.path().join("plan.json")).unwrap();
        outputs.set(plan, b"{}".to_vec());
        outputs.commit().unwrap();
        assert_eq!(std::fs::read(dir.path().join("plan.json")).unwrap(), b"{}");
    }

    #[test]
    fn replaces_whole_file_and_leaves_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("plan.json");
        write_atomic(&p, b"first").unwrap();
        write_atomic(&p, b"second").unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "second");
        assert_eq!(names(dir.path()), ["plan.json"]);
    }

    /// The old writer created `.NAME.tmp-PID` with `File::create`, which
    /// follows a symlink planted at that name: any file the user could
    /// write was overwritten. Now the temporary name is unguessable and
    /// created exclusively, and a symlink at the target itself is replaced,
    /// not followed.
    #[cfg(unix)]
    #[test]
    fn planted_symlinks_are_never_followed() {
        let dir = tempfile::tempdir().unwrap();
        let victim = dir.path().join("victim.txt");
        std::fs::write(&victim, "precious").unwrap();
        let target = dir.path().join("plan.json");
        // The old predictable temporary name, planted.
        let guess = dir
            .path()
            .join(format!(".plan.json.tmp-{}", std::process::id()));
        std::os::unix::fs::symlink(&victim, &guess).unwrap();
        write_atomic(&target, b"plan").unwrap();
        assert_eq!(std::fs::read_to_string(&victim).unwrap(), "precious");
        // A symlink at the target: replaced by the file, victim untouched.
        let link = dir.path().join("link.json");
        std::os::unix::fs::symlink(&victim, &link).unwrap();
        write_atomic(&link, b"plan").unwrap();
        assert_eq!(std::fs::read_to_string(&victim).unwrap(), "precious");
        assert!(!std::fs::symlink_metadata(&link).unwrap().is_symlink());
        assert_eq!(std::fs::read_to_string(&link).unwrap(), "plan");
    }

    #[test]
    fn inputs_and_repeated_outputs_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        let input = dir.path().join("s.json");
        std::fs::write(&input, "x").unwrap();
        let mut out = Outputs::new(&[input.as_path()]);
        assert!(matches!(
            out.reserve(&input),
            Err(OutputError::IsInput { .. })
        ));
        // The same input through another spelling.
        let other = dir.path().join(".").join("s.json");
        assert!(matches!(
            out.reserve(&other),
            Err(OutputError::IsInput { .. })
        ));
        #[cfg(unix)]
        {
            let link = dir.path().join("alias.json");
            std::os::unix::fs::symlink(&input, &link).unwrap();
            assert!(matches!(
                out.reserve(&link),
                Err(OutputError::IsInput { .. })
            ));
        }
        out.reserve(&dir.path().join("a.svg")).unwrap();
        assert!(matches!(
            out.reserve(&dir.path().join("./a.svg")),
            Err(OutputError::Twice { .. })
        ));
        drop(out);
        assert_eq!(std::fs::read_to_string(&input).unwrap(), "x");
        let left = names(dir.path());
        assert!(left.iter().all(|n| !n.starts_with(".cofre")), "{left:?}");
    }

    /// Outputs are ordinary files: `tempfile`'s private mode (0600) made
    /// plans unreadable to others on a shared machine.
    #[cfg(unix)]
    #[test]
    fn outputs_get_the_usual_mode() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("plan.json");
        write_atomic(&p, b"x").unwrap();
        let fresh = dir.path().join("fresh.json");
        std::fs::write(&fresh, b"x").unwrap();
        let mode = |q: &Path| std::fs::metadata(q).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode(&p), mode(&fresh));
    }

    #[test]
    fn nothing_is_written_without_a_commit() {
        let dir = tempfile::tempdir().unwrap();
        let mut out = Outputs::new(&[]);
        let a = out.reserve(&dir.path().join("a.json")).unwrap();
        out.set(a, b"a".to_vec());
        drop(out);
        assert!(names(dir.path()).is_empty());
    }

    /// A rename that fails after another succeeded puts the first back
    /// (the second target turns into a folder between reservation and
    /// commit, so it cannot be replaced by a file).
    #[test]
    fn a_failing_commit_restores_what_it_replaced() {
        let dir = tempfile::tempdir().unwrap();
        let first = dir.path().join("first.json");
        std::fs::write(&first, "old").unwrap();
        let second = dir.path().join("second.json");
        let mut out = Outputs::new(&[]);
        let a = out.reserve(&first).unwrap();
        let b = out.reserve(&second).unwrap();
        out.set(a, b"new".to_vec());
        out.set(b, b"new".to_vec());
        std::fs::create_dir(&second).unwrap();
        std::fs::write(second.join("inside"), "x").unwrap();
        assert!(out.commit().is_err());
        assert_eq!(std::fs::read_to_string(&first).unwrap(), "old");
        assert!(second.is_dir());
        assert_eq!(names(dir.path()), ["first.json", "second.json"]);
    }

    /// `-o /dev/null` once replaced the device with a plain file: special
    /// files are written in place. Checked on a named pipe.
    #[cfg(unix)]
    #[test]
    fn special_files_are_written_in_place_not_replaced() {
        use std::os::unix::fs::FileTypeExt;
        let dir = tempfile::tempdir().unwrap();
        let fifo = dir.path().join("pipe");
        let made = std::process::Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap();
        assert!(made.success());
        let reader = {
            let fifo = fifo.clone();
            std::thread::spawn(move || std::fs::read(fifo).unwrap())
        };
        write_atomic(&fifo, b"through the pipe").unwrap();
        let meta = std::fs::metadata(&fifo).unwrap();
        assert!(
            meta.file_type().is_fifo(),
            "the pipe was replaced by a file"
        );
        assert_eq!(reader.join().unwrap(), b"through the pipe");
        assert_eq!(names(dir.path()), ["pipe"]);
    }

    #[test]
    fn missing_folder_is_an_error() {
        let dir = tempfile::tempdir().unwrap();
        assert!(matches!(
            write_atomic(&dir.path().join("no/such/plan.json"), b"x"),
            Err(OutputError::NoFolder { .. })
        ));
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn folders_are_swapped_whole() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("out");
        std::fs::create_dir(&target).unwrap();
        std::fs::write(target.join("old.csv"), "old").unwrap();
        let staged = StagedDir::beside(&target).unwrap();
        staged.write("new.csv", b"new").unwrap();
        staged.replace().unwrap();
        assert_eq!(names(&target), ["new.csv"]);
        assert_eq!(names(dir.path()), ["out"]);
        // Into a folder that does not exist yet.
        let fresh = dir.path().join("fresh");
        let staged = StagedDir::beside(&fresh).unwrap();
        staged.write("a.csv", b"a").unwrap();
        staged.replace().unwrap();
        assert_eq!(names(&fresh), ["a.csv"]);
    }
}
