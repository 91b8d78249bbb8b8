//! A results folder written all or nothing.
//!
//! `hst run --out DIR` and `hst verify --out DIR` write every file into a hidden staging folder
//! beside `DIR` (`.DIR.hst-staging-PID`), made before any computing, so an unwritable `--out` is
//! found at once. When every file is written, the previous `DIR` is moved aside
//! (`.DIR.hst-old-PID`), the staging folder is renamed to `DIR` and the old one removed. So a
//! run that fails, is killed or fills the disk leaves the previous results untouched and no
//! partial set, and a second run never leaves the first one's files beside its own.
//!
//! A folder is only ever replaced when hst wrote it: it is empty, or it holds the file that every
//! run of that command writes (`summary.json` for `run`, `report.json` for `verify`). A folder
//! holding the case file or the working directory is never replaced. Leftovers of a killed run
//! (a staging folder, or a moved-aside folder whose replacement never arrived) are cleaned up or
//! restored by the next run into the same `DIR`.

use std::fmt;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Why a results folder cannot be used.
#[derive(Debug)]
pub enum OutputError {
    /// `DIR` exists and is not a folder.
    NotAFolder { path: PathBuf },
    /// `DIR` holds files hst did not write (no `marker`).
    Foreign { path: PathBuf, marker: &'static str },
    /// `DIR` contains something that must not be replaced (the case file, the working folder).
    Contains { path: PathBuf, inner: PathBuf },
    /// The file system refused.
    Io { path: PathBuf, error: std::io::Error },
}

impl fmt::Display for OutputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            OutputError::NotAFolder { path } => {
                write!(f, "{} exists and is not a folder; choose another --out", path.display())
            }
            OutputError::Foreign { path, marker } => write!(
                f,
                "{} is not empty and was not written by hst (it has no {marker}); hst replaces the \
                 whole folder, so choose another --out or empty it",
                path.display()
            ),
            OutputError::Contains { path, inner } => write!(
                f,
                "{} contains {}, and hst replaces the whole folder; choose a folder of its own for --out",
                path.display(),
                inner.display()
            ),
            OutputError::Io { path, error } => write!(f, "{}: {error}", path.display()),
        }
    }
}

impl std::error::Error for OutputError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            OutputError::Io { error, .. } => Some(error),
            _ => None,
        }
    }
}

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> OutputError + '_ {
    move |error| OutputError::Io {
        path: path.to_path_buf(),
        error,
    }
}

/// A staging folder that becomes `target` on [`Staging::commit`], or vanishes when dropped.
#[derive(Debug)]
pub struct Staging {
    target: PathBuf,
    staging: PathBuf,
    committed: bool,
}

const STAGING: &str = "hst-staging";
const OLD: &str = "hst-old";

impl Staging {
    /// Checks that `target` may be replaced (see the module's doc) and makes the staging folder
    /// beside it (creating `target`'s parents). `marker` is the file every run of the command
    /// writes; `protect` are paths that must not lie inside `target` (the case file).
    pub fn begin(target: &Path, marker: &'static str, protect: &[&Path]) -> Result<Staging, OutputError> {
        let name = target
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .filter(|n| n != "." && n != "..");
        let target = match name {
            Some(_) => target.to_path_buf(),
            // `--out .` or `--out ..`: name the folder by its absolute path.
            None => std::path::absolute(target).map_err(io_err(target))?,
        };
        let Some(name) = target.file_name().map(|n| n.to_string_lossy().into_owned()) else {
            return Err(OutputError::Contains {
                path: target.clone(),
                inner: PathBuf::from("everything"),
            });
        };
        let parent = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        std::fs::create_dir_all(&parent).map_err(io_err(&parent))?;
        recover_leftovers(&parent, &name, &target);
        if let Ok(meta) = std::fs::symlink_metadata(&target) {
            if !meta.is_dir() {
                return Err(OutputError::NotAFolder { path: target });
            }
            let absolute = std::fs::canonicalize(&target).map_err(io_err(&target))?;
            let cwd = std::env::current_dir().ok();
            for inner in protect.iter().map(|p| p.to_path_buf()).chain(cwd) {
                if let Ok(inner) = std::fs::canonicalize(&inner)
                    && inner.starts_with(&absolute)
                {
                    return Err(OutputError::Contains { path: target, inner });
                }
            }
            let mut entries = std::fs::read_dir(&target).map_err(io_err(&target))?;
            let empty = entries.next().is_none();
            if !empty && !target.join(marker).is_file() {
                return Err(OutputError::Foreign { path: target, marker });
            }
        }
        let staging = parent.join(format!(".{name}.{STAGING}-{}", std::process::id()));
        if staging.exists() {
            std::fs::remove_dir_all(&staging).map_err(io_err(&staging))?;
        }
        std::fs::create_dir(&staging).map_err(io_err(&staging))?;
        // Prove the folder is writable now, not after the computing.
        let probe = staging.join(".write-probe");
        std::fs::write(&probe, b"")
            .and_then(|()| std::fs::remove_file(&probe))
            .map_err(io_err(&staging))?;
        Ok(Staging {
            target,
            staging,
            committed: false,
        })
    }

    /// The folder results are finally in.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Writes `bytes` as `relative` (which may name sub-folders) in the staging folder.
    pub fn write(&self, relative: &str, bytes: &[u8]) -> Result<(), OutputError> {
        let path = self.staging.join(relative);
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir).map_err(io_err(dir))?;
        }
        let mut file = std::fs::File::create(&path).map_err(io_err(&path))?;
        file.write_all(bytes)
            .and_then(|()| file.sync_all())
            .map_err(io_err(&path))
    }

    /// Puts the staging folder in place of the target: the previous target is moved aside,
    /// the staging folder renamed, the previous one removed.
    pub fn commit(mut self) -> Result<(), OutputError> {
        let parent = self.staging.parent().map(Path::to_path_buf).unwrap_or_default();
        let name = self
            .target
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let old = parent.join(format!(".{name}.{OLD}-{}", std::process::id()));
        let had_previous = self.target.exists();
        if had_previous {
            if old.exists() {
                std::fs::remove_dir_all(&old).map_err(io_err(&old))?;
            }
            std::fs::rename(&self.target, &old).map_err(io_err(&self.target))?;
        }
        if let Err(error) = std::fs::rename(&self.staging, &self.target) {
            if had_previous {
                let _ = std::fs::rename(&old, &self.target);
            }
            return Err(OutputError::Io {
                path: self.target.clone(),
                error,
            });
        }
        self.committed = true;
        if had_previous {
            // The new results are in place; a failure to remove the old ones is only litter,
            // which the next run into the same folder clears.
            let _ = std::fs::remove_dir_all(&old);
        }
        Ok(())
    }
}

impl Drop for Staging {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.staging);
        }
    }
}

/// Whether the process `pid` is running (Linux: /proc; elsewhere assumed running, so nothing of
/// another live run is touched).
fn alive(pid: u32) -> bool {
    let proc = Path::new("/proc");
    if !proc.is_dir() {
        return true;
    }
    pid == std::process::id() || proc.join(pid.to_string()).exists()
}

/// Clears what a killed run into `target` left beside it: staging folders are removed; a
/// moved-aside previous folder is put back if the target is missing (killed between the two
/// renames), else removed.
fn recover_leftovers(parent: &Path, name: &str, target: &Path) {
    let Ok(entries) = std::fs::read_dir(parent) else {
        return;
    };
    let prefix = format!(".{name}.");
    for entry in entries.flatten() {
        let file_name = entry.file_name().to_string_lossy().into_owned();
        let Some(rest) = file_name.strip_prefix(&prefix) else {
            continue;
        };
        let (kind, pid) = match rest.rsplit_once('-') {
            Some((kind, pid)) => (kind, pid.parse::<u32>().ok()),
            None => continue,
        };
        let Some(pid) = pid else { continue };
        if (kind != STAGING && kind != OLD) || alive(pid) {
            continue;
        }
        let path = entry.path();
        if kind == OLD && !target.exists() {
            let _ = std::fs::rename(&path, target);
        } else {
            let _ = std::fs::remove_dir_all(&path);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("hst-dir-test-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    /// Every variant reads as a sentence; the file system's error is the source of `Io`.
    #[test]
    fn output_errors_read_as_sentences() {
        let path = PathBuf::from("results/run");
        let errors = [
            OutputError::NotAFolder { path: path.clone() },
            OutputError::Foreign {
                path: path.clone(),
                marker: "summary.json",
            },
            OutputError::Contains {
                path: path.clone(),
                inner: path.join("case.hst"),
            },
            OutputError::Io {
                path: path.clone(),
                error: std::io::Error::new(std::io::ErrorKind::PermissionDenied, "permission denied"),
            },
        ];
        for e in &errors {
            crate::error_text::assert_sentence(&e.to_string(), &format!("{e:?}"));
        }
        let source = std::error::Error::source(&errors[3]).map(ToString::to_string);
        assert_eq!(source.as_deref(), Some("permission denied"));
    }

    #[test]
    fn a_second_run_replaces_the_first_whole() {
        let root = scratch("replace");
        let out = root.join("out");
        let s = Staging::begin(&out, "summary.json", &[]).unwrap();
        s.write("summary.json", b"1").unwrap();
        s.write("a.csv", b"a").unwrap();
        s.write("figures/x.svg", b"x").unwrap();
        s.commit().unwrap();
        assert_eq!(names(&out), ["a.csv", "figures", "summary.json"]);
        let s = Staging::begin(&out, "summary.json", &[]).unwrap();
        s.write("summary.json", b"2").unwrap();
        s.write("b.csv", b"b").unwrap();
        s.commit().unwrap();
        assert_eq!(names(&out), ["b.csv", "summary.json"]);
        assert_eq!(std::fs::read(out.join("summary.json")).unwrap(), b"2");
        // Nothing left beside it.
        assert_eq!(names(&root), ["out"]);
    }

    #[test]
    fn a_run_that_fails_leaves_the_previous_results_untouched() {
        let root = scratch("fail");
        let out = root.join("out");
        let s = Staging::begin(&out, "summary.json", &[]).unwrap();
        s.write("summary.json", b"1").unwrap();
        s.commit().unwrap();
        {
            let s = Staging::begin(&out, "summary.json", &[]).unwrap();
            s.write("partial.csv", b"p").unwrap();
            // dropped without commit: the analysis failed
        }
        assert_eq!(names(&out), ["summary.json"]);
        assert_eq!(names(&root), ["out"]);
    }

    #[test]
    fn a_killed_run_is_cleaned_up_or_restored_by_the_next() {
        let root = scratch("killed");
        let out = root.join("out");
        // A staging folder of a process that no longer runs, and a moved-aside previous folder
        // whose replacement never arrived (killed between the renames). PID 0 is never a process
        // of ours, and /proc/0 does not exist.
        std::fs::create_dir_all(root.join(".out.hst-staging-0")).unwrap();
        std::fs::create_dir_all(root.join(".out.hst-old-0")).unwrap();
        std::fs::write(root.join(".out.hst-old-0/summary.json"), b"old").unwrap();
        let s = Staging::begin(&out, "summary.json", &[]).unwrap();
        assert_eq!(std::fs::read(out.join("summary.json")).unwrap(), b"old", "restored");
        drop(s);
        assert_eq!(names(&root), ["out"]);
    }

    #[test]
    fn a_folder_hst_did_not_write_is_refused() {
        let root = scratch("foreign");
        let out = root.join("mine");
        std::fs::create_dir_all(&out).unwrap();
        std::fs::write(out.join("thesis.tex"), b"precious").unwrap();
        let e = Staging::begin(&out, "summary.json", &[]).unwrap_err();
        assert!(matches!(e, OutputError::Foreign { .. }), "{e}");
        assert!(e.to_string().contains("summary.json"), "{e}");
        assert_eq!(std::fs::read(out.join("thesis.tex")).unwrap(), b"precious");
        // A file where the folder should be.
        let file = root.join("file");
        std::fs::write(&file, b"").unwrap();
        let e = Staging::begin(&file, "summary.json", &[]).unwrap_err();
        assert!(matches!(e, OutputError::NotAFolder { .. }), "{e}");
    }

    #[test]
    fn a_folder_holding_the_case_file_is_refused() {
        let root = scratch("holds");
        let out = root.join("cases");
        std::fs::create_dir_all(&out).unwrap();
        std::fs::write(out.join("summary.json"), b"{}").unwrap();
        std::fs::write(out.join("case.hst"), b"").unwrap();
        let case = out.join("case.hst");
        let e = Staging::begin(&out, "summary.json", &[case.as_path()]).unwrap_err();
        assert!(matches!(e, OutputError::Contains { .. }), "{e}");
        let e = Staging::begin(Path::new("."), "summary.json", &[]).unwrap_err();
        assert!(
            matches!(e, OutputError::Contains { .. } | OutputError::Foreign { .. }),
            "{e}"
        );
    }

    #[test]
    fn an_unwritable_folder_is_found_before_computing() {
        let root = scratch("unwritable");
        // A parent that is a file cannot hold a folder.
        let file = root.join("plain");
        std::fs::write(&file, b"").unwrap();
        let e = Staging::begin(&file.join("out"), "summary.json", &[]).unwrap_err();
        assert!(matches!(e, OutputError::Io { .. }), "{e}");
    }
}
