//! Helpers shared by the tests of the `sphwave` command: the binary, temporary folders, the
//! default case and edits of case text. (Each test file uses some of them.)

#![allow(dead_code)]

pub mod alloc;
pub mod default_tank_c2;
pub mod threads;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The `sphwave` binary cargo built for the tests.
pub const BIN: &str = env!("CARGO_BIN_EXE_sphwave");
/// The crate's root folder (for `cases/`).
pub const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// A fresh (removed, not created) folder `sphwave-<tag>-<pid>-<name>` in the temporary
/// directory.
pub fn tmp_path(tag: &str, name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sphwave-{tag}-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// Runs `sphwave ARGS` to completion.
pub fn sphwave(args: &[&str]) -> Output {
    Command::new(BIN)
        .args(args)
        .output()
        .expect("the sphwave binary runs")
}

/// A run's standard error as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The text of `cases/default.toml`.
pub fn default_case() -> String {
    std::fs::read_to_string(Path::new(ROOT).join("cases/default.toml")).unwrap()
}

/// `text` with `key = value` set in `[section]` (`""` for the top level): the existing line is
/// replaced, or the key is added under the header (and the header at the end if missing).
pub fn set(text: &str, section: &str, key: &str, value: &str) -> String {
    let mut out = Vec::new();
    let mut current = String::new();
    let mut done = false;
    for line in text.lines() {
        let t = line.trim();
        if t.starts_with('[') {
            if !done && current == section && !section.is_empty() {
                out.push(format!("{key} = {value}"));
                done = true;
            }
            current = t.trim_matches(|c| c == '[' || c == ']').to_string();
            if section.is_empty() && !done {
                out.push(format!("{key} = {value}"));
                done = true;
            }
        }
        let is_key = t
            .split('=')
            .next()
            .is_some_and(|k| k.trim() == key && t.contains('='));
        if !done && current == section && is_key && !t.starts_with('[') {
            out.push(format!("{key} = {value}"));
            done = true;
            continue;
        }
        out.push(line.to_string());
    }
    if !done && current == section && !section.is_empty() {
        // The section is the last one in the file.
        out.push(format!("{key} = {value}"));
    } else if !done {
        out.push(format!("[{section}]\n{key} = {value}"));
    }
    out.join("\n") + "\n"
}

/// Writes `text` as `dir/case.toml` (creating `dir`) and returns its path.
pub fn write_case(dir: &Path, text: &str) -> PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    let p = dir.join("case.toml");
    std::fs::write(&p, text).unwrap();
    p
}
