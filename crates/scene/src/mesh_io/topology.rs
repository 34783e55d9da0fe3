//! From triangle soup to oriented facets: welding, degenerate facets, edge use (boundary,
//! manifold and non-manifold edges), consistent winding per connected component, and whether
//! the result bounds a solid.
//!
//! Terms: an edge is *manifold* when exactly two triangles use it, a *boundary* edge when one
//! does, *non-manifold* when more do. Components are connected through manifold edges only
//! (the pairing of triangles on a non-manifold edge is ambiguous, so no winding is carried
//! across one). A set of triangles is *balanced* when every edge is traversed as often in one
//! direction as in the other: then it is a closed, oriented surface (a 2-cycle), its signed
//! volume does not depend on the reference point, and it bounds a solid whose mass properties
//! the divergence theorem gives (touching solids included).

use std::collections::{HashMap, VecDeque};
use std::path::Path;

use super::error::{MeshError, fmt_num, fmt_point};
use super::vec::{bbox, cross, dot, mid, norm, sub, tet_volume};
use super::{DEGENERATE_AREA_REL, RawMesh, ZERO_VOLUME_REL};

/// Merge vertices within `tol` of an earlier one (grid hashing, 27 neighbour cells). Returns
/// the kept vertices in first-use order of the position list and the map raw index -> new
/// index (`usize::MAX` for unused positions).
pub(super) fn weld(
    positions: &[[f64; 3]],
    used: &[bool],
    tol: f64,
    lo: [f64; 3],
) -> (Vec<[f64; 3]>, Vec<usize>) {
    let cell = if tol > 0.0 { tol } else { 1.0 };
    let key = |p: [f64; 3]| -> [i64; 3] {
        if tol > 0.0 {
            [0, 1, 2].map(|k| ((p[k] - lo[k]) / cell).floor() as i64)
        } else {
            [0; 3]
        }
    };
    let mut grid: HashMap<[i64; 3], Vec<usize>> = HashMap::new();
    let mut kept: Vec<[f64; 3]> = Vec::new();
    let mut map = vec![usize::MAX; positions.len()];
    let tol2 = tol * tol;
    for (i, p) in positions.iter().enumerate() {
        if !used[i] {
            continue;
        }
        let k = key(*p);
        let mut found = None;
        'search: for dx in -1..=1i64 {
            for dy in -1..=1i64 {
                for dz in -1..=1i64 {
                    let nk = [
                        k[0].saturating_add(dx),
                        k[1].saturating_add(dy),
                        k[2].saturating_add(dz),
                    ];
                    if let Some(bucket) = grid.get(&nk) {
                        for &j in bucket {
                            let d = sub(kept[j], *p);
                            if dot(d, d) <= tol2 {
                                found = Some(j);
                                break 'search;
                            }
                        }
                    }
                    if tol <= 0.0 {
                        break 'search;
                    }
                }
            }
        }
        map[i] = match found {
            Some(j) => j,
            None => {
                kept.push(*p);
                grid.entry(k).or_default().push(kept.len() - 1);
                kept.len() - 1
            }
        };
    }
    (kept, map)
}

/// Triangles that have no area: their corners after welding.
#[derive(Debug, Default)]
pub(super) struct Degenerates {
    /// A corner repeated (after welding): such a triangle is no surface at all, and its edges
    /// cancel (`a -> b -> a`), so it is left out of the topology too.
    pub(super) repeated: Vec<bool>,
    /// Three distinct corners but (nearly) no area (a sliver): kept for the topology (it
    /// connects its neighbours), left out of the facets.
    pub(super) sliver: Vec<bool>,
    pub(super) count: usize,
    /// The first, with what is wrong with it.
    pub(super) first: Option<(usize, String)>,
}

pub(super) fn find_degenerate(
    raw: &RawMesh,
    vertices: &[[f64; 3]],
    triangles: &[[u32; 3]],
    diag: f64,
) -> Degenerates {
    let min_area = DEGENERATE_AREA_REL * diag * diag;
    let mut d = Degenerates {
        repeated: vec![false; triangles.len()],
        sliver: vec![false; triangles.len()],
        ..Degenerates::default()
    };
    for (t, tri) in triangles.iter().enumerate() {
        let [a, b, c] = tri.map(|i| vertices[i as usize]);
        let repeated = (0..3).find(|&k| tri[k] == tri[(k + 1) % 3]);
        let area = 0.5 * norm(cross(sub(b, a), sub(c, a)));
        if repeated.is_none() && area >= min_area && area > 0.0 {
            continue;
        }
        d.count += 1;
        match repeated {
            Some(_) => d.repeated[t] = true,
            None => d.sliver[t] = true,
        }
        if d.first.is_none() {
            let what = match repeated {
                Some(k) => format!(
                    "its corners {k} and {} are the same vertex {} {} after welding",
                    (k + 1) % 3,
                    tri[k],
                    fmt_point(vertices[tri[k] as usize])
                ),
                None => format!(
                    "its area {} m^2 is below {} m^2; corners {}, {}, {}",
                    fmt_num(area),
                    fmt_num(min_area),
                    fmt_point(a),
                    fmt_point(b),
                    fmt_point(c)
                ),
            };
            d.first = Some((t, format!("{}: {what}", raw.triangle_label(t))));
        }
    }
    d
}

/// Refuse the degenerate triangles (strict import) or a mesh that has nothing else.
pub(super) fn check_degenerate(
    path: &Path,
    d: &Degenerates,
    triangles: usize,
    refuse_any: bool,
) -> Result<(), MeshError> {
    match &d.first {
        Some((t, detail)) if refuse_any || d.count == triangles => Err(MeshError::Degenerate {
            path: path.to_path_buf(),
            first: *t,
            count: d.count,
            all: d.count == triangles,
            detail: detail.clone(),
        }),
        _ => Ok(()),
    }
}

/// At most this many example triangles in a message (a count gives the rest).
pub(super) const MAX_EXAMPLES: usize = 3;

/// Triangles with the same three vertices (after welding) as an earlier one, in any order.
#[derive(Debug, Default)]
pub(super) struct Duplicates {
    /// A later copy of an earlier triangle wound the same way: the same facet twice, left out
    /// (else the sand would push on it twice).
    pub(super) repeat: Vec<bool>,
    pub(super) repeats: usize,
    /// (copy, the earlier triangle it repeats), the first [`MAX_EXAMPLES`].
    pub(super) repeat_examples: Vec<(usize, usize)>,
    /// Triangles on the vertices of an earlier one wound the other way: the pair is a sheet of
    /// zero thickness, both of whose sides face out; both are kept.
    pub(super) opposite: usize,
    /// (triangle, the earlier one of opposite winding), the first [`MAX_EXAMPLES`].
    pub(super) opposite_examples: Vec<(usize, usize)>,
}

/// Find the duplicate triangles among those not `skip`ped. A triangle is keyed by its vertex
/// set; its winding is the parity of its corners' order against the sorted one. The first
/// triangle of each winding is kept; a later one of a winding already seen is a repeat.
pub(super) fn find_duplicates(triangles: &[[u32; 3]], skip: &[bool]) -> Duplicates {
    let mut d = Duplicates {
        repeat: vec![false; triangles.len()],
        ..Duplicates::default()
    };
    // Vertex set -> the first triangle of each winding.
    let mut first: HashMap<[u32; 3], [Option<usize>; 2]> = HashMap::with_capacity(triangles.len());
    for (t, tri) in triangles.iter().enumerate() {
        if skip[t] {
            continue;
        }
        // Rotate the smallest corner first (a rotation keeps the winding); the winding is then
        // whether the other two are in increasing order.
        let k = (0..3).min_by_key(|&k| tri[k]).unwrap_or(0);
        let (a, b, c) = (tri[k], tri[(k + 1) % 3], tri[(k + 2) % 3]);
        let winding = usize::from(b > c);
        let seen = first.entry([a, b.min(c), b.max(c)]).or_default();
        match (seen[winding], seen[1 - winding]) {
            (Some(earlier), _) => {
                d.repeat[t] = true;
                d.repeats += 1;
                if d.repeat_examples.len() < MAX_EXAMPLES {
                    d.repeat_examples.push((t, earlier));
                }
            }
            (None, other) => {
                seen[winding] = Some(t);
                if let Some(earlier) = other {
                    d.opposite += 1;
                    if d.opposite_examples.len() < MAX_EXAMPLES {
                        d.opposite_examples.push((t, earlier));
                    }
                }
            }
        }
    }
    d
}

/// How the triangles use their edges. Triangle indices are those of the list passed to
/// [`edge_use`]; the caller maps them back to the file's.
#[derive(Debug)]
pub(super) struct Topology {
    /// For each triangle, its neighbours across manifold edges and whether one of the two
    /// must be flipped (they traverse the shared edge in the same direction).
    pub(super) adjacency: Vec<Vec<(usize, bool)>>,
    pub(super) inconsistent_edges: usize,
    /// Directed edge as traversed by both triangles, and the triangles.
    pub(super) inconsistent_example: ([u32; 2], [usize; 2]),
    pub(super) boundary_edges: usize,
    /// A boundary edge (as its triangle traverses it) and its triangle.
    pub(super) boundary_example: Option<([u32; 2], usize)>,
    pub(super) nonmanifold_edges: usize,
    /// A non-manifold edge, the first [`MAX_EXAMPLES`] triangles that use it and how many do.
    pub(super) nonmanifold_example: Option<([u32; 2], Vec<usize>, usize)>,
}

pub(super) fn edge_use(triangles: &[[u32; 3]]) -> Topology {
    // (min vertex, max vertex, triangle, traversed min -> max)
    let mut uses: Vec<(u32, u32, usize, bool)> = Vec::with_capacity(3 * triangles.len());
    for (t, tri) in triangles.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (tri[k], tri[(k + 1) % 3]);
            uses.push((a.min(b), a.max(b), t, a < b));
        }
    }
    uses.sort_unstable();
    let mut topo = Topology {
        adjacency: vec![Vec::new(); triangles.len()],
        inconsistent_edges: 0,
        inconsistent_example: ([0u32; 2], [0usize; 2]),
        boundary_edges: 0,
        boundary_example: None,
        nonmanifold_edges: 0,
        nonmanifold_example: None,
    };
    for group in uses.chunk_by(|x, y| x.0 == y.0 && x.1 == y.1) {
        let (a, b) = (group[0].0, group[0].1);
        match group {
            [(_, _, t, fwd)] => {
                topo.boundary_edges += 1;
                if topo.boundary_example.is_none() {
                    let edge = if *fwd { [a, b] } else { [b, a] };
                    topo.boundary_example = Some((edge, *t));
                }
            }
            [(_, _, t1, f1), (_, _, t2, f2)] => {
                let same = f1 == f2;
                topo.adjacency[*t1].push((*t2, same));
                topo.adjacency[*t2].push((*t1, same));
                if same {
                    if topo.inconsistent_edges == 0 {
                        let edge = if *f1 { [a, b] } else { [b, a] };
                        topo.inconsistent_example = (edge, [*t1, *t2]);
                    }
                    topo.inconsistent_edges += 1;
                }
            }
            _ => {
                topo.nonmanifold_edges += 1;
                if topo.nonmanifold_example.is_none() {
                    let ts = group.iter().take(MAX_EXAMPLES).map(|u| u.2).collect();
                    topo.nonmanifold_example = Some(([a, b], ts, group.len()));
                }
            }
        }
    }
    topo
}

/// Whether every edge of these triangles is traversed as often in one direction as in the
/// other (a closed, oriented surface).
pub(super) fn balanced<'a>(triangles: impl Iterator<Item = &'a [u32; 3]>) -> bool {
    let mut net: HashMap<(u32, u32), i64> = HashMap::new();
    for tri in triangles {
        for k in 0..3 {
            let (a, b) = (tri[k], tri[(k + 1) % 3]);
            if a == b {
                continue;
            }
            let (key, d) = if a < b { ((a, b), 1) } else { ((b, a), -1) };
            *net.entry(key).or_default() += d;
        }
    }
    net.values().all(|&n| n == 0)
}

/// What [`orient`] found.
#[derive(Debug)]
pub(super) struct Orientation {
    /// Components that are balanced on their own but enclose no volume (a sheet covered on
    /// both sides): their first triangle, size and signed volume.
    pub(super) flat: Vec<(usize, usize, f64)>,
}

/// Make the winding consistent within each connected component (BFS flood over manifold
/// edges, flipping the minority), and each balanced component's signed volume positive. A
/// component that is not balanced on its own (open, or closed only together with others
/// across non-manifold edges) keeps the winding of most of its triangles in the file.
///
/// `label` maps an index of `triangles` to the file's triangle index for messages.
#[allow(clippy::too_many_arguments)]
pub(super) fn orient(
    path: &Path,
    vertices: &[[f64; 3]],
    triangles: &mut [[u32; 3]],
    adjacency: &[Vec<(usize, bool)>],
    label: &dyn Fn(usize) -> usize,
    fix_winding: bool,
    diag: f64,
    notes: &mut Vec<String>,
) -> Result<Orientation, MeshError> {
    let n = triangles.len();
    let mut component = vec![usize::MAX; n];
    let mut flip = vec![false; n];
    let mut components: Vec<Vec<usize>> = Vec::new();
    for seed in 0..n {
        if component[seed] != usize::MAX {
            continue;
        }
        let id = components.len();
        let mut members = vec![seed];
        component[seed] = id;
        let mut queue = VecDeque::from([seed]);
        while let Some(t) = queue.pop_front() {
            for &(u, parity) in &adjacency[t] {
                let want = flip[t] ^ parity;
                if component[u] == usize::MAX {
                    component[u] = id;
                    flip[u] = want;
                    members.push(u);
                    queue.push_back(u);
                } else if flip[u] != want {
                    return Err(MeshError::NonOrientable {
                        path: path.to_path_buf(),
                        triangle: label(seed),
                        triangles: members.len(),
                    });
                }
            }
        }
        components.push(members);
    }
    let mut flipped = 0usize;
    let mut flipped_components = 0usize;
    for members in &components {
        let k = members.iter().filter(|&&t| flip[t]).count();
        if k == 0 {
            continue;
        }
        // Keep the majority as it is.
        let flip_set = k <= members.len() - k;
        let count = if flip_set { k } else { members.len() - k };
        if count == 0 {
            continue;
        }
        flipped += count;
        flipped_components += 1;
        for &t in members {
            if flip[t] == flip_set {
                triangles[t].swap(1, 2);
            }
        }
    }
    if flipped > 0 {
        let where_ = if components.len() > 1 {
            format!(
                " in {flipped_components} of {} components",
                components.len()
            )
        } else {
            String::new()
        };
        notes.push(format!(
            "flipped {flipped} of {n} triangles to make the winding consistent{where_}"
        ));
    }
    let (lo, hi) = bbox(vertices.iter().copied());
    let r = mid(lo, hi);
    let zero = ZERO_VOLUME_REL * diag * diag * diag;
    let mut flat = Vec::new();
    for (c, members) in components.iter().enumerate() {
        if !balanced(members.iter().map(|&t| &triangles[t])) {
            continue;
        }
        let v: f64 = members
            .iter()
            .map(|&t| tet_volume(triangles[t].map(|i| sub(vertices[i as usize], r))))
            .sum();
        let first = members.iter().copied().min().map_or(0, label);
        if v.abs() <= zero {
            flat.push((first, members.len(), v));
            continue;
        }
        if v < 0.0 {
            if !fix_winding {
                return Err(MeshError::InwardFacing {
                    path: path.to_path_buf(),
                    triangle: first,
                    triangles: members.len(),
                    signed_volume_m3: v,
                });
            }
            for &t in members {
                triangles[t].swap(1, 2);
            }
            if components.len() == 1 {
                notes.push(format!(
                    "the surface faced inward (signed volume {} m^3): flipped all {} triangles",
                    fmt_num(v),
                    members.len()
                ));
            } else {
                notes.push(format!(
                    "closed surface {} of {} (containing triangle {first}, {} triangles) faced inward (signed volume {} m^3): flipped all its triangles",
                    c + 1,
                    components.len(),
                    members.len(),
                    fmt_num(v)
                ));
            }
        }
    }
    Ok(Orientation { flat })
}
