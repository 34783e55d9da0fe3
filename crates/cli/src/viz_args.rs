//! The viewer flags of `sandhopper run`, present when the `rerun` feature is on.

use anyhow::Result;
use clap::Args;
use sandhopper_scene::scene::LoadedScene;

#[cfg(feature = "rerun")]
#[derive(Debug, Args)]
pub struct VizArgs {
    /// Save a Rerun recording to FILE.rrd.
    #[arg(long, value_name = "FILE.rrd")]
    pub rrd: Option<std::path::PathBuf>,
    /// Start the Rerun viewer (`rerun` on PATH) and stream to it.
    #[arg(long)]
    pub spawn: bool,
    /// Stream to a running viewer (default rerun+http://127.0.0.1:9876/proxy).
    #[arg(long, value_name = "URL", num_args = 0..=1, default_missing_value = "")]
    pub connect: Option<String>,
}

#[cfg(not(feature = "rerun"))]
#[derive(Debug, Args)]
pub struct VizArgs {}

#[cfg(feature = "rerun")]
pub type Rec = sandhopper_viz::RerunRecorder;
#[cfg(not(feature = "rerun"))]
pub type Rec = NoRecorder;

/// Stand-in when built without the viewer.
#[cfg(not(feature = "rerun"))]
#[derive(Debug)]
pub struct NoRecorder;
#[cfg(not(feature = "rerun"))]
impl sandhopper_sim::recorder::Recorder for NoRecorder {
    fn begin(&mut self, _: f64, _: &[sandhopper_sim::recorder::BodyInfo]) {}
    fn snapshot(&mut self, _: &sandhopper_sim::recorder::Snapshot<'_>) {}
}

impl VizArgs {
    pub fn wants_history(&self) -> bool {
        false
    }
}

/// The viewer's output path before the run: `--rrd FILE` is a file in an existing directory,
/// not a directory, and not an earlier recording unless `force`.
#[cfg(feature = "rerun")]
pub fn check_paths(a: &VizArgs, force: bool) -> Result<()> {
    let Some(p) = &a.rrd else {
        return Ok(());
    };
    let bad = |why: String| {
        crate::exit::input(format!(
            "--rrd {}: {why}; allowed: a file path (FILE.rrd) in an existing directory",
            p.display()
        ))
    };
    if p.is_dir() {
        return Err(bad("is a directory".into()));
    }
    if p.file_name().is_none() {
        return Err(bad("names no file".into()));
    }
    let parent = p.parent().filter(|d| !d.as_os_str().is_empty());
    if let Some(d) = parent
        && !d.is_dir()
    {
        return Err(bad(format!("the directory {} does not exist", d.display())));
    }
    let mut part = p.as_os_str().to_os_string();
    part.push(".part");
    if std::path::Path::new(&part).is_dir() {
        return Err(bad(format!(
            "its temporary file {} is a directory",
            std::path::Path::new(&part).display()
        )));
    }
    if p.exists() && !force {
        return Err(crate::exit::input(format!(
            "--rrd {}: exists (an earlier recording); pass --force to replace it, or choose another file",
            p.display()
        )));
    }
    Ok(())
}

#[cfg(not(feature = "rerun"))]
pub fn check_paths(_: &VizArgs, _: bool) -> Result<()> {
    Ok(())
}

#[cfg(feature = "rerun")]
pub fn recorder(a: &VizArgs, ls: &LoadedScene) -> Result<Option<Box<Rec>>> {
    match sink(a) {
        None => Ok(None),
        Some(s) => {
            let name = if ls.scene.scene.name.is_empty() {
                ls.path.display().to_string()
            } else {
                ls.scene.scene.name.clone()
            };
            Ok(Some(Box::new(sandhopper_viz::RerunRecorder::new(
                &name, s, None,
            )?)))
        }
    }
}

#[cfg(not(feature = "rerun"))]
pub fn recorder(_: &VizArgs, _: &LoadedScene) -> Result<Option<Box<Rec>>> {
    Ok(None)
}

#[cfg(feature = "rerun")]
pub fn finish(r: Option<Box<Rec>>) -> Result<()> {
    if let Some(r) = r {
        r.close()?;
    }
    Ok(())
}

#[cfg(not(feature = "rerun"))]
pub fn finish(_: Option<Box<Rec>>) -> Result<()> {
    Ok(())
}

/// The viewer's sink of `--rrd`, `--spawn` or `--connect` (`None`: no viewer).
#[cfg(feature = "rerun")]
fn sink(a: &VizArgs) -> Option<sandhopper_viz::Sink> {
    use sandhopper_viz::Sink;
    if let Some(p) = &a.rrd {
        Some(Sink::File(p.clone()))
    } else if a.spawn {
        Some(Sink::Spawn)
    } else {
        a.connect.as_ref().map(|u| Sink::Connect(u.clone()))
    }
}

/// The recorder of a general scene's run (`sandhopper_viz::GeneralRecorder`).
#[cfg(feature = "rerun")]
pub type GeneralRec = sandhopper_viz::GeneralRecorder;
#[cfg(not(feature = "rerun"))]
pub type GeneralRec = NoGeneralRecorder;

/// Stand-in when built without the viewer.
#[cfg(not(feature = "rerun"))]
#[derive(Debug)]
pub struct NoGeneralRecorder;

#[cfg(not(feature = "rerun"))]
impl NoGeneralRecorder {
    pub fn frame(&mut self, _: &sandhopper_sim::assembly::GeneralRun) {}
}

/// A general scene's recorder for the viewer flags, named as the scene.
#[cfg(feature = "rerun")]
pub fn general_recorder(
    a: &VizArgs,
    lg: &sandhopper_scene::scene::assembly::LoadedGeneral,
) -> Result<Option<GeneralRec>> {
    let Some(s) = sink(a) else {
        return Ok(None);
    };
    let name = if lg.scene.scene.name.is_empty() {
        lg.path.display().to_string()
    } else {
        lg.scene.scene.name.clone()
    };
    Ok(Some(sandhopper_viz::GeneralRecorder::new(&name, s, None)?))
}

#[cfg(not(feature = "rerun"))]
pub fn general_recorder(
    _: &VizArgs,
    _: &sandhopper_scene::scene::assembly::LoadedGeneral,
) -> Result<Option<GeneralRec>> {
    Ok(None)
}

/// Close a general scene's recording (a file is renamed into place).
#[cfg(feature = "rerun")]
pub fn finish_general(r: Option<GeneralRec>) -> Result<()> {
    if let Some(r) = r {
        r.close()?;
    }
    Ok(())
}

#[cfg(not(feature = "rerun"))]
pub fn finish_general(_: Option<GeneralRec>) -> Result<()> {
    Ok(())
}
