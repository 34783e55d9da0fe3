//! The URDF's XML text as elements with their lines: `urdf-rs` gives the values but no line
//! numbers, so every message about an element (an unsupported one, a link without
//! `<inertial>`, a missing mesh) finds its line here, and the elements this importer does not
//! model are refused by name before the values are used.

use std::collections::BTreeMap;

/// One element of the text: its name, its 1-based line, its attributes and the names of the
/// elements it sits in (outermost first).
#[derive(Debug, Clone)]
pub struct Element {
    pub name: String,
    pub line: usize,
    pub attrs: Vec<(String, String)>,
    pub parents: Vec<String>,
    /// Index of the enclosing element in the list (`None` for the root).
    pub parent: Option<usize>,
}

impl Element {
    /// The value of attribute `key`.
    pub fn attr(&self, key: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }

    /// `robot/link/collision`: where the element sits.
    pub fn path(&self) -> String {
        let mut p = self.parents.clone();
        p.push(self.name.clone());
        p.join("/")
    }
}

/// The elements of `text` in document order, or the line of the first tag that does not close.
pub fn elements(text: &str) -> Result<Vec<Element>, (usize, String)> {
    let bytes = text.as_bytes();
    let line_at = |pos: usize| text[..pos].matches('\n').count() + 1;
    let mut out: Vec<Element> = Vec::new();
    let mut stack: Vec<usize> = Vec::new();
    let mut pos = 0;
    while let Some(off) = text[pos..].find('<') {
        let start = pos + off;
        let rest = &text[start..];
        let skip_to = |end: &str| rest.find(end).map(|e| start + e + end.len());
        let next = if rest.starts_with("<!--") {
            skip_to("-->")
        } else if rest.starts_with("<![CDATA[") {
            skip_to("]]>")
        } else if rest.starts_with("<?") {
            skip_to("?>")
        } else if rest.starts_with("<!") {
            skip_to(">")
        } else {
            None
        };
        if rest.starts_with("<!") || rest.starts_with("<?") {
            pos = next.ok_or((
                line_at(start),
                "a comment or declaration that never closes".into(),
            ))?;
            continue;
        }
        // A tag: up to the '>' outside quotes.
        let mut i = start + 1;
        let mut quote: Option<u8> = None;
        while i < bytes.len() {
            match (quote, bytes[i]) {
                (None, b'"' | b'\'') => quote = Some(bytes[i]),
                (Some(q), c) if c == q => quote = None,
                (None, b'>') => break,
                _ => {}
            }
            i += 1;
        }
        if i >= bytes.len() {
            return Err((line_at(start), "a tag that never closes".into()));
        }
        let inner = &text[start + 1..i];
        pos = i + 1;
        if let Some(name) = inner.strip_prefix('/') {
            let name = name.trim();
            match stack.pop() {
                Some(k) if out[k].name == name => {}
                _ => {
                    return Err((
                        line_at(start),
                        format!("`</{name}>` closes no open `<{name}>`"),
                    ));
                }
            }
            continue;
        }
        let self_closing = inner.ends_with('/');
        let inner = inner.trim_end_matches('/');
        let name_end = inner
            .find(|c: char| c.is_whitespace())
            .unwrap_or(inner.len());
        let name = inner[..name_end].to_string();
        let attrs = attributes(&inner[name_end..]);
        let parents = stack.iter().map(|&k| out[k].name.clone()).collect();
        out.push(Element {
            name,
            line: line_at(start),
            attrs,
            parents,
            parent: stack.last().copied(),
        });
        if !self_closing {
            stack.push(out.len() - 1);
        }
    }
    if let Some(&k) = stack.last() {
        return Err((out[k].line, format!("`<{}>` is never closed", out[k].name)));
    }
    Ok(out)
}

/// `key="value"` pairs of a tag's text after its name.
fn attributes(s: &str) -> Vec<(String, String)> {
    let mut out = Vec::new();
    let mut rest = s;
    while let Some(eq) = rest.find('=') {
        let key = rest[..eq].trim().to_string();
        let after = rest[eq + 1..].trim_start();
        let Some(q) = after.chars().next().filter(|c| *c == '"' || *c == '\'') else {
            break;
        };
        let Some(end) = after[1..].find(q) else {
            break;
        };
        out.push((key, after[1..1 + end].to_string()));
        rest = &after[end + 2..];
    }
    out
}

/// The elements this importer reads, by where they sit. `transmission` and `gazebo` (with
/// everything inside them) are ignored with a note; anything else is refused.
const READ: &[&str] = &[
    "robot",
    "robot/material",
    "robot/material/color",
    "robot/material/texture",
    "robot/link",
    "robot/link/inertial",
    "robot/link/inertial/origin",
    "robot/link/inertial/mass",
    "robot/link/inertial/inertia",
    "robot/link/visual",
    "robot/link/visual/origin",
    "robot/link/visual/geometry",
    "robot/link/visual/material",
    "robot/link/visual/material/color",
    "robot/link/visual/material/texture",
    "robot/link/collision",
    "robot/link/collision/origin",
    "robot/link/collision/geometry",
    "robot/joint",
    "robot/joint/origin",
    "robot/joint/parent",
    "robot/joint/child",
    "robot/joint/axis",
    "robot/joint/limit",
    "robot/joint/dynamics",
];

/// Geometries a visual or collision element may hold (visual geometries are not used).
pub const GEOMETRIES: [&str; 5] = ["box", "cylinder", "sphere", "capsule", "mesh"];

/// Subtrees skipped with a note.
const IGNORED: [&str; 2] = ["transmission", "gazebo"];

/// What the text check found: the notes of ignored elements.
#[derive(Debug, Default)]
pub struct TextCheck {
    pub notes: Vec<String>,
}

/// Refuse elements the importer does not model; `Err((line, element, reason))`.
pub fn check_elements(els: &[Element]) -> Result<TextCheck, (usize, String, String)> {
    let mut check = TextCheck::default();
    for e in els {
        if e.parents.iter().any(|p| IGNORED.contains(&p.as_str())) {
            continue;
        }
        let path = e.path();
        if e.parents.len() == 1 && IGNORED.contains(&e.name.as_str()) {
            check.notes.push(format!(
                "<{}{}> (line {}) ignored: {}",
                e.name,
                e.attr("name")
                    .map(|n| format!(" name=\"{n}\""))
                    .unwrap_or_default(),
                e.line,
                if e.name == "transmission" {
                    "a drive is a [[drive]] of the scene, on the joint's name"
                } else {
                    "simulator-specific settings"
                }
            ));
            continue;
        }
        let geometry = e.parents.last().is_some_and(|p| p == "geometry")
            && GEOMETRIES.contains(&e.name.as_str())
            && e.parents.len() == 4;
        if READ.contains(&path.as_str()) || geometry {
            if path == "robot/joint" {
                let kind = e.attr("type").unwrap_or("");
                if !["revolute", "continuous", "prismatic", "fixed"].contains(&kind) {
                    let what = if ["floating", "planar", "spherical"].contains(&kind) {
                        "an unsupported joint type"
                    } else {
                        "an unknown joint type"
                    };
                    return Err((
                        e.line,
                        format!("joint name=\"{}\"", e.attr("name").unwrap_or("")),
                        format!(
                            "type=\"{kind}\" is {what}; supported: revolute, continuous, prismatic, fixed"
                        ),
                    ));
                }
            }
            if path == "robot/joint/dynamics"
                && e.attr("friction")
                    .and_then(|f| f.trim().parse::<f64>().ok())
                    .is_some_and(|f| f != 0.0)
            {
                return Err((
                    e.line,
                    "dynamics".into(),
                    "friction is not supported (damping is): set it to 0 or remove it".into(),
                ));
            }
            continue;
        }
        let robot_at_root = e.parents.is_empty() && e.name == "robot";
        if !robot_at_root {
            return Err((
                e.line,
                e.name.clone(),
                format!(
                    "`{path}` is not supported (read: links with inertial, visual and collision of box, cylinder, sphere, capsule or mesh; joints with origin, parent, child, axis, limit and dynamics damping; transmission and gazebo are ignored)"
                ),
            ));
        }
    }
    if els.first().is_none_or(|e| e.name != "robot") {
        return Err((1, "robot".into(), "a URDF's root element is <robot>".into()));
    }
    Ok(check)
}

/// Where the links and joints are: the line of each by name, the children each has.
#[derive(Debug, Default)]
pub struct Index {
    /// Link name -> (line, has `<inertial>`, lines of its collision geometries in order).
    pub links: BTreeMap<String, LinkLines>,
    /// Joint name -> (line, has `<limit>`).
    pub joints: BTreeMap<String, (usize, bool)>,
}

/// Where a link is in the text.
#[derive(Debug, Clone, Default)]
pub struct LinkLines {
    pub line: usize,
    pub inertial: bool,
    pub collisions: Vec<usize>,
}

/// The index of `els`, or the line and name of a link or joint given twice.
pub fn index(els: &[Element]) -> Result<Index, (usize, String, String)> {
    let mut idx = Index::default();
    let mut link_of: BTreeMap<usize, String> = BTreeMap::new();
    let mut joint_of: BTreeMap<usize, String> = BTreeMap::new();
    for (k, e) in els.iter().enumerate() {
        let path = e.path();
        let name = e.attr("name").unwrap_or("").to_string();
        let enclosing = |n: usize| -> Option<usize> {
            let mut p = e.parent;
            for _ in 1..n {
                p = p.and_then(|i| els[i].parent);
            }
            p
        };
        match path.as_str() {
            "robot/link" => {
                let twice = idx.links.insert(
                    name.clone(),
                    LinkLines {
                        line: e.line,
                        ..LinkLines::default()
                    },
                );
                if let Some(first) = twice {
                    return Err((
                        e.line,
                        format!("link name=\"{name}\""),
                        format!(
                            "a second link of this name (the first is on line {})",
                            first.line
                        ),
                    ));
                }
                link_of.insert(k, name);
            }
            "robot/link/inertial" => {
                if let Some(l) = enclosing(1).and_then(|i| link_of.get(&i)) {
                    idx.links.entry(l.clone()).or_default().inertial = true;
                }
            }
            "robot/link/collision/geometry" => {
                if let Some(l) = enclosing(2).and_then(|i| link_of.get(&i)) {
                    idx.links
                        .entry(l.clone())
                        .or_default()
                        .collisions
                        .push(e.line);
                }
            }
            "robot/joint" => {
                if let Some((first, _)) = idx.joints.insert(name.clone(), (e.line, false)) {
                    return Err((
                        e.line,
                        format!("joint name=\"{name}\""),
                        format!("a second joint of this name (the first is on line {first})"),
                    ));
                }
                joint_of.insert(k, name);
            }
            "robot/joint/limit" => {
                if let Some(j) = enclosing(1).and_then(|i| joint_of.get(&i))
                    && let Some(entry) = idx.joints.get_mut(j)
                {
                    entry.1 = true;
                }
            }
            _ => {}
        }
    }
    Ok(idx)
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    const TEXT: &str = r#"<?xml version="1.0"?>
<!-- a comment with <link> in it -->
<robot name="r">
  <link name="a">
    <inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <collision><geometry><box size="1 1 1"/></geometry></collision>
  </link>
  <link name='b'/>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <transmission name="t"><type>x</type></transmission>
</robot>
"#;

    /// Lines, attributes in either quote, comments skipped, the index by name.
    #[test]
    fn elements_carry_their_lines() {
        let els = elements(TEXT).unwrap();
        assert_eq!(els[0].name, "robot");
        assert_eq!(els[0].line, 3);
        let b = els.iter().find(|e| e.attr("name") == Some("b")).unwrap();
        assert_eq!((b.line, b.path().as_str()), (8, "robot/link"));
        let check = check_elements(&els).unwrap();
        assert_eq!(check.notes.len(), 1, "{:?}", check.notes);
        assert!(check.notes[0].contains("line 10"), "{:?}", check.notes);
        let idx = index(&els).unwrap();
        assert_eq!(idx.links["a"].collisions, vec![6]);
        assert!(idx.links["a"].inertial && !idx.links["b"].inertial);
        assert_eq!(idx.joints["j"], (9, true));
    }

    /// An element outside the list is refused with its line.
    #[test]
    fn an_unknown_element_is_refused_with_its_line() {
        let t = TEXT.replace("<link name='b'/>", "<link name='b'><sensor/></link>");
        let (line, el, _) = check_elements(&elements(&t).unwrap()).unwrap_err();
        assert_eq!((line, el.as_str()), (8, "sensor"));
        let t = TEXT.replace("type=\"revolute\"", "type=\"hinge\"");
        let (line, _, why) = check_elements(&elements(&t).unwrap()).unwrap_err();
        assert_eq!(line, 9);
        assert!(why.contains("unknown joint type"), "{why}");
    }
}
