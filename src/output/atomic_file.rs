//! Atomic file replacement: write to a temporary file beside the target, then rename over it, so that an
//! interrupted or failed write never leaves a truncated file and never clobbers the previous one.

use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Temporary files being written now, so that an abort (a second Ctrl-C) can remove them.
static PENDING: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Removes every temporary file a write in progress has created (for a process about to exit abruptly).
pub fn remove_pending_temporaries() {
    if let Ok(pending) = PENDING.lock() {
        for path in pending.iter() {
            let _ = std::fs::remove_file(path);
        }
    }
}

/// Registers a temporary while it exists and removes it on drop unless it was renamed into place, so an
/// error or a panic (unwinding) in the middle of a write leaves nothing behind.
struct TemporaryGuard {
    path: PathBuf,
    renamed: bool,
}

impl TemporaryGuard {
    fn new(path: PathBuf) -> Self {
        if let Ok(mut pending) = PENDING.lock() {
            pending.push(path.clone());
        }
        Self {
            path,
            renamed: false,
        }
    }
}

impl Drop for TemporaryGuard {
    fn drop(&mut self) {
        if !self.renamed {
            let _ = std::fs::remove_file(&self.path);
        }
        if let Ok(mut pending) = PENDING.lock() {
            pending.retain(|p| p != &self.path);
        }
    }
}

/// The temporary path used while writing `target`: a hidden sibling in the same directory (so the final
/// rename stays on one file system).
#[must_use]
pub fn temporary_path(target: &Path) -> PathBuf {
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "output".to_owned());
    let temporary = format!(".{name}.tmp-{}", std::process::id());
    match target.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent.join(temporary),
        _ => PathBuf::from(temporary),
    }
}

/// Writes `target` through `write`, which receives a buffered temporary file. On success the temporary is
/// flushed, synced and renamed over `target`; on any error it is removed and `target` is left untouched.
///
/// A target that exists and is not a regular file (`/dev/null`, a named pipe, a terminal) is written in
/// place instead: renaming over it would replace the device node itself with a regular file.
pub fn write_atomically<E: From<io::Error>>(
    target: &Path,
    write: impl FnOnce(&mut BufWriter<File>) -> Result<(), E>,
) -> Result<(), E> {
    if let Ok(metadata) = std::fs::metadata(target)
        && !metadata.is_file()
        && !metadata.is_dir()
    {
        let file = std::fs::OpenOptions::new().write(true).open(target)?;
        let mut writer = BufWriter::new(file);
        write(&mut writer)?;
        writer.flush()?;
        return Ok(());
    }
    let mut guard = TemporaryGuard::new(temporary_path(target));
    let file = File::create(&guard.path)?;
    let mut writer = BufWriter::new(file);
    write(&mut writer)?;
    writer.flush()?;
    let file = writer.into_inner().map_err(|e| e.into_error())?;
    file.sync_all()?;
    drop(file);
    std::fs::rename(&guard.path, target)?;
    guard.renamed = true;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn failed_write_keeps_the_previous_file_and_leaves_no_temporary() {
        let temporary = tempfile::Builder::new()
            .prefix("prism-atomic-")
            .tempdir()
            .expect("temp dir");
        let directory = temporary.path();
        let target = directory.join("image.bin");
        std::fs::write(&target, b"previous").expect("seed file");
        let result: Result<(), io::Error> = write_atomically(&target, |w| {
            w.write_all(b"partial")?;
            Err(io::Error::other("interrupted"))
        });
        assert!(result.is_err());
        assert_eq!(std::fs::read(&target).expect("still there"), b"previous");
        assert!(!temporary_path(&target).exists());
        write_atomically::<io::Error>(&target, |w| w.write_all(b"new")).expect("write");
        assert_eq!(std::fs::read(&target).expect("replaced"), b"new");
        // A panic in the middle of a write (unwinding) removes the temporary too.
        let panicked = std::panic::catch_unwind(|| {
            let _ = write_atomically::<io::Error>(&target, |w| {
                w.write_all(b"half")?;
                panic!("encoder failure");
            });
        });
        assert!(panicked.is_err());
        assert!(!temporary_path(&target).exists());
        assert_eq!(std::fs::read(&target).expect("kept"), b"new");
    }

    #[cfg(unix)]
    #[test]
    fn a_device_target_is_written_in_place_not_replaced() {
        use std::os::unix::fs::FileTypeExt;
        let null = Path::new("/dev/null");
        let is_device =
            |p: &Path| std::fs::metadata(p).is_ok_and(|m| m.file_type().is_char_device());
        if !is_device(null) {
            return; // nothing to protect on a machine whose /dev/null is not a device
        }
        write_atomically::<io::Error>(null, |w| w.write_all(b"discarded"))
            .expect("write to /dev/null");
        assert!(is_device(null), "/dev/null must stay a character device");
        assert!(!temporary_path(null).exists());
    }
}
