//! Atomic output: the one place where results reach the disk. A file is written to a temporary name beside
//! its target and renamed; a set of files is staged in a temporary directory beside the output directory and
//! moved in only once every file exists, so a failed run never leaves half-written or partial output.
use super::error::IoError;
use std::path::{Path, PathBuf};

/// Writes `bytes` to `path` through a temporary file in the same directory and a rename, creating the
/// directory.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), IoError> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).map_err(|e| IoError::file(dir, e))?;
    let name = path.file_name().and_then(|s| s.to_str()).unwrap_or("out");
    let tmp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
    std::fs::write(&tmp, bytes).map_err(|e| IoError::file(&tmp, e))?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        IoError::file(path, e)
    })
}

/// Writes `files` (name relative to `dir`, which may contain `/`; contents) into `dir`, each atomically.
/// Called only after every result is computed. Returns the paths written.
pub fn write_outputs(dir: &Path, files: &[(String, Vec<u8>)]) -> Result<Vec<PathBuf>, IoError> {
    std::fs::create_dir_all(dir).map_err(|e| IoError::file(dir, e))?;
    let mut written = Vec::with_capacity(files.len());
    for (name, bytes) in files {
        let path = dir.join(name);
        write_atomic(&path, bytes)?;
        written.push(path);
    }
    Ok(written)
}

/// Writes `files` (name relative to `out`; contents) into a fresh [`Staging`] directory beside `out`, then moves
/// them into `out` (created only now), so a failed run leaves no partial output. Returns the paths written.
pub fn publish_staged(out: &Path, files: &[(String, Vec<u8>)]) -> Result<Vec<PathBuf>, IoError> {
    let stage = Staging::new(out)?;
    for (name, bytes) in files {
        stage.write(name, bytes)?;
    }
    let names: Vec<&str> = files.iter().map(|(n, _)| n.as_str()).collect();
    stage.publish(&names)
}

/// A temporary directory beside an output directory: a run writes there (directly, or through tools it
/// starts), then [`Staging::publish`] moves the named files into the output directory, created only then.
/// Dropping it removes the temporary directory and whatever was left in it.
#[derive(Debug)]
pub struct Staging {
    out: PathBuf,
    dir: PathBuf,
}

impl Staging {
    /// A fresh staging directory `.<name of out>.tmp-<pid>-<k>` in the parent of `out` (`k` counts the stagings
    /// of this process).
    pub fn new(out: &Path) -> Result<Self, IoError> {
        static COUNT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
        let k = COUNT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let parent = out
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        let name = out.file_name().and_then(|s| s.to_str()).unwrap_or("out");
        let dir = parent.join(format!(".{name}.tmp-{}-{k}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).map_err(|e| IoError::file(&dir, e))?;
        Ok(Self {
            out: out.to_path_buf(),
            dir,
        })
    }

    /// The staging directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The staged path of `name`.
    pub fn path(&self, name: &str) -> PathBuf {
        self.dir.join(name)
    }

    /// Writes `bytes` as the staged file `name` (subdirectories created).
    pub fn write(&self, name: &str, bytes: &[u8]) -> Result<PathBuf, IoError> {
        let path = self.path(name);
        if let Some(d) = path.parent() {
            std::fs::create_dir_all(d).map_err(|e| IoError::file(d, e))?;
        }
        std::fs::write(&path, bytes).map_err(|e| IoError::file(&path, e))?;
        Ok(path)
    }

    /// Moves the staged files `names` into the output directory (created now, with any subdirectory a name
    /// has); returns their new paths. The staging directory is removed.
    pub fn publish<S: AsRef<str>>(self, names: &[S]) -> Result<Vec<PathBuf>, IoError> {
        for n in names {
            let p = self.path(n.as_ref());
            if !p.exists() {
                return Err(IoError::file(
                    p,
                    std::io::Error::new(std::io::ErrorKind::NotFound, "staged file missing"),
                ));
            }
        }
        let mut moved = Vec::with_capacity(names.len());
        for n in names {
            let dst = self.out.join(n.as_ref());
            let d = dst.parent().unwrap_or(&self.out);
            std::fs::create_dir_all(d).map_err(|e| IoError::file(d, e))?;
            std::fs::rename(self.path(n.as_ref()), &dst).map_err(|e| IoError::file(&dst, e))?;
            moved.push(dst);
        }
        Ok(moved)
    }
}

impl Drop for Staging {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn staged_files_appear_only_when_published() {
        let root = tempfile::tempdir().unwrap();
        let out = root.path().join("result");
        let stage = Staging::new(&out).unwrap();
        stage.write("a.txt", b"a").unwrap();
        stage.write("sub/b.txt", b"b").unwrap();
        assert!(!out.exists());
        // a name that was never staged: nothing is moved
        let missing = Staging::new(&out).unwrap();
        assert!(missing.publish(&["nope.txt"]).is_err());
        assert!(!out.exists());
        let dir = stage.dir().to_path_buf();
        let moved = stage.publish(&["a.txt", "sub/b.txt"]).unwrap();
        assert_eq!(moved, vec![out.join("a.txt"), out.join("sub/b.txt")]);
        assert_eq!(std::fs::read(out.join("sub/b.txt")).unwrap(), b"b");
        assert!(!dir.exists(), "the staging directory is removed");
    }

    #[test]
    fn atomic_writes_leave_no_temporary_file() {
        let root = tempfile::tempdir().unwrap();
        let files = vec![
            ("x.csv".to_string(), b"1\n".to_vec()),
            ("d/y.svg".to_string(), b"<svg/>".to_vec()),
        ];
        let written = write_outputs(&root.path().join("o"), &files).unwrap();
        assert_eq!(std::fs::read(&written[1]).unwrap(), b"<svg/>");
        let names: Vec<_> = std::fs::read_dir(root.path().join("o"))
            .unwrap()
            .flatten()
            .map(|e| e.file_name())
            .collect();
        assert_eq!(names.len(), 2, "{names:?}");
    }
}
