//! The one way busdyn reads and writes files.
//!
//! Reading: only regular files and pipes, with a size limit, so `--road /dev/zero` or an
//! endless stream is an error instead of exhausting memory.
//!
//! Writing: every output goes through [`write_file`], which writes a temporary file in the
//! target's folder and renames it into place only when everything was written, so a failed
//! write (full disk, an error half-way) never leaves a truncated file and never destroys the
//! good one. It writes through symbolic links to their target, keeps an existing file's
//! permissions, and writes straight into character devices and pipes (`/dev/null`,
//! `/dev/stdout`) instead of replacing them.

use std::fs::{File, Permissions};
use std::io::{BufWriter, Read, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use crate::error::{BusdynError, Result};

/// The regular files read while an [`InputScope`] is open, canonical paths.
static INPUTS: Mutex<Option<Vec<PathBuf>>> = Mutex::new(None);

fn inputs() -> std::sync::MutexGuard<'static, Option<Vec<PathBuf>>> {
    INPUTS.lock().unwrap_or_else(|e| e.into_inner())
}

/// While one is alive, every regular file busdyn reads is remembered, and [`write_file`]
/// refuses to write over any of them: a command's output never replaces its own input
/// (`simulate --road r.csv --out r.csv`). The command line holds one for each command; a
/// library caller (Python) writes where it is told.
#[must_use = "the scope ends when the value is dropped"]
pub struct InputScope(());

impl InputScope {
    /// Start remembering inputs (forgetting those of an earlier scope).
    pub fn start() -> Self {
        *inputs() = Some(Vec::new());
        Self(())
    }

    /// Start a scope whose inputs include `files`, read earlier (a library caller's objects
    /// that came from files, e.g. a Python `Road.from_file`): the writes in the scope refuse
    /// them as the command line refuses its own inputs.
    pub fn with_inputs<'a>(files: impl IntoIterator<Item = &'a Path>) -> Self {
        let scope = Self::start();
        for f in files {
            remember_input(f);
        }
        scope
    }
}

impl Drop for InputScope {
    fn drop(&mut self) {
        *inputs() = None;
    }
}

fn remember_input(path: &Path) {
    // Only inside a scope, so a library read costs no extra system call.
    let mut guard = inputs();
    if let Some(v) = guard.as_mut()
        && let Ok(c) = std::fs::canonicalize(path)
    {
        v.push(c);
    }
}

/// Refuse to write `target` (the resolved `path`) if it is an input of the open scope.
fn refuse_input(path: &Path, target: &Path) -> Result<()> {
    let guard = inputs();
    let Some(read) = guard.as_ref().filter(|v| !v.is_empty()) else {
        return Ok(());
    };
    let Ok(c) = std::fs::canonicalize(target) else {
        return Ok(()); // a new file is nobody's input
    };
    if read.contains(&c) {
        return Err(BusdynError::invalid(
            "output file",
            path.display(),
            "a file other than this command's inputs (writing it would replace the input it \
             was computed from)",
        ));
    }
    Ok(())
}

/// Refuse to replace the existing file `target` (named `path`) where `cp` would refuse to
/// write it: renaming a new file into place needs only the folder's permission and would
/// bypass the file's own. A file with no write permission for anyone is refused for every
/// user (root included, whom the system would let through); otherwise the file must open for
/// writing by this user (opening changes nothing).
fn refuse_protected(path: &Path, target: &Path, meta: &std::fs::Metadata) -> Result<()> {
    let denied = |why: &str| BusdynError::Io {
        action: "write".into(),
        file: path.display().to_string(),
        message: format!(
            "{why}; busdyn does not replace it (make it writable, e.g. `chmod u+w`, or write \
             elsewhere)"
        ),
        kind: std::io::ErrorKind::PermissionDenied,
    };
    if meta.permissions().readonly() {
        return Err(denied("the file is write-protected"));
    }
    std::fs::OpenOptions::new()
        .write(true)
        .open(target)
        .map_err(|e| denied(&format!("the file cannot be opened for writing ({e})")))?;
    Ok(())
}

/// Largest input file busdyn reads, bytes (1 GiB: a 10^7-point road CSV is about 300 MB).
pub const MAX_INPUT_BYTES: u64 = 1 << 30;

/// Longest line busdyn reads from a text input, bytes (16 MiB: a header of 100 000 columns, or
/// a 10 MB cell that the error then quotes short, fits); a longer line is refused as it is
/// read, so an endless line never grows a buffer past it.
pub const MAX_LINE_BYTES: usize = 16 << 20;

/// The error for an I/O failure on `path`.
pub fn io_error(action: &str, path: &Path, e: &std::io::Error) -> BusdynError {
    BusdynError::Io {
        action: action.into(),
        file: path.display().to_string(),
        message: e.to_string(),
        kind: e.kind(),
    }
}

fn refused(path: &Path, message: String) -> BusdynError {
    BusdynError::Io {
        action: "read".into(),
        file: path.display().to_string(),
        message,
        kind: std::io::ErrorKind::InvalidInput,
    }
}

/// Open `path` for reading: a regular file of at most `limit` bytes, or a pipe (read with the
/// same limit by [`read_bytes`]). Directories and devices are refused.
pub fn open_input(path: &Path, limit: u64) -> Result<File> {
    let meta = std::fs::metadata(path).map_err(|e| io_error("read", path, &e))?;
    let ft = meta.file_type();
    if ft.is_dir() {
        return Err(refused(path, "is a folder, not a file".into()));
    }
    if ft.is_file() && meta.len() > limit {
        return Err(refused(
            path,
            format!(
                "the file has {} bytes, more than the {} bytes busdyn reads",
                meta.len(),
                limit
            ),
        ));
    }
    if !ft.is_file() && !is_fifo(&ft) {
        return Err(refused(
            path,
            format!(
                "is a device or socket, not a regular file or pipe (busdyn reads at most {} GiB \
                 from a file or pipe)",
                limit as f64 / (1u64 << 30) as f64
            ),
        ));
    }
    let f = File::open(path).map_err(|e| io_error("read", path, &e))?;
    if ft.is_file() {
        remember_input(path);
    }
    Ok(f)
}

#[cfg(unix)]
fn is_fifo(ft: &std::fs::FileType) -> bool {
    use std::os::unix::fs::FileTypeExt;
    ft.is_fifo()
}

#[cfg(not(unix))]
fn is_fifo(_: &std::fs::FileType) -> bool {
    false
}

/// A reader that fails (instead of stopping silently) once more than `limit` bytes came
/// through, so a stream cut at the limit is never parsed as if it were whole.
pub struct LimitedReader<R> {
    inner: R,
    left: u64,
    limit: u64,
}

impl<R: Read> Read for LimitedReader<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        // Ask for one byte beyond the limit to tell "exactly at the limit" from "beyond it".
        let want = (buf.len() as u64).min(self.left + 1) as usize;
        let n = self.inner.read(&mut buf[..want])?;
        if n as u64 > self.left {
            return Err(std::io::Error::new(
                std::io::ErrorKind::FileTooLarge,
                format!(
                    "more than the {} bytes busdyn reads from one input",
                    self.limit
                ),
            ));
        }
        self.left -= n as u64;
        Ok(n)
    }
}

/// `path` opened for streaming (see [`open_input`]), failing past `limit` bytes.
pub fn open_limited(path: &Path, limit: u64) -> Result<LimitedReader<File>> {
    Ok(LimitedReader {
        inner: open_input(path, limit)?,
        left: limit,
        limit,
    })
}

/// The whole content of `path`, at most `limit` bytes (see [`open_input`]).
pub fn read_bytes(path: &Path, limit: u64) -> Result<Vec<u8>> {
    let f = open_input(path, limit)?;
    let mut buf = Vec::new();
    f.take(limit + 1)
        .read_to_end(&mut buf)
        .map_err(|e| io_error("read", path, &e))?;
    if buf.len() as u64 > limit {
        return Err(refused(
            path,
            format!("more than the {limit} bytes busdyn reads from one input"),
        ));
    }
    Ok(buf)
}

/// Largest settings file busdyn reads whole (parameter files, scenarios), bytes (64 MiB, a
/// thousand times the largest shipped one): the text is held while it is parsed, so its cap
/// bounds the memory a stream of garbage can take before it is refused. Records and profiles
/// are streamed row by row instead, with [`MAX_INPUT_BYTES`].
pub const MAX_TEXT_FILE_BYTES: u64 = 64 << 20;

/// The content of the settings file `path` as UTF-8 text, at most [`MAX_TEXT_FILE_BYTES`].
pub fn read_text(path: &Path) -> Result<String> {
    let bytes = read_bytes(path, MAX_TEXT_FILE_BYTES)?;
    String::from_utf8(bytes).map_err(|e| {
        let valid = &e.as_bytes()[..e.utf8_error().valid_up_to()];
        let line = valid.iter().filter(|&&b| b == b'\n').count() + 1;
        BusdynError::file(
            path.display().to_string(),
            line,
            "not UTF-8 text (is this a binary file?)",
        )
    })
}

/// Where the bytes for `path` really go: symbolic links followed to their target (which may not
/// exist yet), at most 40 deep.
fn resolve_target(path: &Path) -> Result<PathBuf> {
    let mut p = path.to_path_buf();
    for _ in 0..40 {
        match std::fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => {
                let link = std::fs::read_link(&p).map_err(|e| io_error("write", path, &e))?;
                p = match p.parent() {
                    Some(dir) if link.is_relative() => dir.join(link),
                    _ => link,
                };
            }
            _ => return Ok(p),
        }
    }
    Err(BusdynError::Io {
        action: "write".into(),
        file: path.display().to_string(),
        message: "too many levels of symbolic links".into(),
        kind: std::io::ErrorKind::InvalidInput,
    })
}

/// Write into the device or pipe `target` (named `path` by the user), never replacing it.
fn write_into(
    path: &Path,
    target: &Path,
    fill: impl FnOnce(&mut dyn Write) -> Result<()>,
) -> Result<()> {
    let f = std::fs::OpenOptions::new()
        .write(true)
        .open(target)
        .map_err(|e| io_error("write", path, &e))?;
    let mut w = Recording::new(BufWriter::new(f));
    let filled = fill(&mut w);
    w.finish(path, filled)?;
    w.inner.flush().map_err(|e| io_error("write", path, &e))
}

/// Write a file by calling `fill` with a buffered writer, safely (see the module docs).
///
/// `fill` may fail with a busdyn error (e.g. a metric that cannot be computed): then nothing
/// is written and any existing file is left as it was.
pub fn write_file(path: &Path, fill: impl FnOnce(&mut dyn Write) -> Result<()>) -> Result<()> {
    // A device or pipe by its own name, before following links: `/dev/stdout` links to
    // `/proc/self/fd/1`, whose link text (`pipe:[N]`) names no file.
    if std::fs::metadata(path).is_ok_and(|m| !m.is_file() && !m.is_dir()) {
        return write_into(path, path, fill);
    }
    let target = resolve_target(path)?;
    refuse_input(path, &target)?;
    let existing = std::fs::metadata(&target).ok();
    if let Some(m) = &existing {
        if m.is_dir() {
            return Err(BusdynError::Io {
                action: "write".into(),
                file: path.display().to_string(),
                message: "is a folder; give a file name".into(),
                kind: std::io::ErrorKind::InvalidInput,
            });
        }
        if !m.is_file() {
            return write_into(path, &target, fill);
        }
        refuse_protected(path, &target, m)?;
    }
    let dir = target
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    if !dir.is_dir() {
        return Err(BusdynError::Io {
            action: "write".into(),
            file: path.display().to_string(),
            message: format!("folder {} does not exist", dir.display()),
            kind: std::io::ErrorKind::NotFound,
        });
    }
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    let prefix = format!(".{name}.");
    let mut builder = tempfile::Builder::new();
    builder.prefix(&prefix).suffix(".busdyn-tmp");
    #[cfg(unix)]
    {
        // A new file gets the usual 0666 less the umask, not tempfile's private 0600.
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(Permissions::from_mode(0o666));
    }
    let tmp = builder
        .tempfile_in(dir)
        .map_err(|e| io_error("write", path, &e))?;
    if let Some(m) = &existing {
        std::fs::set_permissions(tmp.path(), m.permissions())
            .map_err(|e| io_error("write", path, &e))?;
    }
    let mut w = Recording::new(BufWriter::new(tmp));
    // On any error the temporary file is dropped, which removes it.
    let filled = fill(&mut w);
    w.finish(path, filled)?;
    let tmp = w
        .inner
        .into_inner()
        .map_err(|e| io_error("write", path, e.error()))?;
    tmp.as_file()
        .sync_all()
        .map_err(|e| io_error("write", path, &e))?;
    // A command stopped while it wrote leaves no file of it behind (the temporary one is
    // removed as it drops), not even a complete one.
    crate::cancel::check(&format!("writing {}", path.display()))?;
    tmp.persist(&target)
        .map_err(|e| io_error("write", path, &e.error))?;
    Ok(())
}

/// A writer that remembers its first I/O error, so that a failure inside a writing callback is
/// reported with the file's path whatever the callback made of it.
struct Recording<W: Write> {
    inner: W,
    error: Option<std::io::Error>,
}

impl<W: Write> Recording<W> {
    fn new(inner: W) -> Self {
        Self { inner, error: None }
    }

    /// The callback's result, with an I/O failure attributed to `path`.
    fn finish(&mut self, path: &Path, filled: Result<()>) -> Result<()> {
        match (self.error.take(), filled) {
            (Some(e), _) => Err(io_error("write", path, &e)),
            (None, r) => r,
        }
    }
}

impl<W: Write> Write for Recording<W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.inner.write(buf).inspect_err(|e| {
            if self.error.is_none() {
                self.error = Some(std::io::Error::new(e.kind(), e.to_string()));
            }
        })
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.inner.flush().inspect_err(|e| {
            if self.error.is_none() {
                self.error = Some(std::io::Error::new(e.kind(), e.to_string()));
            }
        })
    }
}

/// [`write_file`] with bytes already in memory.
pub fn write_bytes(path: &Path, bytes: &[u8]) -> Result<()> {
    write_file(path, |w| {
        w.write_all(bytes).map_err(|e| io_error("write", path, &e))
    })
}

/// Map a write error inside a [`write_file`] callback to a busdyn error naming `path`.
pub fn write_err(path: &Path) -> impl Fn(std::io::Error) -> BusdynError + '_ {
    move |e| io_error("write", path, &e)
}

/// Refuse two outputs that name the same file: the second would silently replace the first.
/// `outputs` pairs a label (the flag, e.g. `--out`) with the path given for it.
pub fn check_distinct_outputs(outputs: &[(&str, &Path)]) -> Result<()> {
    let key = |p: &Path| -> PathBuf {
        let target = resolve_target(p).unwrap_or_else(|_| p.to_path_buf());
        if let Ok(c) = std::fs::canonicalize(&target) {
            return c;
        }
        match (target.parent(), target.file_name()) {
            (Some(d), Some(n)) => {
                let d = if d.as_os_str().is_empty() {
                    Path::new(".")
                } else {
                    d
                };
                std::fs::canonicalize(d)
                    .map(|d| d.join(n))
                    .unwrap_or(target.clone())
            }
            _ => target,
        }
    };
    let keys: Vec<PathBuf> = outputs.iter().map(|(_, p)| key(p)).collect();
    for i in 0..outputs.len() {
        for j in 0..i {
            // Devices such as /dev/null may take several outputs.
            let device = std::fs::metadata(&keys[i]).is_ok_and(|m| !m.is_file() && !m.is_dir());
            if keys[i] == keys[j] && !device {
                return Err(BusdynError::invalid(
                    format!("{} and {}", outputs[j].0, outputs[i].0),
                    outputs[i].1.display(),
                    "different files (the second would replace the first)",
                ));
            }
        }
    }
    Ok(())
}
