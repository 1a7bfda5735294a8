//! Corpus check (ignored by default; needs ../shared/corpus):
//! `cargo test --release -p wrl-codec --test mesh_corpus -- --ignored --nocapture`.
//!
//! A deliberately small extractor pulls the arrays of every IndexedFaceSet out of each file
//! (gzip files through the `gzip` program); the real extraction belongs to wrl-scene. Every
//! extracted IFS must round trip (same polygons and corner order, positions and texture
//! coordinates within half a step, attributes exact) or be refused with a reason.

mod support;

use std::collections::HashMap;
use std::path::Path;
use support::index_faces;
use wrl_codec::mesh::*;

fn tokens(text: &str) -> Vec<&str> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        if c == b'#' {
            while i < b.len() && b[i] != b'\n' && b[i] != b'\r' {
                i += 1;
            }
        } else if c.is_ascii_whitespace() || c == b',' {
            i += 1;
        } else if b"{}[]".contains(&c) {
            out.push(&text[i..i + 1]);
            i += 1;
        } else if c == b'"' {
            let s = i;
            i += 1;
            while i < b.len() && b[i] != b'"' {
                if b[i] == b'\\' {
                    i += 1;
                }
                i += 1;
            }
            i = (i + 1).min(b.len());
            out.push(&text[s..i]);
        } else {
            let s = i;
            while i < b.len() && !b[i].is_ascii_whitespace() && !b"{}[],#\"".contains(&b[i]) {
                i += 1;
            }
            out.push(&text[s..i]);
        }
    }
    out
}

struct P<'a> {
    t: Vec<&'a str>,
    defs: HashMap<String, Vec<f32>>,
}

impl<'a> P<'a> {
    /// Numbers of an MF field value at i (bracketed or a single run); returns (values, next).
    fn numbers(&self, mut i: usize) -> Option<(Vec<&'a str>, usize)> {
        let mut v = Vec::new();
        if self.t.get(i) == Some(&"[") {
            i += 1;
            while i < self.t.len() && self.t[i] != "]" {
                v.push(self.t[i]);
                i += 1;
            }
            Some((v, i + 1))
        } else {
            while i < self.t.len() && self.t[i].parse::<f64>().is_ok() {
                v.push(self.t[i]);
                i += 1;
            }
            Some((v, i))
        }
    }
    /// A node value holding a float array field `inner` (Coordinate point, Color color ...).
    fn node_floats(&mut self, mut i: usize, inner: &str) -> (Option<Vec<f32>>, usize) {
        let mut def = None;
        match self.t.get(i).copied() {
            Some("USE") => {
                return (
                    self.t.get(i + 1).and_then(|n| self.defs.get(*n).cloned()),
                    i + 2,
                )
            }
            Some("NULL") => return (None, i + 1),
            Some("IS") => return (None, i + 2),
            Some("DEF") => {
                def = self.t.get(i + 1).map(|s| s.to_string());
                i += 2;
            }
            _ => {}
        }
        i += 1; // type name
        if self.t.get(i) != Some(&"{") {
            return (None, i);
        }
        i += 1;
        let mut depth = 0;
        let mut vals = None;
        while i < self.t.len() {
            match self.t[i] {
                "{" | "[" => depth += 1,
                "}" | "]" if depth == 0 => break,
                "}" | "]" => depth -= 1,
                w if depth == 0 && w == inner => {
                    let (v, n) = self.numbers(i + 1).unwrap();
                    vals = v
                        .iter()
                        .map(|s| s.parse::<f32>().ok())
                        .collect::<Option<Vec<f32>>>();
                    i = n;
                    continue;
                }
                _ => {}
            }
            i += 1;
        }
        if let (Some(d), Some(v)) = (def, &vals) {
            self.defs.insert(d, v.clone());
        }
        (vals, i + 1)
    }
}

#[derive(Default)]
struct Ifs {
    points: Option<Vec<f32>>,
    tex: Option<Vec<f32>>,
    color: Option<Vec<f32>>,
    normal: Option<Vec<f32>>,
    ints: HashMap<&'static str, Vec<i32>>,
    bools: HashMap<&'static str, bool>,
    bad: bool,
}

fn extract(text: &str) -> Vec<Ifs> {
    let mut p = P {
        t: tokens(text),
        defs: HashMap::new(),
    };
    let mut out = Vec::new();
    let mut i = 0;
    while i < p.t.len() {
        // Record DEF'd Coordinate/TextureCoordinate nodes outside IFS too.
        if p.t[i] == "DEF"
            && i + 2 < p.t.len()
            && ["Coordinate", "TextureCoordinate"].contains(&p.t[i + 2])
        {
            let inner = "point";
            let (_, n) = p.node_floats(i, inner);
            i = n;
            continue;
        }
        if p.t[i] != "IndexedFaceSet" || p.t.get(i + 1) != Some(&"{") {
            i += 1;
            continue;
        }
        i += 2;
        let mut ifs = Ifs::default();
        let mut depth = 0;
        while i < p.t.len() {
            let w = p.t[i];
            match w {
                "{" | "[" => depth += 1,
                "}" | "]" if depth == 0 => break,
                "}" | "]" => depth -= 1,
                _ if depth == 0 => {
                    let node = match w {
                        "coord" => Some(("point", 0)),
                        "texCoord" => Some(("point", 1)),
                        "color" => Some(("color", 2)),
                        "normal" => Some(("vector", 3)),
                        _ => None,
                    };
                    if let Some((inner, slot)) = node {
                        if p.t.get(i + 1) == Some(&"IS") {
                            ifs.bad = true;
                        }
                        let (v, n) = p.node_floats(i + 1, inner);
                        match slot {
                            0 => ifs.points = v,
                            1 => ifs.tex = v,
                            2 => ifs.color = v,
                            _ => ifs.normal = v,
                        }
                        i = n;
                        continue;
                    }
                    let idx = ["coordIndex", "texCoordIndex", "colorIndex", "normalIndex"]
                        .into_iter()
                        .find(|&f| f == w);
                    if let Some(f) = idx {
                        if p.t.get(i + 1) == Some(&"IS") {
                            ifs.bad = true;
                            i += 2;
                            continue;
                        }
                        let (v, n) = p.numbers(i + 1).unwrap();
                        match v
                            .iter()
                            .map(|s| s.parse::<i32>().ok())
                            .collect::<Option<Vec<i32>>>()
                        {
                            Some(v) => {
                                ifs.ints.insert(f, v);
                            }
                            None => ifs.bad = true,
                        }
                        i = n;
                        continue;
                    }
                    let flag = ["colorPerVertex", "normalPerVertex"]
                        .into_iter()
                        .find(|&f| f == w);
                    if let Some(f) = flag {
                        ifs.bools.insert(f, p.t.get(i + 1) != Some(&"FALSE"));
                        i += 2;
                        continue;
                    }
                }
                _ => {}
            }
            i += 1;
        }
        out.push(ifs);
        i += 1;
    }
    out
}

fn triples(v: &[f32]) -> Vec<[f32; 3]> {
    v.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect()
}

thread_local! {
    static TOTALS: std::cell::RefCell<[u64; 8]> = const { std::cell::RefCell::new([0; 8]) };
}

fn mesh_input(ifs: &Ifs) -> MeshInput {
    let points = triples(ifs.points.as_ref().expect("points"));
    let ci = ifs.ints.get("coordIndex").cloned().unwrap_or_default();
    let attr = |vals: &Option<Vec<f32>>, idx: &str, flag: &str| {
        vals.as_ref().map(|v| Attribute {
            values: triples(v),
            index: ifs.ints.get(idx).cloned().unwrap_or_default(),
            per_vertex: *ifs.bools.get(flag).unwrap_or(&true),
        })
    };
    MeshInput {
        points,
        coord_index: ci,
        tex_coords: ifs
            .tex
            .as_ref()
            .map(|v| v.chunks_exact(2).map(|c| [c[0], c[1]]).collect()),
        tex_coord_index: ifs.ints.get("texCoordIndex").cloned().unwrap_or_default(),
        color: attr(&ifs.color, "colorIndex", "colorPerVertex"),
        normal: attr(&ifs.normal, "normalIndex", "normalPerVertex"),
    }
}

fn check(ifs: &Ifs, opts: &MeshOptions) -> Result<(), String> {
    ifs.points.as_ref().ok_or("no points")?;
    let input = mesh_input(ifs);
    let ci = input.coord_index.clone();
    let (c, rep) = encode_mesh_report(&input, opts)
        .map_err(|e| format!("refused {:?}: {}", e.kind, e.message))?;
    let d = decode_mesh_with(&c, false).map_err(|e| format!("DECODE FAILED: {e}"))?;
    let (mut v3_node, data) = wrl_codec::mesh::v3::to_version_3(&c);
    wrl_codec::mesh::v3::from_version_3(&mut v3_node, &data, true)
        .map_err(|e| format!("VERSION 3 DECODE FAILED: {e}"))?;
    v3_node.version = c.version;
    if v3_node != c {
        return Err("version 3 does not give back the node's symbols".into());
    }
    if !opts.keep_isolated {
        TOTALS.with(|t| {
            let mut t = t.borrow_mut();
            let (l, s) = (&rep.labels, &rep.stats);
            for (k, v) in [
                l.s,
                l.m,
                l.h,
                s.zipped_slits,
                s.fan_copies + s.face_copies,
                s.dropped_faces,
                (c.pred == 1) as u32,
                1,
            ]
            .into_iter()
            .enumerate()
            {
                t[k] += v as u64;
            }
        });
    }
    let step = |g: &Option<&CodedPoints<3>>| match g {
        Some(CodedPoints::Grid {
            grid: Grid::Step(s),
            ..
        }) => *s as f64,
        _ => 0.0,
    };
    let ps = step(&Some(&c.coord));
    let ts = match &c.tex_coord {
        Some(CodedPoints::Grid {
            grid: Grid::Step(s),
            ..
        }) => *s as f64,
        _ => 0.0,
    };
    let close = |a: f32, b: f32, s: f64| {
        ((a - b).abs() as f64) <= s / 2.0 * (1.0 + 1e-6) + a.abs().max(b.abs()) as f64 * 1.2e-7
    };
    for (v, p) in d.points.iter().enumerate() {
        let o = input.points[rep.vertex_source[v] as usize];
        if !(0..3).all(|k| close(p[k], o[k], ps)) {
            return Err(format!("BAD POSITION {v}"));
        }
    }
    let tfaces = index_faces(&d.tex_coord_index);
    let mut k = 0;
    for (j, f) in d.faces().iter().enumerate() {
        for (m, &v) in f.iter().enumerate() {
            let pos = rep.corner_source[k] as usize;
            if ci[pos] as u32 != rep.vertex_source[v as usize] {
                return Err("BAD CORNER".into());
            }
            if let Some(tc) = &input.tex_coords {
                let dt = d.tex_coords.as_ref().unwrap();
                let (got, want) = if input.tex_coord_index.is_empty() {
                    (dt[v as usize], tc[rep.vertex_source[v as usize] as usize])
                } else {
                    // Positions align because the structures match.
                    let runs_ci: Vec<usize> = (0..ci.len()).filter(|&i| ci[i] != -1).collect();
                    let _ = runs_ci;
                    (
                        dt[tfaces[j][m] as usize],
                        tc[align(&ci, &input.tex_coord_index, pos) as usize],
                    )
                };
                if !(close(got[0], want[0], ts) && close(got[1], want[1], ts)) {
                    return Err("BAD TEXCOORD".into());
                }
            }
            k += 1;
        }
    }
    // Every corner shows the colour and normal it had, whatever layout the node stores them in.
    let faces = d.faces();
    for (name, want, got) in [
        ("COLOR", &input.color, &d.color),
        ("NORMAL", &input.normal, &d.normal),
    ] {
        let (Some(w), Some(g)) = (want, got) else {
            continue;
        };
        let mut k = 0;
        for (j, f) in faces.iter().enumerate() {
            for &v in f {
                let pos = rep.corner_source[k] as usize;
                let decoded = corner_value(g, v as usize, j, || g.index.get(k + j).copied());
                let original = corner_value(
                    w,
                    rep.vertex_source[v as usize] as usize,
                    face_at(&ci, pos),
                    || Some(align(&ci, &w.index, pos)),
                );
                if decoded != original {
                    return Err(format!("BAD {name} at decoded face {j}"));
                }
                k += 1;
            }
        }
    }
    Ok(())
}

/// The value an attribute gives a corner of `vertex` in `face`; `corner_index` is the corner's
/// entry of a per-corner index.
fn corner_value(
    a: &Attribute,
    vertex: usize,
    face: usize,
    corner_index: impl Fn() -> Option<i32>,
) -> Option<[f32; 3]> {
    let i = match (a.per_vertex, a.index.is_empty()) {
        (true, true) => Some(vertex as i32),
        (true, false) => corner_index(),
        (false, true) => Some(face as i32),
        (false, false) => a.index.get(face).copied(),
    };
    a.values.get(usize::try_from(i?).ok()?).copied()
}

/// The number of the face (non-empty run of `ci`) that holds position `pos`.
fn face_at(ci: &[i32], pos: usize) -> usize {
    let mut faces = 0;
    let mut start = 0;
    for (i, &x) in ci.iter().enumerate().take(pos) {
        if x == -1 {
            if i > start {
                faces += 1;
            }
            start = i + 1;
        }
    }
    faces
}

/// The entry of `other` that belongs to `coordIndex[pos]` (same run, same offset).
fn align(ci: &[i32], other: &[i32], pos: usize) -> i32 {
    let run_no = |a: &[i32], p: usize| {
        let mut r = 0;
        let mut start = 0;
        for (i, &x) in a.iter().enumerate().take(p) {
            if x == -1 {
                if i > start {
                    r += 1;
                }
                start = i + 1;
            }
        }
        (r, p - start)
    };
    let (r, off) = run_no(ci, pos);
    let mut count = 0;
    let mut start = 0;
    for i in 0..=other.len() {
        if i == other.len() || other[i] == -1 {
            if i > start {
                if count == r {
                    return other[start + off];
                }
                count += 1;
            }
            start = i + 1;
        }
    }
    -1
}

#[test]
#[ignore]
fn corpus_round_trip() {
    let root = match std::env::var_os("WRL_CORPUS") {
        Some(p) => Path::new(&p).to_path_buf(),
        None => Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/corpus"),
    };
    if !root.exists() {
        eprintln!("no corpus at {}", root.display());
        return;
    }
    let mut files = Vec::new();
    for cat in ["animated", "meshes", "cad", "features"] {
        let mut stack = vec![root.join(cat)];
        while let Some(d) = stack.pop() {
            for e in std::fs::read_dir(&d).unwrap().flatten() {
                let p = e.path();
                if p.is_dir() {
                    stack.push(p);
                } else {
                    files.push(p);
                }
            }
        }
    }
    files.sort();
    let mut reasons: HashMap<String, usize> = HashMap::new();
    let (mut ok, mut total) = (0, 0);
    let mut failures = Vec::new();
    for f in &files {
        let Ok(bytes) = wrl_corpus::read_maybe_gzip(f) else {
            continue;
        };
        let text = String::from_utf8_lossy(&bytes);
        for (n, ifs) in extract(&text).iter().enumerate() {
            if ifs.bad || ifs.points.is_none() {
                *reasons
                    .entry("not extracted (IS/USE/PROTO field)".into())
                    .or_default() += 1;
                continue;
            }
            total += 1;
            for opts in [
                MeshOptions::default(),
                MeshOptions {
                    keep_isolated: true,
                    predictor: PredictorChoice::Parallelogram,
                    merge_equal_uv: true,
                    ..Default::default()
                },
                MeshOptions {
                    face_constant_indices: true,
                    values_per_face: [true; 2],
                    ..Default::default()
                },
            ] {
                match check(ifs, &opts) {
                    Ok(()) => {}
                    Err(e) if e.starts_with("refused") => {
                        if !e.contains("NoValidFace") {
                            eprintln!("  {} #{n}: {e}", f.display());
                        }
                        *reasons
                            .entry(e.split(':').next().unwrap().to_string())
                            .or_default() += 1;
                        break;
                    }
                    Err(e) => {
                        failures.push(format!("{} #{n}: {e}", f.display()));
                        break;
                    }
                }
            }
            ok += 1;
        }
    }
    let refused: usize = reasons
        .iter()
        .filter(|(k, _)| k.starts_with("refused"))
        .map(|(_, v)| v)
        .sum();
    eprintln!(
        "IFS extracted {total}; round trip or refusal checked {ok}; failures {}; refused {refused}",
        failures.len()
    );
    let mut r: Vec<_> = reasons.into_iter().collect();
    r.sort();
    for (k, v) in r {
        eprintln!("  {v:6}  {k}");
    }
    TOTALS.with(|t| {
        let t = t.borrow();
        eprintln!(
            "labels S {} M {} H {}; zipped slits {}; copy vertices {}; dropped faces {}; pred 1 chosen {} of {}",
            t[0], t[1], t[2], t[3], t[4], t[5], t[6], t[7]
        );
    });
    for f in failures.iter().take(20) {
        eprintln!("FAIL {f}");
    }
    assert!(failures.is_empty());
}

/// meshes/MCM-4350FISH.wrl colours each face through a per-face colorIndex (1, 2, 3, … in the
/// original face order) and gives each face one normal through a per-corner normalIndex: with
/// `values_per_face` both are stored as values in decoded face order where each value is used
/// about once, and every corner still shows the colour and normal it had.
#[test]
fn per_face_indices_become_values_in_face_order_on_the_fish() {
    let Some(root) = wrl_corpus::corpus_for_test() else {
        return;
    };
    let bytes = wrl_corpus::read_maybe_gzip(&root.join("meshes/MCM-4350FISH.wrl")).unwrap();
    let text = String::from_utf8_lossy(&bytes);
    let options = MeshOptions {
        face_constant_indices: true,
        values_per_face: [true; 2],
        ..Default::default()
    };
    let meshes = extract(&text);
    assert_eq!(meshes.len(), 10);
    let mut without_index = [0, 0];
    for ifs in &meshes {
        check(ifs, &options).unwrap();
        let (c, _) = encode_mesh_report(&mesh_input(ifs), &options).unwrap();
        for (n, a) in [&c.color, &c.normal].into_iter().enumerate() {
            let a = a.as_ref().unwrap();
            without_index[n] += (a.index.is_empty() && !a.per_vertex) as usize;
        }
    }
    // The meshes whose palettes are each colour's only use (values ≥ 4/5 of the faces).
    assert_eq!(
        without_index,
        [5, 5],
        "meshes stored with values per face (colours, normals)"
    );
}

/// The degree-duality coder (an experiment, not in the coded format) on every IndexedFaceSet
/// of the corpus: each one it accepts decodes to the same faces (same cyclic order of vertices,
/// same orientation) under the permutation the encoder returns; the others are refused with a
/// reason. Fails, not skips, without the corpus when CI is set.
#[test]
fn degree_duality_round_trips_every_corpus_mesh_it_accepts() {
    use std::collections::BTreeSet;
    use wrl_codec::mesh::degree_duality;
    let Some(root) = wrl_corpus::corpus_for_test() else {
        return;
    };
    let canonical = |ci: &[i32], map: &dyn Fn(u32) -> u32| -> BTreeSet<Vec<u32>> {
        ci.split(|&i| i == -1)
            .filter(|f| !f.is_empty())
            .map(|f| {
                let f: Vec<u32> = f.iter().map(|&i| map(i as u32)).collect();
                let k = (0..f.len()).min_by_key(|&i| f[i]).unwrap();
                (0..f.len()).map(|j| f[(k + j) % f.len()]).collect()
            })
            .collect()
    };
    let (mut accepted, mut refused, mut faces) = (0, 0, 0);
    for (name, path) in wrl_corpus::scene_paths(&root) {
        let Ok(bytes) = wrl_corpus::read_maybe_gzip(&path) else {
            continue;
        };
        let text = String::from_utf8_lossy(&bytes);
        for (n, ifs) in extract(&text).iter().enumerate() {
            let Some(ci) = ifs.ints.get("coordIndex") else {
                continue;
            };
            if ifs.bad || ci.is_empty() {
                continue;
            }
            let e = match degree_duality::encode(ci) {
                Ok(e) => e,
                Err(why) => {
                    // Only meshes it cannot code: no internal error, no exhausted budget.
                    assert!(
                        !why.0.contains("internal") && !why.0.contains("list steps"),
                        "{name} #{n}: {why}"
                    );
                    refused += 1;
                    continue;
                }
            };
            let back = degree_duality::decode(&e.bytes)
                .unwrap_or_else(|why| panic!("{name} #{n}: its own stream: {why}"));
            let original = canonical(ci, &|v| v);
            faces += original.len();
            assert_eq!(
                canonical(&back, &|v| e.new_to_old[v as usize]),
                original,
                "{name} #{n}"
            );
            accepted += 1;
        }
    }
    eprintln!("degree duality: {accepted} meshes ({faces} faces) round trip, {refused} refused");
    assert!(accepted > 1000, "{accepted}");
}

/// Sizes for tuning the degree-duality contexts (ignored):
/// `cargo test --release -p wrl-codec --test mesh_corpus degree_duality_sizes -- --ignored --nocapture`.
/// Per category, over the extracted IndexedFaceSets whose Face Fixer connectivity the
/// degree-duality coder accepts: the Face Fixer version 3 label section and the degree-duality
/// stream in bytes (before base64), and where the degree-duality bytes go.
#[test]
#[ignore]
fn degree_duality_sizes() {
    use wrl_codec::mesh::degree_duality;
    let Some(root) = wrl_corpus::corpus_for_test() else {
        return;
    };
    for cat in ["animated", "cad", "meshes"] {
        let (mut meshes, mut vertices, mut ff, mut dd) = (0usize, 0usize, 0usize, 0usize);
        let mut classes = vec![0usize; degree_duality::CLASSES.len()];
        for (name, path) in wrl_corpus::scene_paths(&root) {
            if !name.starts_with(cat) {
                continue;
            }
            let Ok(bytes) = wrl_corpus::read_maybe_gzip(&path) else {
                continue;
            };
            let text = String::from_utf8_lossy(&bytes);
            for ifs in extract(&text) {
                let (Some(ci), Some(points)) = (ifs.ints.get("coordIndex"), &ifs.points) else {
                    continue;
                };
                if ifs.bad {
                    continue;
                }
                let Ok(code) = encode_connectivity(points.len() / 3, ci, false) else {
                    continue;
                };
                let mut faces = Vec::new();
                for f in code.conn.faces() {
                    faces.extend(f.iter().map(|&v| v as i32));
                    faces.push(-1);
                }
                let Ok((e, c)) = degree_duality::encode_profiled(&faces, true) else {
                    continue;
                };
                meshes += 1;
                vertices += e.new_to_old.len();
                ff += v3::label_section(&code.stream).len();
                dd += e.bytes.len();
                for (t, x) in classes.iter_mut().zip(c) {
                    *t += x - 4;
                }
            }
        }
        let bpv = |b: usize| 8.0 * b as f64 / vertices as f64;
        eprintln!(
            "{cat}: {meshes} meshes, {vertices} vertices; Face Fixer {ff} ({:.3} b/v), degree duality {dd} ({:.3} b/v), {:.3}",
            bpv(ff),
            bpv(dd),
            dd as f64 / ff as f64
        );
        for (k, x) in degree_duality::CLASSES.iter().zip(&classes) {
            eprintln!("    {k}: {x} ({:.3} b/v)", bpv(*x));
        }
    }
}

/// Degree-duality decode speed on meshes/WAIST.wrl, the corpus's largest mesh (ignored):
/// `cargo test --release -p wrl-codec --test mesh_corpus degree_duality_decode_speed -- --ignored --nocapture`.
#[test]
#[ignore]
fn degree_duality_decode_speed() {
    use wrl_codec::mesh::degree_duality;
    let Some(root) = wrl_corpus::corpus_for_test() else {
        return;
    };
    let bytes = wrl_corpus::read_maybe_gzip(&root.join("meshes/WAIST.wrl")).unwrap();
    let ifs = extract(&String::from_utf8_lossy(&bytes)).remove(0);
    let ci = &ifs.ints["coordIndex"];
    let code = encode_connectivity(ifs.points.as_ref().unwrap().len() / 3, ci, false).unwrap();
    let mut faces = Vec::new();
    for f in code.conn.faces() {
        faces.extend(f.iter().map(|&v| v as i32));
        faces.push(-1);
    }
    let n = code.conn.num_faces() as f64;
    let start = std::time::Instant::now();
    let e = degree_duality::encode(&faces).unwrap();
    let enc = start.elapsed().as_secs_f64();
    let mut best = f64::INFINITY;
    for _ in 0..20 {
        let start = std::time::Instant::now();
        std::hint::black_box(degree_duality::decode(&e.bytes).unwrap());
        best = best.min(start.elapsed().as_secs_f64());
    }
    eprintln!(
        "WAIST: {n} faces; encode {:.1} ms ({:.2} M faces/s), decode {:.1} ms ({:.2} M faces/s)",
        enc * 1e3,
        n / enc / 1e6,
        best * 1e3,
        n / best / 1e6
    );
}
