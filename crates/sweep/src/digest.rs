//! What a scene is, as content: a digest of the scene as parsed (its values, not its text's
//! spelling, comments or path) and of every file it names (`stepper.mesh_file`,
//! `terrain.heightfield_file`), so that a journal (`sweep.json`, `optimize.json`) is keyed on
//! what the runs read, not on how the scene's path was written.
//!
//! | part | what is hashed |
//! |---|---|
//! | the scene | its values as parsed (`Scene` as JSON), before any `--set`; a file that does not parse without the overrides: its text |
//! | each named file | the key, the path as the scene writes it (relative to the scene), and the file's bytes (`missing` when it cannot be read); every distinct path of every case, in sorted order |
//!
//! The hash is 128-bit FNV-1a, written as 32 hex digits: enough to tell edits apart (it is not
//! a defence against a forged file), and the same on every machine and build.

use sandhopper_scene::scene::{self, LoadedScene};
use std::collections::BTreeSet;
use std::path::Path;

const FNV_OFFSET: u128 = 0x6c62_272e_07bb_0142_62b8_2175_6295_c58d;
const FNV_PRIME: u128 = 0x0000_0000_0100_0000_0000_0000_0000_013b;

/// 128-bit FNV-1a.
#[derive(Debug, Clone, Copy)]
pub struct Fnv128(u128);

impl Default for Fnv128 {
    fn default() -> Self {
        Fnv128(FNV_OFFSET)
    }
}

impl Fnv128 {
    pub fn write(&mut self, bytes: &[u8]) {
        for b in bytes {
            self.0 ^= u128::from(*b);
            self.0 = self.0.wrapping_mul(FNV_PRIME);
        }
    }

    /// A field: its length, then its bytes (so that `ab`,`c` and `a`,`bc` differ).
    pub fn field(&mut self, bytes: &[u8]) {
        self.write(&(bytes.len() as u64).to_le_bytes());
        self.write(bytes);
    }

    pub fn hex(&self) -> String {
        format!("{:032x}", self.0)
    }
}

/// The files a scene names, as (key, path as written).
pub fn named_files(ls: &LoadedScene) -> Vec<(&'static str, String)> {
    let mut out = Vec::new();
    if let Some(f) = &ls.scene.stepper.mesh_file {
        out.push(("stepper.mesh_file", f.clone()));
    }
    if let Some(f) = &ls.scene.terrain.heightfield_file {
        out.push(("terrain.heightfield_file", f.clone()));
    }
    out
}

/// The digest of the scene file `path` (text `text`) and of every file that `cases` (the
/// scene with each case's overrides) name.
pub fn scene_digest<'a>(
    path: &Path,
    text: &str,
    cases: impl IntoIterator<Item = &'a LoadedScene>,
) -> String {
    let files: BTreeSet<(&'static str, String)> = cases.into_iter().flat_map(named_files).collect();
    digest_of_files(path, text, files)
}

/// The digest of the scene file `path` (text `text`) and of the named `files` (key, path as
/// written, relative to the scene).
pub fn digest_of_files(path: &Path, text: &str, files: BTreeSet<(&'static str, String)>) -> String {
    let mut h = Fnv128::default();
    h.field(b"sandhopper-scene-digest/1");
    match scene::parse(text, path, &[]).map(|ls| serde_json::to_string(&ls.scene)) {
        Ok(Ok(json)) => {
            h.field(b"scene");
            h.field(json.as_bytes());
        }
        _ => {
            h.field(b"text");
            h.field(text.as_bytes());
        }
    }
    let base = path.parent().unwrap_or(Path::new(""));
    for (key, file) in files {
        h.field(key.as_bytes());
        h.field(file.as_bytes());
        match std::fs::read(base.join(&file)) {
            Ok(bytes) => {
                h.field(b"bytes");
                h.field(&bytes);
            }
            Err(_) => h.field(b"missing"),
        }
    }
    h.hex()
}

/// The digest of the scene file at `path` with `overrides` (read and parsed here), for a
/// journal whose cases change no file key (`optimize`: numeric keys only).
pub fn scene_file_digest(path: &Path, overrides: &[String]) -> Result<String, crate::SweepError> {
    let text = std::fs::read_to_string(path).map_err(|e| crate::error::io_err(path, e))?;
    let ls = scene::parse(&text, path, overrides)?;
    Ok(scene_digest(path, &text, [&ls]))
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)]
    use super::*;

    /// FNV-1a 128 of the empty string is its offset basis; of "a", the published value.
    #[test]
    fn fnv128_reference_values() {
        assert_eq!(Fnv128::default().hex(), "6c62272e07bb014262b821756295c58d");
        let mut h = Fnv128::default();
        h.write(b"a");
        assert_eq!(h.hex(), "d228cb696f1a8caf78912b704e4a8964");
    }

    fn digest_of(dir: &Path, name: &str, text: &str, sets: &[&str]) -> String {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        scene_file_digest(&p, &sets).unwrap()
    }

    /// The digest follows the content (a value, a named file's bytes), not the file's path,
    /// spelling or comments.
    #[test]
    fn digest_is_content_not_path() {
        let src = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
        let text = std::fs::read_to_string(src.join("paper_vertical.toml")).unwrap();
        let t = tempfile::tempdir().unwrap();
        let (a, b) = (t.path().join("a"), t.path().join("b"));
        std::fs::create_dir_all(&a).unwrap();
        std::fs::create_dir_all(&b).unwrap();
        let d0 = digest_of(&a, "s.toml", &text, &[]);
        assert_eq!(d0, digest_of(&b, "s.toml", &text, &[]), "another folder");
        assert_eq!(d0, digest_of(&b, "other.toml", &text, &[]), "another name");
        let commented = format!("# a comment\n{text}\n\n");
        assert_eq!(d0, digest_of(&b, "c.toml", &commented, &[]), "comments");
        let zeta = text.replace("zeta = 2.0", "zeta = 4.0");
        assert_ne!(text, zeta, "the scene sets zeta = 2.0");
        assert_ne!(d0, digest_of(&b, "s.toml", &zeta, &[]), "a value");
        // A named mesh: its bytes count, its spelling relative to the scene too.
        std::fs::create_dir_all(a.join("meshes")).unwrap();
        std::fs::copy(src.join("meshes/wedge_foot.stl"), a.join("meshes/foot.stl")).unwrap();
        let mesh = [
            "stepper.shape=\"mesh\"",
            "stepper.mesh_file=\"meshes/foot.stl\"",
        ];
        let m0 = digest_of(&a, "s.toml", &text, &mesh);
        assert_ne!(m0, d0);
        assert_eq!(m0, digest_of(&a, "s.toml", &text, &mesh), "same bytes");
        let mut bytes = std::fs::read(a.join("meshes/foot.stl")).unwrap();
        bytes.push(b'\n');
        std::fs::write(a.join("meshes/foot.stl"), &bytes).unwrap();
        assert_ne!(m0, digest_of(&a, "s.toml", &text, &mesh), "an edited mesh");
    }

    use std::path::PathBuf;
}
