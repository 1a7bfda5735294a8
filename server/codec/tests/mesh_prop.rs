//! Property tests: random messy polygon meshes round trip through the mesh coder.

mod support;

use proptest::prelude::*;
use support::{canon, cleaned_faces, index_faces};
use wrl_codec::mesh::{decode_connectivity, encode_connectivity};

/// A small deterministic generator (xorshift64*).
pub struct Rng(u64);
#[allow(clippy::should_implement_trait)]
impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(seed.wrapping_mul(0x9E3779B97F4A7C15) | 1)
    }
    pub fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545F4914F6CDD1D)
    }
    pub fn below(&mut self, n: u64) -> u64 {
        self.next() % n.max(1)
    }
    pub fn chance(&mut self, p: f64) -> bool {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64 <= p
    }
}

/// A torus-like grid of `w`×`h` cells (w, h ≥ 3), periodic in each direction or not, with
/// cells as quads or split into triangles; `g` extra handles are made by gluing.
fn grid(
    rng: &mut Rng,
    base: i32,
    w: i32,
    h: i32,
    wrap_x: bool,
    wrap_y: bool,
) -> (Vec<Vec<i32>>, i32) {
    let cols = if wrap_x { w } else { w + 1 };
    let rows = if wrap_y { h } else { h + 1 };
    let v = |i: i32, j: i32| base + (i % cols) + cols * (j % rows);
    let mut faces = Vec::new();
    for j in 0..h {
        for i in 0..w {
            let (a, b, c, d) = (v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1));
            match rng.below(4) {
                0 => {
                    faces.push(vec![a, b, c]);
                    faces.push(vec![a, c, d]);
                }
                1 => {
                    faces.push(vec![a, b, d]);
                    faces.push(vec![b, c, d]);
                }
                _ => faces.push(vec![a, b, c, d]),
            }
        }
    }
    // Merge some neighbouring quads into hexagons? Keep degrees varied: merge two faces that
    // share an edge into one polygon occasionally.
    (faces, cols * rows)
}

/// Builds a random messy mesh; returns (point count, coordIndex).
pub fn messy_mesh(seed: u64) -> (usize, Vec<i32>) {
    let mut rng = Rng::new(seed);
    let mut faces: Vec<Vec<i32>> = Vec::new();
    let mut nv = 0i32;
    let parts = 1 + rng.below(3);
    for _ in 0..parts {
        match rng.below(4) {
            0 => {
                // Random soup over few vertices: non-manifold edges and vertices galore.
                let n = 3 + rng.below(8) as i32;
                for _ in 0..1 + rng.below(12) {
                    let d = 3 + rng.below(5);
                    faces.push((0..d).map(|_| nv + rng.below(n as u64) as i32).collect());
                }
                nv += n;
            }
            k => {
                let w = 3 + rng.below(4) as i32;
                let h = 3 + rng.below(4) as i32;
                let (mut f, n) = grid(&mut rng, nv, w, h, k >= 2, k >= 3);
                // Holes: drop some faces.
                f.retain(|_| !rng.chance(0.12));
                faces.extend(f);
                nv += n;
            }
        }
    }
    // Polygon merges: join a triangle pair into a quad-ish polygon by concatenation is not
    // guaranteed planar, but connectivity does not care. Add a few big polygons.
    if rng.chance(0.3) {
        let d = 5 + rng.below(4) as i32;
        faces.push((0..d).map(|i| nv + i).collect());
        nv += d;
    }
    // Duplicate and back-to-back faces.
    for _ in 0..rng.below(3) {
        if faces.is_empty() {
            break;
        }
        let f = faces[rng.below(faces.len() as u64) as usize].clone();
        if rng.chance(0.5) {
            faces.push(f);
        } else {
            faces.push(f.into_iter().rev().collect());
        }
    }
    // Degenerate faces and repeated corners.
    if rng.chance(0.3) && nv > 0 {
        let a = rng.below(nv as u64) as i32;
        faces.push(vec![a, a, a]);
        faces.push(vec![a, (a + 1) % nv]);
    }
    if rng.chance(0.3) && !faces.is_empty() {
        let k = rng.below(faces.len() as u64) as usize;
        let c = faces[k][0];
        faces[k].insert(1, c);
    }
    // Shuffle face order and rotate cycles.
    for i in (1..faces.len()).rev() {
        let j = rng.below(i as u64 + 1) as usize;
        faces.swap(i, j);
    }
    for f in faces.iter_mut() {
        let r = rng.below(f.len() as u64) as usize;
        f.rotate_left(r);
    }
    // Isolated points.
    let extra = rng.below(3) as i32;
    let mut ci = Vec::new();
    for f in &faces {
        ci.extend_from_slice(f);
        ci.push(-1);
    }
    if rng.chance(0.5) {
        ci.pop(); // a missing final -1 is allowed
    }
    ((nv + extra) as usize, ci)
}

fn check_connectivity(seed: u64, keep_isolated: bool) {
    let (n, ci) = messy_mesh(seed);
    let expected = cleaned_faces(&ci);
    let c = match encode_connectivity(n, &ci, keep_isolated) {
        Ok(c) => c,
        Err(e) => {
            assert!(expected.is_empty(), "refused a mesh with faces: {e}");
            return;
        }
    };
    let d = decode_connectivity(&c.stream).unwrap();
    assert_eq!(d, c.conn);
    let src = c.vertex_source();
    let mut a: Vec<Vec<u32>> = expected.iter().map(|f| canon(f)).collect();
    let mut b: Vec<Vec<u32>> = d
        .faces()
        .iter()
        .map(|f| canon(&f.iter().map(|&v| src[v as usize]).collect::<Vec<_>>()))
        .collect();
    a.sort();
    b.sort();
    assert_eq!(a, b, "seed {seed}");
    // Each decoded corner maps to an input corner holding the same vertex.
    for (k, &pos) in c.corner_source().iter().enumerate() {
        assert_eq!(ci[pos as usize] as u32, src[d.face_verts[k] as usize]);
    }
    // dup pairs point at a connected original with the same source vertex.
    for &(copy, orig) in c.dup_pairs() {
        assert_eq!(src[copy as usize], src[orig as usize]);
        assert!(orig < c.connected_vertices());
    }
    if keep_isolated {
        let used: std::collections::HashSet<u32> = expected.iter().flatten().copied().collect();
        assert_eq!(src.len() - c.connected_vertices() as usize + used.len(), n);
    } else {
        assert_eq!(src.len(), c.connected_vertices() as usize);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]
    #[test]
    fn connectivity_round_trip(seed in any::<u64>(), keep in any::<bool>()) {
        check_connectivity(seed, keep);
    }
}

#[test]
fn connectivity_many_seeds() {
    for seed in 0..3000 {
        check_connectivity(seed, seed % 2 == 0);
    }
}

#[test]
fn generator_covers_the_hard_cases() {
    use wrl_codec::mesh::Label;
    let (mut m, mut s, mut l, mut holes, mut slits, mut fan, mut facec, mut multi) =
        (0, 0, 0, 0, 0, 0, 0, 0);
    for seed in 0..3000 {
        let (n, ci) = messy_mesh(seed);
        if let Ok(c) = encode_connectivity(n, &ci, false) {
            m += c
                .labels()
                .iter()
                .filter(|x| matches!(x, Label::M { .. }))
                .count();
            s += c.labels().iter().filter(|x| **x == Label::S).count();
            l += c.labels().iter().filter(|x| **x == Label::L).count();
            let st = c.stats();
            holes += st.holes;
            slits += st.zipped_slits;
            fan += st.fan_copies;
            facec += st.face_copies;
            multi += (c.components() > 1) as u32;
        }
    }
    eprintln!("M {m} S {s} L {l} holes {holes} slits {slits} fan copies {fan} face copies {facec} multi {multi}");
    assert!(
        m > 50
            && s > 50
            && l > 50
            && holes > 100
            && slits > 5
            && fan > 50
            && facec > 5
            && multi > 100
    );
}

// ---------------------------------------------------------------------------------------
// Whole-mesh round trip: connectivity, positions, texture coordinates, colors, normals.

use wrl_codec::mesh::{
    decode_mesh, decode_mesh_with, encode_mesh_report, normals, v3, Attribute, CodedPoints,
    GeometryCoding, MeshInput, MeshOptions, PredictorChoice,
};

fn rand_f32(rng: &mut Rng, scale: f32) -> f32 {
    ((rng.below(2_000_001) as f32) / 1_000_000.0 - 1.0) * scale
}

/// A random mesh with positions, seamed texture coordinates and random attributes.
pub fn messy_full(seed: u64, decimals: Option<u32>) -> (MeshInput, MeshOptions) {
    let (n, ci) = messy_mesh(seed);
    let mut rng = Rng::new(seed ^ 0xABCDEF);
    let scale = [1.0f32, 0.001, 250.0, 3.0e4][rng.below(4) as usize];
    let offset = [0.0f32, 1.0, -5000.0][rng.below(3) as usize];
    let points: Vec<[f32; 3]> = (0..n)
        .map(|_| {
            let mut p = [0f32; 3];
            for c in &mut p {
                *c = match decimals {
                    Some(d) => {
                        let k = rng.below(200_001) as i64 - 100_000;
                        format!("{}", k as f64 / 10f64.powi(d as i32))
                            .parse()
                            .unwrap()
                    }
                    None => rand_f32(&mut rng, scale) + offset,
                };
            }
            p
        })
        .collect();
    let mut input = MeshInput {
        points,
        coord_index: ci.clone(),
        ..Default::default()
    };
    let nfaces = index_faces(&ci).len();
    let ncorners = ci.iter().filter(|&&v| v != -1).count();
    match rng.below(3) {
        0 => {}
        1 => {
            // Per-vertex texture coordinates.
            input.tex_coords = Some(
                (0..n)
                    .map(|_| [rand_f32(&mut rng, 1.0), rand_f32(&mut rng, 1.0)])
                    .collect(),
            );
        }
        _ => {
            // Per-corner: mostly shared per vertex, with seams and some shared values.
            let mut tci = Vec::new();
            let mut face = 0;
            for &v in &ci {
                if v == -1 {
                    tci.push(-1);
                    face += 1;
                } else if rng.chance(0.2) {
                    tci.push((n + face % 7) as i32);
                } else {
                    tci.push(v);
                }
            }
            input.tex_coord_index = tci;
            let mut tc: Vec<[f32; 2]> = (0..n + 7)
                .map(|_| [rand_f32(&mut rng, 1.0), rand_f32(&mut rng, 1.0)])
                .collect();
            if rng.chance(0.3) {
                tc[1] = tc[0];
            }
            input.tex_coords = Some(tc);
        }
    }
    let attr = |rng: &mut Rng| -> Option<Attribute> {
        let rv = |rng: &mut Rng, k: usize| {
            (0..k)
                .map(|_| [rand_f32(rng, 1.0), rand_f32(rng, 1.0), rand_f32(rng, 1.0)])
                .collect::<Vec<_>>()
        };
        match rng.below(6) {
            0 => None,
            1 => Some(Attribute {
                values: rv(rng, n),
                index: vec![],
                per_vertex: true,
            }),
            2 => Some(Attribute {
                values: rv(rng, nfaces),
                index: vec![],
                per_vertex: false,
            }),
            3 => Some(Attribute {
                values: rv(rng, 5),
                index: (0..nfaces).map(|_| rng.below(5) as i32).collect(),
                per_vertex: false,
            }),
            4 => Some(Attribute {
                values: rv(rng, 9),
                index: ci
                    .iter()
                    .map(|&v| if v == -1 { -1 } else { rng.below(9) as i32 })
                    .collect(),
                per_vertex: true,
            }),
            // Constant on every face (version 2 stores it once per face).
            _ => {
                let mut face_value = rng.below(9) as i32;
                let mut index = Vec::with_capacity(ci.len());
                for &v in &ci {
                    if v == -1 {
                        index.push(-1);
                        face_value = rng.below(9) as i32;
                    } else {
                        index.push(face_value);
                    }
                }
                Some(Attribute {
                    values: rv(rng, 9),
                    index,
                    per_vertex: true,
                })
            }
        }
    };
    input.color = attr(&mut rng);
    input.normal = attr(&mut rng);
    let _ = ncorners;
    let positions = match decimals {
        Some(d) => GeometryCoding::Lossless { decimals: d },
        None => match rng.below(4) {
            0 => GeometryCoding::Raw,
            1 => GeometryCoding::AutoBits {
                tolerance: scale as f64 * 1e-3,
            },
            _ => GeometryCoding::Bits(1 + rng.below(24) as u32),
        },
    };
    let options = MeshOptions {
        positions,
        tex_coords: if rng.chance(0.2) {
            GeometryCoding::Raw
        } else {
            GeometryCoding::Bits(1 + rng.below(16) as u32)
        },
        predictor: [
            PredictorChoice::Delta,
            PredictorChoice::Parallelogram,
            PredictorChoice::Auto,
        ][rng.below(3) as usize],
        keep_isolated: rng.chance(0.5),
        merge_equal_uv: rng.chance(0.3),
        normal_scale: if rng.chance(0.3) {
            1 + rng.below(300) as i32
        } else {
            0
        },
        face_constant_indices: rng.chance(0.5),
        keep_vertex_order: rng.chance(0.3),
        // (Coding on a shared Coordinate has its own tests: mesh_shared_coord.rs.)
        shared_coord: false,
        values_per_face: [rng.chance(0.5), rng.chance(0.5)],
    };
    (input, options)
}

fn step_of<const D: usize>(c: &CodedPoints<D>) -> f64 {
    match c {
        CodedPoints::Raw(_) => 0.0,
        CodedPoints::Grid { grid, .. } => match grid {
            wrl_codec::mesh::Grid::Step(s) => *s as f64,
            wrl_codec::mesh::Grid::Decimal(d) => 10f64.powi(-(*d as i32)),
        },
    }
}

fn close(a: f32, b: f32, step: f64) -> bool {
    let tol = step / 2.0 * (1.0 + 1e-6) + (a.abs().max(b.abs()) as f64) * 1.2e-7 + 1e-30;
    ((a as f64) - (b as f64)).abs() <= tol
}

/// Version 3 carries exactly the symbols of the node it came from, and its `data` text is one
/// VRML string with nothing to escape.
fn check_version_3(c: &wrl_codec::mesh::CodedMesh, seed: u64) {
    let (mut back, data) = v3::to_version_3(c);
    assert!(
        data.bytes()
            .all(|b| b.is_ascii_alphanumeric() || b == b'+' || b == b'/'),
        "seed {seed}: {data}"
    );
    v3::from_version_3(&mut back, &data, true).unwrap_or_else(|e| panic!("seed {seed}: {e}"));
    back.version = c.version;
    assert_eq!(&back, c, "seed {seed}");
}

/// With `order`, the full decode puts every vertex (and every per-vertex value without an
/// index) where the input had it: the decoder's vertex v is the input's `src[v]`.
fn check_input_order(
    c: &wrl_codec::mesh::CodedMesh,
    d: &wrl_codec::mesh::DecodedMesh,
    src: &[u32],
    points: usize,
    seed: u64,
) {
    assert!(
        !c.order.is_empty() && c.version >= 2,
        "seed {seed}: no order"
    );
    let full = wrl_codec::mesh::decode_mesh(c).unwrap_or_else(|e| panic!("seed {seed}: {e}"));
    assert_eq!(full.points.len(), points, "seed {seed}: every input point");
    let moved: Vec<i32> = d
        .coord_index
        .iter()
        .map(|&v| if v < 0 { v } else { src[v as usize] as i32 })
        .collect();
    assert_eq!(
        full.coord_index, moved,
        "seed {seed}: coordIndex in input numbers"
    );
    for (v, p) in d.points.iter().enumerate() {
        assert_eq!(full.points[src[v] as usize], *p, "seed {seed}: point {v}");
    }
    if let (Some(t), Some(tf)) = (&d.tex_coords, &full.tex_coords) {
        if d.tex_coord_index.is_empty() {
            for (v, uv) in t.iter().enumerate() {
                assert_eq!(tf[src[v] as usize], *uv, "seed {seed}: texCoord {v}");
            }
        } else {
            assert_eq!((t, &d.tex_coord_index), (tf, &full.tex_coord_index));
        }
    }
    for (a, af) in [(&d.color, &full.color), (&d.normal, &full.normal)] {
        if let (Some(a), Some(af)) = (a, af) {
            if a.per_vertex && a.index.is_empty() {
                for (v, x) in a.values.iter().enumerate() {
                    assert_eq!(af.values[src[v] as usize], *x, "seed {seed}: value {v}");
                }
            } else {
                assert_eq!(a, af, "seed {seed}");
            }
        }
    }
}

pub fn check_full(seed: u64, decimals: Option<u32>) {
    let (input, options) = messy_full(seed, decimals);
    let ci = &input.coord_index;
    let (c, rep) = match encode_mesh_report(&input, &options) {
        Ok(x) => x,
        Err(e) => {
            assert!(cleaned_faces(ci).is_empty(), "seed {seed}: refused: {e}");
            return;
        }
    };
    let d = decode_mesh_with(&c, false).unwrap_or_else(|e| panic!("seed {seed}: {e}"));
    check_version_3(&c, seed);
    if options.keep_vertex_order {
        check_input_order(&c, &d, &rep.vertex_source, input.points.len(), seed);
    }
    let src = &rep.vertex_source;
    let faces = d.faces();
    let pstep = step_of(&c.coord);
    // Positions.
    for (v, p) in d.points.iter().enumerate() {
        let o = input.points[src[v] as usize];
        for k in 0..3 {
            if decimals.is_some() {
                assert_eq!(p[k], o[k], "seed {seed}: lossless position");
            } else {
                assert!(
                    close(p[k], o[k], pstep),
                    "seed {seed}: position {v}: {} vs {} step {pstep}",
                    p[k],
                    o[k]
                );
            }
        }
    }
    // Corners: same vertex as the input corner, cyclic order of the cleaned face.
    let mut k = 0;
    let runs: Vec<(usize, usize)> = {
        let mut r = Vec::new();
        let mut s = 0;
        for i in 0..=ci.len() {
            if i == ci.len() || ci[i] == -1 {
                if i > s {
                    r.push((s, i));
                }
                s = i + 1;
            }
        }
        r
    };
    let grid_angle = (3f64.sqrt() / (2.0 * options.normal_scale.max(1) as f64))
        .min(1.0)
        .asin()
        .to_degrees()
        + 1e-4;
    let tsteps = c.tex_coord.as_ref().map(step_of).unwrap_or(0.0);
    let tfaces = index_faces(&d.tex_coord_index);
    for (j, f) in faces.iter().enumerate() {
        let (rs, re) = runs[rep.face_source[j] as usize];
        let mut positions = Vec::new();
        for (m, &v) in f.iter().enumerate() {
            let pos = rep.corner_source[k] as usize;
            assert!(pos >= rs && pos < re);
            assert_eq!(ci[pos] as u32, src[v as usize]);
            positions.push(pos);
            if let Some(tc) = &input.tex_coords {
                let dt = d.tex_coords.as_ref().unwrap();
                let (got, want) = if input.tex_coord_index.is_empty() {
                    (dt[v as usize], tc[src[v as usize] as usize])
                } else {
                    (
                        dt[tfaces[j][m] as usize],
                        tc[input.tex_coord_index[pos] as usize],
                    )
                };
                for a in 0..2 {
                    assert!(
                        close(got[a], want[a], tsteps),
                        "seed {seed}: tex {} vs {}",
                        got[a],
                        want[a]
                    );
                }
            }
            // Colours and normals: each corner shows the value it had, whatever the layout
            // (`values_per_face` turns an index into values per face); a per-corner index keeps
            // its entries where the layout stays.
            for (name, ai, ao) in [
                ("color", &input.color, &d.color),
                ("normal", &input.normal, &d.normal),
            ] {
                if let (Some(ai), Some(ao)) = (ai, ao) {
                    let coded_pos = k + j; // one -1 per earlier face
                    if same_layout(ai, ao) && ai.per_vertex && !ai.index.is_empty() {
                        assert_eq!(ao.index[coded_pos], ai.index[pos]);
                    }
                    let got = shown(ao, v as usize, j, ao.index.get(coded_pos).copied());
                    let want = shown(
                        ai,
                        src[v as usize] as usize,
                        rep.face_source[j] as usize,
                        ai.index.get(pos).copied(),
                    );
                    let (got, want) = (got.unwrap(), want.unwrap());
                    if name == "normal" && options.normal_scale > 0 {
                        let angle = normals::max_angle_degrees(&[got], &[want]);
                        assert!(angle <= grid_angle, "seed {seed}: normal {angle}°");
                    } else {
                        assert_eq!(got, want, "seed {seed}: {name} of face {j}");
                    }
                }
            }
            k += 1;
        }
        // Increasing cyclically: exactly one descent at most.
        let descents = (0..positions.len())
            .filter(|&i| positions[(i + 1) % positions.len()] <= positions[i])
            .count();
        assert_eq!(descents, 1, "seed {seed}: corner order of face {j}");
    }
    // Per-vertex / per-face attributes, where the layout stays. Normals on a grid come back
    // within the grid's angle.
    for (name, ai, ao) in [
        ("color", &input.color, &d.color),
        ("normal", &input.normal, &d.normal),
    ] {
        if let Some((ai, ao)) = ai
            .as_ref()
            .zip(ao.as_ref())
            .filter(|(ai, ao)| same_layout(ai, ao))
        {
            let on_grid = name == "normal" && options.normal_scale > 0;
            let same = |got: [f32; 3], want: [f32; 3]| {
                if on_grid {
                    let angle = normals::max_angle_degrees(&[got], &[want]);
                    assert!(
                        angle <= grid_angle,
                        "seed {seed}: normal {got:?} vs {want:?}: {angle}° > {grid_angle}°"
                    );
                } else {
                    assert_eq!(got, want, "seed {seed}: {name}");
                }
            };
            match (ai.per_vertex, ai.index.is_empty()) {
                (true, true) => {
                    for (v, &s) in src.iter().enumerate().take(d.points.len()) {
                        same(ao.values[v], ai.values[s as usize]);
                    }
                }
                (false, true) => {
                    for j in 0..faces.len() {
                        same(ao.values[j], ai.values[rep.face_source[j] as usize]);
                    }
                }
                (false, false) => {
                    for j in 0..faces.len() {
                        assert_eq!(ao.index[j], ai.index[rep.face_source[j] as usize]);
                    }
                    ai.values
                        .iter()
                        .zip(&ao.values)
                        .for_each(|(w, g)| same(*g, *w));
                }
                (true, false) => ai
                    .values
                    .iter()
                    .zip(&ao.values)
                    .for_each(|(w, g)| same(*g, *w)),
            }
        }
    }
    // With dup applied: copies are gone and faces refer to the originals (in the decoder's
    // order: `order` is checked on its own above).
    let dd = decode_mesh(&wrl_codec::mesh::CodedMesh {
        order: Vec::new(),
        ..c.clone()
    })
    .unwrap();
    let copies = c.dup.len() / 2;
    assert_eq!(dd.points.len(), d.points.len() - copies);
    let is_copy: std::collections::HashSet<i32> = c.dup.chunks(2).map(|p| p[0]).collect();
    let kept_src: Vec<u32> = (0..src.len())
        .filter(|v| !is_copy.contains(&(*v as i32)))
        .map(|v| src[v])
        .collect();
    for (a, b) in dd.faces().iter().zip(&faces) {
        let a: Vec<u32> = a.iter().map(|&v| kept_src[v as usize]).collect();
        let b: Vec<u32> = b.iter().map(|&v| src[v as usize]).collect();
        assert_eq!(a, b);
    }
    // Unique sources after dup (each input vertex at most once).
    let mut s = kept_src.clone();
    s.sort();
    s.dedup();
    assert_eq!(s.len(), kept_src.len());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]
    #[test]
    fn full_round_trip(seed in any::<u64>()) {
        check_full(seed, None);
    }
    #[test]
    fn lossless_round_trip(seed in any::<u64>(), d in 0u32..7) {
        check_full(seed, Some(d));
    }
}

#[test]
fn full_many_seeds() {
    for seed in 0..1500 {
        check_full(seed, None);
        check_full(seed, Some((seed % 7) as u32));
    }
}

#[test]
fn full_generator_coverage() {
    let (
        mut fallback,
        mut lossless,
        mut bits,
        mut p1,
        mut grid,
        mut dup,
        mut iso,
        mut attrs,
        mut v2,
    ) = (0, 0, 0, 0, 0, 0, 0, 0, 0);
    for seed in 0..600 {
        for dec in [None, Some((seed % 7) as u32)] {
            let (input, options) = messy_full(seed, dec);
            if let Ok((c, rep)) = encode_mesh_report(&input, &options) {
                if dec.is_some() {
                    lossless += 1;
                    fallback += rep.position_lossless_fallback as u32;
                }
                bits += !c.tex_coord_index.is_empty() as u32;
                p1 += (c.pred == 1) as u32;
                grid += matches!(c.coord, CodedPoints::Grid { .. }) as u32;
                dup += !c.dup.is_empty() as u32;
                iso += (c.iso > 0) as u32;
                attrs += c.color.is_some() as u32 + c.normal.is_some() as u32;
                v2 += (c.version == 2) as u32;
            }
        }
    }
    eprintln!("lossless {lossless} fallback {fallback} texbits {bits} pred1 {p1} grid {grid} dup {dup} iso {iso} attrs {attrs} version2 {v2}");
    assert!(fallback * 20 < lossless, "lossless falls back too often");
    assert!(
        bits > 100 && p1 > 50 && grid > 300 && dup > 100 && iso > 50 && attrs > 300 && v2 > 200
    );
}

/// Whether two attributes are stored alike: per vertex or per face, with or without an index.
fn same_layout(a: &Attribute, b: &Attribute) -> bool {
    (a.per_vertex, a.index.is_empty()) == (b.per_vertex, b.index.is_empty())
}

/// The value an attribute shows at a corner of `vertex` in `face`; `corner_entry` is the
/// corner's entry of a per-corner index.
fn shown(a: &Attribute, vertex: usize, face: usize, corner_entry: Option<i32>) -> Option<[f32; 3]> {
    let i = match (a.per_vertex, a.index.is_empty()) {
        (true, true) => Some(vertex as i32),
        (true, false) => corner_entry,
        (false, true) => Some(face as i32),
        (false, false) => a.index.get(face).copied(),
    };
    a.values.get(usize::try_from(i?).ok()?).copied()
}
