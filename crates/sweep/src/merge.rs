//! Merging shards: the directories of `sweep --shard I/N` for every `I` joined into the files
//! the unsharded sweep would have written, byte for byte.

use crate::error::{SweepError, io_err};
use crate::journal::{
    CASES_FILE, MANIFEST_FILE, read_cases, read_manifest, write_cases_file, write_manifest,
};
use crate::metrics::{CaseRow, RunKind};
use crate::plan::Manifest;
use crate::results::write_results;
use crate::run::SweepOutcome;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Join the shard directories of one sweep into `out`: `sweep.json` (no shard), `cases.jsonl`
/// (case order), `results.csv` and `results.json`, identical to the unsharded sweep's.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<SweepOutcome, SweepError> {
    let merr = |reason: String| SweepError::Merge { reason };
    let first = dirs
        .first()
        .ok_or_else(|| merr("give at least one shard directory".into()))?;
    let mut manifests = Vec::new();
    for d in dirs {
        let m = read_manifest(d)?.ok_or_else(|| {
            merr(format!(
                "{} has no {MANIFEST_FILE}: not a sweep directory",
                d.display()
            ))
        })?;
        manifests.push(m);
    }
    let base = &manifests[0];
    for (d, m) in dirs.iter().zip(&manifests).skip(1) {
        let diffs = base.differences(m);
        if !diffs.is_empty() || base.total_cases != m.total_cases {
            return Err(merr(format!(
                "{} and {} are not shards of the same sweep: {}",
                first.display(),
                d.display(),
                diffs.join("; ")
            )));
        }
    }
    for (i, (d, m)) in dirs.iter().zip(&manifests).enumerate() {
        for (e, n) in dirs.iter().zip(&manifests).take(i) {
            if n.shard == m.shard {
                return Err(merr(format!(
                    "{} and {} are the same shard ({})",
                    e.display(),
                    d.display(),
                    m.shard.map_or("unsharded".into(), |s| s.to_string())
                )));
            }
        }
    }
    let mut rows: BTreeMap<usize, (CaseRow, usize)> = BTreeMap::new();
    for (k, (d, m)) in dirs.iter().zip(&manifests).enumerate() {
        let file = read_cases(&d.join(CASES_FILE), &m.plan())?;
        for r in file.rows {
            if let Some((_, other)) = rows.get(&r.index) {
                return Err(merr(format!(
                    "case {} is in both {} and {}",
                    r.index,
                    dirs[*other].display(),
                    d.display()
                )));
            }
            rows.insert(r.index, (r, k));
        }
    }
    let missing: Vec<usize> = (0..base.total_cases)
        .filter(|i| !rows.contains_key(i))
        .collect();
    if !missing.is_empty() {
        let shown: Vec<String> = missing.iter().take(10).map(|i| i.to_string()).collect();
        return Err(merr(format!(
            "{} of {} cases are missing (e.g. {}{}); run or resume the shards that hold them",
            missing.len(),
            base.total_cases,
            shown.join(", "),
            if missing.len() > 10 { ", ..." } else { "" }
        )));
    }
    let manifest = Manifest {
        shard: None,
        ..base.clone()
    };
    if let Some(old) = read_manifest(out).ok().flatten()
        && old != manifest
    {
        return Err(merr(format!(
            "{} already holds another sweep; choose another --out",
            out.display()
        )));
    }
    std::fs::create_dir_all(out).map_err(|e| io_err(out, e))?;
    write_manifest(out, &manifest)?;
    let list: Vec<&CaseRow> = rows.values().map(|(r, _)| r).collect();
    write_cases_file(&out.join(CASES_FILE), &list)?;
    write_results(out, &manifest, &list)?;
    let rows: Vec<CaseRow> = rows.into_values().map(|(r, _)| r).collect();
    Ok(SweepOutcome {
        kind: RunKind::of_rows(&rows),
        rows,
        resumed: 0,
        ran: 0,
        manifest,
    })
}
