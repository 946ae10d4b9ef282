//! The output folder. Every file is written atomically: into a temporary file in the same
//! folder (`.<stem>.sphwave-tmp-<pid>.<ext>`), flushed and synced to disk, then renamed over
//! its final name (and the folder synced), so a file under its final name is always complete
//! and an interrupted run leaves the previous version, never half a file. A folder that holds
//! a previous run's files is refused unless `--force` is given.

use crate::error::CliError;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// What marks a temporary file of this command (followed by the process id).
pub const TMP_TAG: &str = ".sphwave-tmp-";

/// The names a run, a study or a calibration writes at the top of its folder: any of them
/// there means a previous run's files.
const OUTPUTS: &[&str] = &[
    "summary.json",
    "gauges.csv",
    "analysis.csv",
    "study.csv",
    "speed_error.png",
    "checkpoint.bin",
    "vtk",
    "plots",
    "calibration",
];

/// The output folder: created only once the case is valid (so a case error leaves nothing).
pub struct OutDir {
    /// Root folder.
    pub root: PathBuf,
    /// Files written, in order.
    pub files: Vec<PathBuf>,
    /// Folders this command created (outermost first), removed again if left empty.
    created: Vec<PathBuf>,
    /// With `--force`: the files the previous run in this folder listed in its summary.
    previous: Vec<PathBuf>,
}

fn io_err(path: &Path, e: impl std::fmt::Display) -> CliError {
    CliError::Io(format!("{}: {e}", path.display()))
}

/// The temporary file for `path`: hidden, in the same folder, with the same extension (the
/// PNG encoder picks the format from it).
fn temp_for(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let (stem, ext) = match name.rfind('.') {
        Some(i) if i > 0 => name.split_at(i),
        _ => (name.as_str(), ""),
    };
    path.with_file_name(format!(".{stem}{TMP_TAG}{}{ext}", std::process::id()))
}

/// Syncs the written temporary file `tmp`, renames it onto `path` and syncs the folder.
fn commit(tmp: &Path, path: &Path) -> std::io::Result<()> {
    File::open(tmp)?.sync_all()?;
    std::fs::rename(tmp, path)?;
    if let Some(dir) = path.parent() {
        // Makes the rename itself durable; not every file system lets a folder be synced.
        if let Ok(d) = File::open(if dir.as_os_str().is_empty() {
            Path::new(".")
        } else {
            dir
        }) {
            let _ = d.sync_all();
        }
    }
    Ok(())
}

/// Temporary files of this command under `dir` (a killed run can leave them), recursively.
fn temp_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    for e in rd.flatten() {
        let p = e.path();
        match e.file_type() {
            Ok(t) if t.is_dir() => temp_files(&p, out),
            Ok(t) if t.is_file() && e.file_name().to_string_lossy().contains(TMP_TAG) => {
                out.push(p)
            }
            _ => {}
        }
    }
}

/// The previous run's outputs at the top of `dir` (and in its sub-folders for a study), as
/// names to show.
fn previous_outputs(dir: &Path) -> Vec<String> {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut found = Vec::new();
    for e in rd.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        let is_dir = e.file_type().is_ok_and(|t| t.is_dir());
        if OUTPUTS.contains(&name.as_str()) {
            found.push(if is_dir { format!("{name}/") } else { name });
        } else if is_dir
            && ["summary.json", "gauges.csv"]
                .iter()
                .any(|f| e.path().join(f).is_file())
        {
            found.push(format!("{name}/"));
        } else if name.contains(TMP_TAG) {
            found.push(name);
        }
    }
    found.sort();
    found
}

impl OutDir {
    /// An output folder at `root` (not created yet).
    pub fn new(root: impl Into<PathBuf>) -> Self {
        Self {
            root: root.into(),
            files: Vec::new(),
            created: Vec::new(),
            previous: Vec::new(),
        }
    }

    /// Before any work: refuses a folder that holds a previous run's files unless `force`,
    /// then creates the folder and checks that a file can be written in it (exit code 2
    /// otherwise). With `force`, removes temporary files a killed run left and remembers the
    /// previous run's file list, for [`OutDir::finish`].
    pub fn prepare(&mut self, force: bool) -> Result<(), CliError> {
        let root = self.root.clone();
        if root.exists() && !root.is_dir() {
            return Err(CliError::Usage(format!(
                "--out {}: exists and is not a folder",
                root.display()
            )));
        }
        let found = previous_outputs(&root);
        if !found.is_empty() {
            if !force {
                return Err(CliError::Usage(format!(
                    "--out {}: the folder holds a previous run's files ({}); choose another \
                     folder with --out, or pass --force to replace them",
                    root.display(),
                    found.join(", ")
                )));
            }
            let mut tmp = Vec::new();
            temp_files(&root, &mut tmp);
            for t in tmp {
                std::fs::remove_file(&t).map_err(|e| io_err(&t, e))?;
            }
            self.previous = std::fs::read_to_string(root.join("summary.json"))
                .ok()
                .and_then(|s| serde_json::from_str::<serde_json::Value>(&s).ok())
                .and_then(|v| {
                    v.get("files").and_then(|f| f.as_array()).map(|a| {
                        a.iter()
                            .filter_map(|x| x.as_str().map(PathBuf::from))
                            .collect()
                    })
                })
                .unwrap_or_default();
        }
        self.mkdirs(&root).map_err(|e| {
            CliError::Usage(format!("--out {}: cannot create it: {e}", root.display()))
        })?;
        let probe = root.join(format!("{TMP_TAG}probe-{}", std::process::id()));
        let written = File::create(&probe)
            .and_then(|mut f| f.write_all(b"sphwave").and_then(|_| f.sync_all()));
        let _ = std::fs::remove_file(&probe);
        if let Err(e) = written {
            self.abandon();
            return Err(CliError::Usage(format!(
                "--out {}: not writable: {e}",
                root.display()
            )));
        }
        Ok(())
    }

    /// For `resume`: the folder of the run to continue. Removes the temporary files a killed
    /// run left and takes the files that the previous summary lists (and that are there) as
    /// this run's, so that its snapshots stay listed; a file written again is listed once.
    pub fn prepare_resume(&mut self) -> Result<(), CliError> {
        let root = self.root.clone();
        if !root.is_dir() {
            return Err(CliError::Usage(format!(
                "{}: not a folder of a run to resume",
                root.display()
            )));
        }
        let mut tmp = Vec::new();
        temp_files(&root, &mut tmp);
        for t in tmp {
            std::fs::remove_file(&t).map_err(|e| io_err(&t, e))?;
        }
        self.files = std::fs::read_to_string(root.join("summary.json"))
            .ok()
            .and_then(|s| serde_json::from_str::<serde_json::Value>(&s).ok())
            .and_then(|v| {
                v.get("files").and_then(|f| f.as_array()).map(|a| {
                    a.iter()
                        .filter_map(|x| x.as_str().map(PathBuf::from))
                        .filter(|p| p.is_file() && !p.ends_with("summary.json"))
                        .collect()
                })
            })
            .unwrap_or_default();
        Ok(())
    }

    /// Creates `dir` and its missing parents, remembering the ones created.
    fn mkdirs(&mut self, dir: &Path) -> std::io::Result<()> {
        let mut missing = Vec::new();
        let mut d = Some(dir);
        while let Some(x) = d.filter(|x| !x.as_os_str().is_empty() && !x.exists()) {
            missing.push(x.to_path_buf());
            d = x.parent();
        }
        std::fs::create_dir_all(dir)?;
        self.created.extend(missing.into_iter().rev());
        Ok(())
    }

    /// Removes the folders this command created if nothing was written in them (after an
    /// error that stopped the run before its first file).
    pub fn abandon(&self) {
        for d in self.created.iter().rev() {
            let _ = std::fs::remove_dir(d);
        }
    }

    /// After the run (with `--force`): removes the files the previous run listed that this one
    /// did not write again (e.g. the snapshots of a longer run), within the folder only.
    pub fn finish(&self) {
        for p in &self.previous {
            if p.starts_with(&self.root) && !self.files.contains(p) && p.is_file() {
                let _ = std::fs::remove_file(p);
            }
        }
    }

    /// The final path `root/rel` (its folder created) and its temporary file.
    fn paths(&mut self, rel: &str) -> Result<(PathBuf, PathBuf), CliError> {
        let path = self.root.join(rel);
        if let Some(d) = path.parent() {
            self.mkdirs(d).map_err(|e| io_err(d, e))?;
        }
        let tmp = temp_for(&path);
        Ok((path, tmp))
    }

    /// Writes `root/rel` atomically with `write`, and records it.
    pub fn write(
        &mut self,
        rel: &str,
        write: impl FnOnce(&mut BufWriter<File>) -> Result<(), CliError>,
    ) -> Result<(), CliError> {
        let (path, tmp) = self.paths(rel)?;
        let r = File::create(&tmp)
            .map_err(|e| io_err(&tmp, e))
            .and_then(|f| {
                let mut w = BufWriter::new(f);
                write(&mut w)?;
                let f = w.into_inner().map_err(|e| io_err(&tmp, e.error()))?;
                f.sync_all().map_err(|e| io_err(&tmp, e))
            })
            .and_then(|_| commit(&tmp, &path).map_err(|e| io_err(&path, e)));
        self.finish_write(r, tmp, path)
    }

    /// Writes `root/rel` atomically by `draw`, which writes the file at the path it is given
    /// (a temporary file with the same extension: for the PNG encoder), and records it.
    pub fn write_at(
        &mut self,
        rel: &str,
        draw: impl FnOnce(&Path) -> Result<(), CliError>,
    ) -> Result<(), CliError> {
        let (path, tmp) = self.paths(rel)?;
        let r = draw(&tmp).and_then(|_| commit(&tmp, &path).map_err(|e| io_err(&path, e)));
        self.finish_write(r, tmp, path)
    }

    fn finish_write(
        &mut self,
        r: Result<(), CliError>,
        tmp: PathBuf,
        path: PathBuf,
    ) -> Result<(), CliError> {
        match r {
            Ok(()) => {
                if !self.files.contains(&path) {
                    self.files.push(path);
                }
                Ok(())
            }
            Err(e) => {
                let _ = std::fs::remove_file(&tmp);
                Err(e)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn temporary_names_keep_the_folder_and_the_extension() {
        let t = temp_for(Path::new("out/plots/elevation.png"));
        assert_eq!(t.parent(), Some(Path::new("out/plots")));
        let name = t.file_name().unwrap().to_string_lossy().into_owned();
        assert!(name.starts_with(".elevation.sphwave-tmp-"), "{name}");
        assert!(name.ends_with(".png"), "{name}");
        let t = temp_for(Path::new("out/checkpoint"));
        assert!(
            t.to_string_lossy()
                .ends_with(&std::process::id().to_string())
        );
    }

    #[test]
    fn a_failed_write_leaves_neither_the_file_nor_a_temporary() {
        let root = std::env::temp_dir().join(format!("sphwave-outdir-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&root);
        let mut out = OutDir::new(&root);
        out.prepare(false).unwrap();
        out.write("gauges.csv", |w| Ok(writeln!(w, "x")?)).unwrap();
        let r = out.write("sub/b.csv", |w| {
            writeln!(w, "half")?;
            Err(CliError::Io("disk full".into()))
        });
        assert!(r.is_err());
        assert!(!root.join("sub/b.csv").exists());
        let mut tmp = Vec::new();
        temp_files(&root, &mut tmp);
        assert!(tmp.is_empty(), "{tmp:?}");
        assert_eq!(out.files, vec![root.join("gauges.csv")]);
        assert_eq!(
            std::fs::read_to_string(root.join("gauges.csv")).unwrap(),
            "x\n"
        );
        // The folder now holds a run's file: refused without force.
        assert!(matches!(
            OutDir::new(&root).prepare(false),
            Err(CliError::Usage(_))
        ));
        OutDir::new(&root).prepare(true).unwrap();
        let _ = std::fs::remove_dir_all(&root);
    }
}
