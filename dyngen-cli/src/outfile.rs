//! Output files that never clobber an input and never leave a half-written file behind.
//!
//! [`check_outputs`] refuses an output path that names an input file or another output
//! (compared as canonical paths, symbolic links resolved even when they dangle, and on Unix
//! also as the same device and inode, so a hard link or a symbolic link to the input is caught
//! too). [`AtomicFile`] writes to a fresh temporary
//! file in the target's directory and renames it over the target only when everything has
//! been written ([`AtomicFile::commit`]); dropped before that, it removes the temporary file,
//! so an existing target is left untouched by a failed run. A target that exists and is not a
//! regular file (`/dev/null`, `/dev/stdout`, a FIFO) is written directly instead. A target
//! that is a symbolic link is written through: its target (followed along a chain of links,
//! dangling or not) is replaced, atomically in its own directory, and the link stays.

use crate::text::clip_path;
use dyngen::{Error, Result};
use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// The error for a file that cannot be written: `PATH: cannot write file: REASON`.
pub fn write_error(path: &Path, e: &dyn std::fmt::Display) -> Error {
    Error::Write {
        path: clip_path(path),
        source: std::io::Error::other(e.to_string()),
    }
}

/// The most symbolic links followed from one path (Linux's own bound on a path's links).
pub const MAX_LINKS: usize = 40;

/// `path` with its symbolic links followed, dangling ones included: while the path names a
/// link, its target (relative to the link's directory). A chain longer than [`MAX_LINKS`]
/// (a loop) is an error.
fn follow_links(path: &Path) -> std::io::Result<PathBuf> {
    let mut p = path.to_path_buf();
    for _ in 0..MAX_LINKS {
        match std::fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => {
                let to = std::fs::read_link(&p)?;
                p = match p.parent() {
                    Some(dir) if to.is_relative() => dir.join(to),
                    _ => to,
                };
            }
            _ => return Ok(p),
        }
    }
    Err(std::io::Error::other(format!(
        "more than {MAX_LINKS} symbolic links in a chain (a loop?)"
    )))
}

/// `path` made absolute with symbolic links resolved, dangling ones included: the file
/// itself when it exists, else its (existing) directory joined with the file name, after
/// following the links the path names ([`follow_links`]).
fn resolved(path: &Path) -> std::io::Result<PathBuf> {
    let path = follow_links(path)?;
    if let Ok(p) = path.canonicalize() {
        return Ok(p);
    }
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    Ok(match (dir.canonicalize(), path.file_name()) {
        (Ok(d), Some(name)) => d.join(name),
        _ => path,
    })
}

#[cfg(unix)]
fn same_inode(a: &Path, b: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (std::fs::metadata(a), std::fs::metadata(b)) {
        (Ok(x), Ok(y)) => x.dev() == y.dev() && x.ino() == y.ino(),
        _ => false,
    }
}

#[cfg(not(unix))]
fn same_inode(_: &Path, _: &Path) -> bool {
    false
}

/// Is the file at `path` a special file (device, FIFO, socket) that is written in place?
fn is_special(path: &Path) -> bool {
    std::fs::metadata(path).is_ok_and(|m| !m.is_file() && !m.is_dir())
}

/// Are `a` and `b` (resolved already, or as given where they could not be) one file?
fn same_file(a: (&Path, &Path), b: (&Path, &Path)) -> bool {
    // Special files (/dev/null, /dev/stdout) may be named twice: nothing is overwritten.
    if is_special(a.0) || is_special(b.0) {
        return false;
    }
    a.1 == b.1 || same_inode(a.0, b.0)
}

/// Refuses output paths that are an input or another output.
///
/// `inputs` are the files read (their paths as given); `outputs` pairs each output path
/// with the option that names it (`-o`, `--csv`, …). Paths are compared with their symbolic
/// links resolved, dangling ones and chains of links included, and as device and inode.
///
/// # Errors
/// [`Error::Request`] naming the path and what it clashes with, or an output whose chain of
/// links does not end ([`MAX_LINKS`]).
pub fn check_outputs(inputs: &[&Path], outputs: &[(&str, &Path)]) -> Result<()> {
    // An input that cannot be resolved is compared as given (reading it will say why).
    let inputs: Vec<(&Path, PathBuf)> = inputs
        .iter()
        .map(|p| (*p, resolved(p).unwrap_or_else(|_| p.to_path_buf())))
        .collect();
    let mut seen: Vec<(&str, &Path, PathBuf)> = Vec::new();
    for (opt, out) in outputs {
        let real = resolved(out).map_err(|e| write_error(out, &e))?;
        for (input, input_real) in &inputs {
            if same_file((out, &real), (input, input_real)) {
                return Err(Error::Request(format!(
                    "{}: the output of `{opt}` is the input file {}; refusing to overwrite \
                     it (choose another output path)",
                    clip_path(out),
                    clip_path(input)
                )));
            }
        }
        for (opt2, out2, real2) in &seen {
            if same_file((out, &real), (out2, real2)) {
                return Err(Error::Request(format!(
                    "{}: `{opt2}` and `{opt}` name the same file; give each output its own path",
                    clip_path(out)
                )));
            }
        }
        seen.push((opt, out, real));
    }
    Ok(())
}

/// A file being written: a temporary file next to the target, renamed over it by
/// [`AtomicFile::commit`] and removed if dropped before.
#[derive(Debug)]
pub struct AtomicFile {
    target: PathBuf,
    /// The temporary file, or `None` when the target is written in place.
    tmp: Option<PathBuf>,
    file: Option<File>,
}

static COUNTER: AtomicU64 = AtomicU64::new(0);

impl AtomicFile {
    /// Creates the temporary file for `target` (in `target`'s directory, so that the final
    /// rename stays on one file system).
    ///
    /// # Errors
    /// [`Error::Write`] (`PATH: cannot write file: …`) when the directory does not exist or
    /// is not writable, or the target is a directory.
    pub fn create(target: &Path) -> Result<AtomicFile> {
        let fail = |e: &dyn std::fmt::Display| write_error(target, e);
        if target.is_dir() {
            return Err(fail(&"it is a directory"));
        }
        if is_special(target) {
            let file = std::fs::OpenOptions::new()
                .write(true)
                .truncate(true)
                .open(target)
                .map_err(|e| fail(&e))?;
            return Ok(AtomicFile {
                target: target.to_path_buf(),
                tmp: None,
                file: Some(file),
            });
        }
        // Write through a symbolic link (or a chain of them, dangling or not) to the file
        // it points to, as the shell's redirection does: the link itself stays.
        let real = match std::fs::symlink_metadata(target) {
            Ok(m) if m.file_type().is_symlink() => resolved(target).map_err(|e| fail(&e))?,
            _ => target.to_path_buf(),
        };
        let dir = match real.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let name = real
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "out".to_string());
        let old_perms = std::fs::metadata(&real).ok().map(|m| m.permissions());
        loop {
            let k = COUNTER.fetch_add(1, Ordering::Relaxed);
            let tmp = dir.join(format!(".{name}.{}.{k}.tmp", std::process::id()));
            match std::fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(&tmp)
            {
                Ok(file) => {
                    if let Some(p) = old_perms {
                        let _ = file.set_permissions(p);
                    }
                    return Ok(AtomicFile {
                        target: real,
                        tmp: Some(tmp),
                        file: Some(file),
                    });
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists && k < 1_000_000 => {}
                Err(e) => return Err(fail(&e)),
            }
        }
    }

    /// The path being written (the temporary file, or the target when written in place).
    pub fn path(&self) -> &Path {
        self.tmp.as_deref().unwrap_or(&self.target)
    }

    /// The open file to write to.
    pub fn file(&mut self) -> &mut File {
        self.file.as_mut().expect("open until committed")
    }

    /// Flushes the file to disk and renames it over the target.
    ///
    /// # Errors
    /// [`Error::Write`] (`PATH: cannot write file: …`) naming the target.
    pub fn commit(mut self) -> Result<()> {
        let fail = |e: &dyn std::fmt::Display| write_error(&self.target, e);
        if let Some(mut f) = self.file.take() {
            f.flush().map_err(|e| fail(&e))?;
            if self.tmp.is_some() {
                f.sync_all().map_err(|e| fail(&e))?;
            }
        }
        if let Some(tmp) = self.tmp.take() {
            if let Err(e) = std::fs::rename(&tmp, &self.target) {
                let _ = std::fs::remove_file(&tmp);
                return Err(fail(&e));
            }
        }
        Ok(())
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        self.file.take();
        if let Some(tmp) = self.tmp.take() {
            let _ = std::fs::remove_file(tmp);
        }
    }
}

/// Writes `bytes` to `target` through an [`AtomicFile`].
///
/// # Errors
/// As [`AtomicFile::create`] and [`AtomicFile::commit`], and for a failed write.
pub fn write_atomic(target: &Path, bytes: &[u8]) -> Result<()> {
    let mut f = AtomicFile::create(target)?;
    f.file()
        .write_all(bytes)
        .map_err(|e| write_error(target, &e))?;
    f.commit()
}
