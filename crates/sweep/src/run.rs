//! A sweep in its directory: [`Sweep::prepare`] validates every case and sets the directory up
//! (or, resuming, checks that it holds the same sweep and reads back the finished cases);
//! [`Sweep::run`] evaluates the rest in parallel, appending each finished case to
//! `cases.jsonl` (synced). `results.csv` and `results.json` are written once every case of
//! the run (shard) is done: a directory without them holds an unfinished sweep (its
//! `cases.jsonl` says how far it got; `--resume` finishes it), and a stale pair is removed
//! when an unfinished sweep is resumed.

use crate::engine::evaluate_scene;
use crate::error::{SweepError, io_err};
use crate::execute::{for_each_parallel, pool};
use crate::journal::{
    CASES_FILE, Journal, MANIFEST_FILE, read_cases, read_manifest, write_cases_file, write_manifest,
};
use crate::metrics::{CaseRow, FailureKind, RunKind};
use crate::plan::{Manifest, PreparedCase, SweepPlan};
use crate::results::{RESULTS_CSV, RESULTS_JSON, write_results};
use crate::shard::Shard;
use sandhopper_sim::recorder::Recorder;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// How a sweep runs.
#[derive(Debug, Clone)]
pub struct SweepOptions {
    /// The output directory; `None`: [`SweepPlan::default_out_dir`].
    pub out_dir: Option<PathBuf>,
    /// Worker threads; 0 for all cores (never more than the cores or the cases).
    pub jobs: usize,
    /// Continue the sweep already in `out_dir` (a fresh start when there is none).
    pub resume: bool,
}

impl SweepOptions {
    pub fn new(out_dir: Option<PathBuf>) -> SweepOptions {
        SweepOptions {
            out_dir,
            jobs: 0,
            resume: false,
        }
    }
}

/// Reported after every finished case.
#[derive(Debug)]
pub struct Progress<'a> {
    /// Cases of this run (shard) finished, including those read back on resume.
    pub done: usize,
    pub total: usize,
    pub row: &'a CaseRow,
}

/// What a finished sweep reports.
#[derive(Debug)]
pub struct SweepOutcome {
    /// All rows of this run (shard), in case order.
    pub rows: Vec<CaseRow>,
    /// Rows read back from `cases.jsonl`.
    pub resumed: usize,
    /// Cases run now.
    pub ran: usize,
    pub manifest: Manifest,
    /// What kind of run the cases are (which metrics matter).
    pub kind: RunKind,
}

impl SweepOutcome {
    pub fn failures(&self) -> impl Iterator<Item = &CaseRow> {
        self.rows.iter().filter(|r| r.failure.is_some())
    }
    pub fn count_failures(&self, kind: FailureKind) -> usize {
        self.failures()
            .filter(|r| r.failure.as_ref().is_some_and(|f| f.kind == kind))
            .count()
    }
}

/// A validated sweep with its directory set up, ready to run.
pub struct Sweep {
    plan: SweepPlan,
    opts: SweepOptions,
    dir: PathBuf,
    kind: RunKind,
    manifest: Manifest,
    todo: Vec<PreparedCase>,
    done: BTreeMap<usize, CaseRow>,
    resumed: usize,
    recorders: Option<Box<RecorderFactory>>,
}

/// Makes the recorder (viewer) of a case, e.g. one that logs it under its own entity path.
pub type RecorderFactory = dyn Fn(&PreparedCase) -> Option<Box<dyn Recorder + Send>> + Sync + Send;

impl std::fmt::Debug for Sweep {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Sweep")
            .field("plan", &self.plan)
            .field("todo", &self.todo.len())
            .field("done", &self.done.len())
            .field("recorders", &self.recorders.is_some())
            .finish_non_exhaustive()
    }
}

impl Sweep {
    /// Validate every case, then set up (or, with `resume`, check and read) the directory.
    pub fn prepare(plan: SweepPlan, opts: SweepOptions) -> Result<Sweep, SweepError> {
        let loaded = plan.load_all()?;
        let cases = loaded.cases;
        let dir = opts
            .out_dir
            .clone()
            .unwrap_or_else(|| plan.default_out_dir(&loaded.digest));
        let dir = &dir;
        let kind = cases
            .first()
            .map_or(RunKind::Hop, |c| RunKind::of_scene(&c.scene.scene));
        let mut manifest = plan.manifest_with(Some(loaded.digest));
        let stored = if dir.exists() {
            read_manifest(dir)?
        } else {
            None
        };
        let mut done = BTreeMap::new();
        let cases_path = dir.join(CASES_FILE);
        match stored {
            Some(old) if opts.resume => {
                let mut diffs = old.differences(&manifest);
                if old.shard != manifest.shard {
                    let s = |x: Option<Shard>| x.map_or("none".into(), |s| s.to_string());
                    diffs.push(format!(
                        "--shard (stored {}, now {})",
                        s(old.shard),
                        s(manifest.shard)
                    ));
                }
                if !diffs.is_empty() {
                    return Err(SweepError::Resume {
                        dir: dir.clone(),
                        reason: format!(
                            "--resume: {MANIFEST_FILE} there belongs to a different sweep: {}. Resume with the same scene, --vary, --set, --shard and --engine, or choose another --out",
                            diffs.join("; ")
                        ),
                    });
                }
                // The same sweep, perhaps through another spelling of the scene's path: the
                // result files keep the path it started with.
                manifest.scene = old.scene.clone();
                if old.scene_digest.is_none() {
                    write_manifest(dir, &manifest)?;
                }
                let file = read_cases(&cases_path, &plan)?;
                if file.dropped_tail {
                    let rows: Vec<&CaseRow> = file.rows.iter().collect();
                    write_cases_file(&cases_path, &rows)?;
                }
                for r in file.rows {
                    done.insert(r.index, r);
                }
            }
            Some(old) => {
                let same = old.differences(&manifest).is_empty() && old.shard == manifest.shard;
                return Err(SweepError::Resume {
                    dir: dir.clone(),
                    reason: if same && dir.join(RESULTS_CSV).exists() {
                        format!(
                            "already holds this sweep, finished ({RESULTS_CSV}); add --resume to print its results again (nothing is run), or choose another --out"
                        )
                    } else if same {
                        format!(
                            "already holds this sweep, unfinished ({MANIFEST_FILE}); add --resume to finish it (finished cases are not run again), or choose another --out"
                        )
                    } else {
                        format!(
                            "already holds another sweep ({MANIFEST_FILE}; it differs in {}); choose another --out, or delete the directory to start over",
                            old.differences(&manifest)
                                .into_iter()
                                .chain((old.shard != manifest.shard).then(|| "--shard".to_string()))
                                .collect::<Vec<_>>()
                                .join("; ")
                        )
                    },
                });
            }
            None => {
                std::fs::create_dir_all(dir).map_err(|e| io_err(dir, e))?;
                write_manifest(dir, &manifest)?;
                std::fs::File::create(&cases_path).map_err(|e| io_err(&cases_path, e))?;
            }
        }
        let resumed = done.len();
        let todo: Vec<PreparedCase> = cases
            .into_iter()
            .filter(|c| !done.contains_key(&c.index))
            .collect();
        if !todo.is_empty() {
            remove_results(dir)?;
        }
        Ok(Sweep {
            plan,
            opts,
            dir: dir.clone(),
            kind,
            manifest,
            todo,
            done,
            resumed,
            recorders: None,
        })
    }

    /// Watch every case: `factory` makes each case's recorder (cases run in parallel, so it is
    /// called from the worker threads).
    pub fn with_recorders(mut self, factory: Box<RecorderFactory>) -> Sweep {
        self.recorders = Some(factory);
        self
    }

    /// Cases of this run (shard).
    pub fn total(&self) -> usize {
        self.todo.len() + self.done.len()
    }
    /// Cases read back from `cases.jsonl`.
    pub fn resumed(&self) -> usize {
        self.resumed
    }
    pub fn plan(&self) -> &SweepPlan {
        &self.plan
    }
    /// The output directory (given, or [`SweepPlan::default_out_dir`]).
    pub fn dir(&self) -> &Path {
        &self.dir
    }
    /// What kind of run the cases are.
    pub fn kind(&self) -> RunKind {
        self.kind
    }
    /// The worker threads the remaining cases run on.
    pub fn workers(&self) -> usize {
        crate::execute::workers(self.opts.jobs, self.todo.len())
    }

    /// Run the remaining cases in parallel; `progress` is called (on this thread) after each.
    /// The result files are written at the end, from every row in case order.
    pub fn run(self, progress: &mut dyn FnMut(&Progress<'_>)) -> Result<SweepOutcome, SweepError> {
        let Sweep {
            plan: _,
            opts,
            dir,
            kind,
            manifest,
            todo,
            mut done,
            resumed,
            recorders,
        } = self;
        let dir = &dir;
        let total = todo.len() + done.len();
        let ran = todo.len();
        if !todo.is_empty() {
            let mut journal = Journal::open(dir.join(CASES_FILE))?;
            let pool = pool(opts.jobs, todo.len()).map_err(|reason| io_err(dir, reason))?;
            let recorders = recorders.as_deref();
            let engine = manifest.engine;
            for_each_parallel(
                &pool,
                &todo,
                |case| {
                    let mut rec = recorders.and_then(|f| f(case));
                    let outcome = evaluate_scene(engine, &case.scene, rec.as_deref_mut());
                    CaseRow::from_outcome(case.index, case.values.clone(), outcome)
                },
                |_, row| {
                    journal.append(&row)?;
                    let index = row.index;
                    done.insert(index, row);
                    if let Some(r) = done.get(&index) {
                        progress(&Progress {
                            done: done.len(),
                            total,
                            row: r,
                        });
                    }
                    Ok(())
                },
            )?;
        }
        let rows: Vec<&CaseRow> = done.values().collect();
        write_results(dir, &manifest, &rows)?;
        Ok(SweepOutcome {
            rows: done.into_values().collect(),
            resumed,
            ran,
            manifest,
            kind,
        })
    }
}

/// Remove `results.csv` and `results.json` of an unfinished sweep (left by an older run of the
/// directory), so that no partial result file stands beside a sweep that is not done.
fn remove_results(dir: &Path) -> Result<(), SweepError> {
    for name in [RESULTS_CSV, RESULTS_JSON] {
        let p = dir.join(name);
        match std::fs::remove_file(&p) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => return Err(io_err(&p, e)),
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)]
    use super::*;
    use crate::plan::parse_vary;

    fn plan(scene: PathBuf) -> SweepPlan {
        SweepPlan::new(
            scene,
            vec![parse_vary("stepper.slope_deg=30,60,90").unwrap()],
            vec![],
            None,
        )
        .unwrap()
        .with_engine(crate::Engine::Reduced)
    }

    fn opts(dir: &Path, resume: bool) -> SweepOptions {
        SweepOptions {
            resume,
            ..SweepOptions::new(Some(dir.to_path_buf()))
        }
    }

    /// Resume is keyed on the scene's content: another spelling of the path resumes (and the
    /// results keep the first spelling, byte for byte), an edited value is refused; an
    /// unfinished directory holds no result files, and a stale pair is removed on resume.
    #[test]
    fn resume_follows_the_content_and_results_wait_for_the_end() {
        let t = tempfile::tempdir().unwrap();
        let src =
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes/paper_vertical.toml");
        let text = std::fs::read_to_string(src).unwrap();
        let scene = t.path().join("edit.toml");
        std::fs::write(&scene, &text).unwrap();
        std::fs::create_dir_all(t.path().join("sub")).unwrap();
        let other_spelling = t.path().join("sub/../edit.toml");
        let dir = t.path().join("sw");
        let full = Sweep::prepare(plan(scene.clone()), opts(&dir, false))
            .unwrap()
            .run(&mut |_| {})
            .unwrap();
        assert_eq!(full.kind, RunKind::Hop);
        let csv = std::fs::read(dir.join(RESULTS_CSV)).unwrap();
        let json = std::fs::read(dir.join(RESULTS_JSON)).unwrap();
        // Cut the journal to one case and leave stale result files: resume removes them
        // before it runs, and writes the same files at the end.
        let journal = std::fs::read_to_string(dir.join(CASES_FILE)).unwrap();
        let first = journal.lines().next().unwrap();
        std::fs::write(dir.join(CASES_FILE), format!("{first}\n")).unwrap();
        let s = Sweep::prepare(plan(other_spelling.clone()), opts(&dir, true)).unwrap();
        assert_eq!(s.resumed(), 1);
        assert!(!dir.join(RESULTS_CSV).exists() && !dir.join(RESULTS_JSON).exists());
        let again = s.run(&mut |_| {}).unwrap();
        assert_eq!((again.resumed, again.ran), (1, 2));
        assert_eq!(std::fs::read(dir.join(RESULTS_CSV)).unwrap(), csv);
        assert_eq!(std::fs::read(dir.join(RESULTS_JSON)).unwrap(), json);
        // An edited zeta under the same name is another sweep.
        std::fs::write(&scene, text.replace("zeta = 2.0", "zeta = 4.0")).unwrap();
        let e = Sweep::prepare(plan(scene.clone()), opts(&dir, true)).unwrap_err();
        assert!(e.is_input());
        assert!(e.to_string().contains("scene's content"), "{e}");
        // Without --resume the message says what to do.
        std::fs::write(&scene, &text).unwrap();
        let e = Sweep::prepare(plan(scene), opts(&dir, false)).unwrap_err();
        assert!(e.to_string().contains("add --resume"), "{e}");
    }

    /// The default directory differs with the engine, the varies, the sets and the scene's
    /// content, and not with the path's spelling.
    #[test]
    fn default_directory_names_the_sweep() {
        let src =
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes/paper_vertical.toml");
        let p = plan(src.clone());
        let d = p.load_all().unwrap().digest;
        let name = p.default_out_dir(&d);
        let name = name.to_string_lossy();
        assert!(name.starts_with("sweep-paper_vertical-"), "{name}");
        assert_eq!(name.len(), "sweep-paper_vertical-".len() + 8, "{name}");
        let sandbox = plan(src.clone()).with_engine(crate::Engine::Sandbox);
        assert_ne!(sandbox.default_out_dir(&d), p.default_out_dir(&d));
        assert_ne!(p.default_out_dir("another digest"), p.default_out_dir(&d));
        let mut set = plan(src.clone());
        set.sets = vec!["medium.zeta=3".into()];
        assert_ne!(set.default_out_dir(&d), p.default_out_dir(&d));
        let spelt = plan(src.parent().unwrap().join("./paper_vertical.toml"));
        assert_eq!(spelt.load_all().unwrap().digest, d);
    }
}
