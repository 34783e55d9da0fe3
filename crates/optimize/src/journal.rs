//! The records of an optimisation directory that make it resumable: `optimize.json` (the
//! [`Manifest`]: the command's scene, overrides, keys, objectives, constraints, engine and
//! seed) and `evaluations.jsonl`, one line per evaluation in the sweep crate's `cases.jsonl`
//! format (`CaseRow::to_json_line`: numbers as text, read back bit for bit), appended and
//! synced after each batch.
//!
//! Rerunning the same command (any `--budget`) reads the journal, and the search, being
//! deterministic, asks for the same points again: those found in the journal (by the bits of
//! their key values) are not run again. A truncated last line (a killed run) is dropped.

use crate::error::OptimizeError;
use crate::spec::{Constraint, Objective};
use sandhopper_sweep::CaseRow;
use serde::{Deserialize, Serialize};
use std::io::Write;
use std::path::{Path, PathBuf};

pub const MANIFEST_FILE: &str = "optimize.json";
pub const JOURNAL_FILE: &str = "evaluations.jsonl";
pub const MANIFEST_FORMAT: &str = "sandhopper-optimize/1";

/// What an optimisation directory was made by.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    pub format: String,
    /// The scene path as given when the journal started (not compared when both manifests
    /// carry a digest: the same scene may be reached by another spelling of its path).
    pub scene: String,
    /// What the scene is (`sandhopper_sweep::digest`: its values and the files it names, with
    /// the `--set`s applied); absent in a journal written without it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scene_digest: Option<String>,
    pub sets: Vec<String>,
    /// `KEY=LO:HI`, as parsed.
    pub params: Vec<(String, f64, f64)>,
    pub objectives: Vec<Objective>,
    pub constraints: Vec<Constraint>,
    pub engine: String,
    pub seed: u64,
}

fn io(what: &'static str, path: &Path, e: impl std::fmt::Display) -> OptimizeError {
    OptimizeError::Output {
        what,
        path: path.to_path_buf(),
        reason: e.to_string(),
    }
}

/// An open journal: the rows read back, and the file to append to.
#[derive(Debug)]
pub struct Journal {
    pub path: PathBuf,
    pub rows: Vec<CaseRow>,
    file: std::fs::File,
}

impl Journal {
    /// Open (or start) the journal in `dir` for `manifest`; a directory of another command
    /// is refused, naming what differs.
    pub fn open(dir: &Path, manifest: &Manifest) -> Result<Journal, OptimizeError> {
        std::fs::create_dir_all(dir).map_err(|e| io("--out", dir, e))?;
        let mpath = dir.join(MANIFEST_FILE);
        match std::fs::read_to_string(&mpath) {
            Ok(text) => {
                let old: Manifest =
                    serde_json::from_str(&text).map_err(|e| OptimizeError::Corrupt {
                        path: mpath.clone(),
                        line: e.line(),
                        reason: e.to_string(),
                    })?;
                // Keyed on the scene's content where both have it, not on its path's spelling.
                let keyed = |m: &Manifest| {
                    let mut m = m.clone();
                    if old.scene_digest.is_some() && manifest.scene_digest.is_some() {
                        m.scene = String::new();
                    }
                    m
                };
                if keyed(&old) != keyed(manifest) {
                    let a = serde_json::to_value(keyed(&old)).unwrap_or_default();
                    let b = serde_json::to_value(keyed(manifest)).unwrap_or_default();
                    let fields: Vec<String> = [
                        "format",
                        "scene",
                        "scene_digest",
                        "sets",
                        "params",
                        "objectives",
                        "constraints",
                        "engine",
                        "seed",
                    ]
                    .iter()
                    .filter(|f| a.get(**f) != b.get(**f))
                    .map(|f| match *f {
                        "scene_digest" => format!(
                            "the scene's content (`{}` as the journal started, now `{}`: a value in it, the --set values, or a mesh or heightfield it names)",
                            old.scene, manifest.scene
                        ),
                        other => other.to_string(),
                    })
                    .collect();
                    return Err(OptimizeError::Resume {
                        dir: dir.to_path_buf(),
                        reason: format!(
                            "holds another optimisation (it differs in: {}); rerun its own command to resume it, or use another --out",
                            fields.join(", ")
                        ),
                    });
                }
            }
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                let json =
                    serde_json::to_string_pretty(manifest).map_err(|e| io("--out", &mpath, e))?;
                sandhopper_sim::output::write_atomic(&mpath, format!("{json}\n").as_bytes())
                    .map_err(|e| io("--out", &mpath, e))?;
            }
            Err(e) => return Err(io("--out", &mpath, e)),
        }
        let path = dir.join(JOURNAL_FILE);
        let mut rows = Vec::new();
        let mut keep = 0usize;
        if let Ok(text) = std::fs::read_to_string(&path) {
            let lines: Vec<&str> = text.split_inclusive('\n').collect();
            for (n, line) in lines.iter().enumerate() {
                let last = n + 1 == lines.len();
                match CaseRow::from_json_line(line.trim_end()) {
                    Ok(r) if line.ends_with('\n') => {
                        rows.push(r);
                        keep += line.len();
                    }
                    // A killed run's truncated last line.
                    _ if last => {}
                    Err(reason) => {
                        return Err(OptimizeError::Corrupt {
                            path,
                            line: n + 1,
                            reason,
                        });
                    }
                    Ok(_) => {}
                }
            }
        }
        let file = std::fs::OpenOptions::new()
            .create(true)
            .append(false)
            .write(true)
            .truncate(false)
            .open(&path)
            .map_err(|e| io("--out", &path, e))?;
        file.set_len(keep as u64)
            .map_err(|e| io("--out", &path, e))?;
        let mut j = Journal { path, rows, file };
        use std::io::Seek;
        j.file
            .seek(std::io::SeekFrom::End(0))
            .map_err(|e| io("--out", &j.path, e))?;
        Ok(j)
    }

    /// Append rows and sync.
    pub fn append(&mut self, rows: &[CaseRow]) -> Result<(), OptimizeError> {
        let mut text = String::new();
        for r in rows {
            text.push_str(&r.to_json_line());
            text.push('\n');
        }
        self.file
            .write_all(text.as_bytes())
            .and_then(|()| self.file.sync_data())
            .map_err(|e| io("--out", &self.path, e))
    }
}
