//! Connectivity reference vectors of coding-spec §3.8 and §8.7, and decoder validation (§3.7).

mod support;

use support::{canon, index_faces};
use wrl_codec::mesh::{decode_connectivity, encode_connectivity, Label};

fn flat(faces: &[&[i32]]) -> Vec<i32> {
    let mut v = Vec::new();
    for f in faces {
        v.extend_from_slice(f);
        v.push(-1);
    }
    v
}

fn labels_text(l: &[Label]) -> String {
    l.iter()
        .map(|l| match l {
            Label::F(n) => format!("F{n}"),
            Label::H(n) => format!("H{n}"),
            Label::R => "R".into(),
            Label::L => "L".into(),
            Label::S => "S".into(),
            Label::E => "E".into(),
            Label::M { depth, offset, len } => format!("M({depth},{offset},{len})"),
        })
        .collect::<Vec<_>>()
        .join(" ")
}

fn faces_text(f: &[Vec<u32>]) -> String {
    f.iter()
        .map(|f| {
            f.iter()
                .map(|v| v.to_string())
                .collect::<Vec<_>>()
                .join(" ")
        })
        .collect::<Vec<_>>()
        .join(" -1 ")
}

/// Decoded faces, mapped back through new→old, are the original faces rotated.
fn assert_same_polygons(orig: &[i32], decoded: &[Vec<u32>], source: &[u32]) {
    let mut a: Vec<Vec<u32>> = index_faces(orig)
        .into_iter()
        .map(|f| canon(&f.iter().map(|&v| v as u32).collect::<Vec<_>>()))
        .collect();
    let mut b: Vec<Vec<u32>> = decoded
        .iter()
        .map(|f| canon(&f.iter().map(|&v| source[v as usize]).collect::<Vec<_>>()))
        .collect();
    a.sort();
    b.sort();
    assert_eq!(a, b);
}

pub fn cube() -> Vec<i32> {
    flat(&[
        &[0, 1, 3, 2],
        &[4, 6, 7, 5],
        &[0, 4, 5, 1],
        &[2, 3, 7, 6],
        &[0, 2, 6, 4],
        &[1, 5, 7, 3],
    ])
}

#[test]
fn spec_3_8a_cube() {
    let ci = cube();
    let c = encode_connectivity(8, &ci, false).unwrap();
    assert_eq!(labels_text(&c.labels()), "F4 F4 F4 R F4 R F4 R R F4 R R E");
    assert_eq!(c.stream, vec![2, 1, 1, 4, 1, 1, 4, 1, 4, 1, 4, 4, 4]);
    assert_eq!(c.vertex_source(), vec![2, 0, 4, 6, 7, 3, 1, 5]);
    let d = decode_connectivity(&c.stream).unwrap();
    assert_eq!(
        faces_text(&d.faces()),
        "0 3 2 1 -1 0 5 4 3 -1 1 6 5 0 -1 2 7 6 1 -1 4 7 2 3 -1 6 7 4 5"
    );
    assert_eq!(d.vertex_count, 8);
    assert_eq!(d.components, 1);
    assert_same_polygons(&ci, &d.faces(), c.vertex_source());
}

#[test]
fn spec_3_8b_open_box() {
    let ci = flat(&[
        &[0, 1, 3, 2],
        &[4, 6, 7, 5],
        &[0, 4, 5, 1],
        &[2, 3, 7, 6],
        &[0, 2, 6, 4],
    ]);
    let c = encode_connectivity(8, &ci, false).unwrap();
    assert_eq!(labels_text(&c.labels()), "F4 F4 F4 R F4 R F4 R R H4 R R E");
    assert_eq!(c.stream, vec![2, 1, 1, -4, 1, 1, 4, 1, 4, 1, 4, 4, 4]);
    assert_eq!(c.vertex_source(), vec![5, 1, 3, 7, 6, 4, 0, 2]);
    let d = decode_connectivity(&c.stream).unwrap();
    assert_eq!(
        faces_text(&d.faces()),
        "0 5 4 3 -1 1 6 5 0 -1 2 7 6 1 -1 4 7 2 3 -1 6 7 4 5"
    );
    assert_eq!(d.hole(0), &[0, 3, 2, 1]);
    assert_same_polygons(&ci, &d.faces(), c.vertex_source());
}

#[test]
fn spec_3_8c_two_quads_split() {
    let ci = flat(&[&[0, 1, 4, 3], &[1, 2, 5, 4]]);
    let c = encode_connectivity(6, &ci, false).unwrap();
    assert_eq!(labels_text(&c.labels()), "F4 H6 R F4 R S E E");
    assert_eq!(c.stream, vec![2, 2, 0, 1, 4, 1, -6, 4]);
    assert_eq!(c.vertex_source(), vec![0, 3, 5, 4, 1, 2]);
    let d = decode_connectivity(&c.stream).unwrap();
    assert_eq!(faces_text(&d.faces()), "0 4 3 1 -1 4 5 2 3");
    assert_eq!(d.components, 1);
    assert_same_polygons(&ci, &d.faces(), c.vertex_source());
}

pub fn torus3() -> Vec<i32> {
    let v = |i: i32, j: i32| 3 * (i.rem_euclid(3)) + j.rem_euclid(3);
    let mut ci = Vec::new();
    for i in 0..3 {
        for j in 0..3 {
            ci.extend_from_slice(&[v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1), -1]);
        }
    }
    ci
}

#[test]
fn spec_3_8d_torus_merge() {
    let ci = torus3();
    let c = encode_connectivity(9, &ci, false).unwrap();
    assert_eq!(
        labels_text(&c.labels()),
        "F4 F4 F4 F4 R F4 F4 R F4 F4 R F4 R S R R M(0,1,3) R E"
    );
    assert_eq!(
        c.stream,
        vec![2, 1, -2, 0, 1, 3, 1, 1, 0, 1, 4, 1, 4, 4, 1, 4, 4, 1, 4, 4, 4, 4]
    );
    let d = decode_connectivity(&c.stream).unwrap();
    assert_same_polygons(&ci, &d.faces(), c.vertex_source());
}

#[test]
fn spec_3_8e_two_components() {
    let mut ci = cube();
    ci.extend(flat(&[
        &[8, 9, 10],
        &[8, 11, 9],
        &[8, 10, 11],
        &[9, 11, 10],
    ]));
    let c = encode_connectivity(12, &ci, false).unwrap();
    assert_eq!(
        labels_text(&c.labels()),
        "F3 F3 F3 R F3 R E F4 F4 F4 R F4 R F4 R R F4 R R E"
    );
    assert_eq!(
        c.stream,
        vec![2, 1, 1, 4, 1, 1, 4, 1, 4, 1, 4, 4, 4, 2, 1, 3, 1, 3, 3, 3]
    );
    let d = decode_connectivity(&c.stream).unwrap();
    assert_eq!(d.components, 2);
    assert!(c.vertex_source()[..8].iter().all(|&v| v < 8));
    assert!(c.vertex_source()[8..].iter().all(|&v| v >= 8));
    assert_same_polygons(&ci, &d.faces(), c.vertex_source());
}

#[test]
fn identities_3_4() {
    for (ci, n) in [(cube(), 8), (torus3(), 9)] {
        let c = encode_connectivity(n, &ci, false).unwrap();
        let l = &c.labels();
        let count = |p: fn(&Label) -> bool| l.iter().filter(|x| p(x)).count();
        // Every edge has two half-edges, each a corner of a face or a hole.
        let e = (c.conn.face_verts.len() + c.conn.hole_verts.len()) / 2;
        assert_eq!(l.len(), e + c.components() as usize);
        let v = count(|x| matches!(x, Label::R | Label::L)) + 2 * count(|x| *x == Label::E);
        assert_eq!(v, n);
    }
}

// ---- decoder validation (§3.7) ----

fn err(stream: &[i32]) -> String {
    decode_connectivity(stream).unwrap_err().to_string()
}

#[test]
fn rejects_empty_stream() {
    assert!(err(&[]).contains("empty"));
}

#[test]
fn rejects_first_label_not_e() {
    assert!(err(&[1, 2]).starts_with("coordIndex[0]"));
    assert!(err(&[4]).contains("must start with E"));
}

#[test]
fn rejects_face_larger_than_loop() {
    // E makes a 2-slot loop; F3 needs 3 slots.
    let e = err(&[2, 3]);
    assert!(
        e.starts_with("coordIndex[1]") && e.contains("only 2 slots"),
        "{e}"
    );
    assert!(err(&[2, -2147483648]).contains("only 2 slots"));
    assert!(err(&[2, i32::MAX]).contains("only 2 slots"));
}

#[test]
fn rejects_s_with_empty_stack() {
    assert!(err(&[2, 0]).contains("empty stack"));
}

#[test]
fn rejects_bad_m_parameters() {
    assert!(err(&[2, 1, -2, 1, 0, 2]).contains("depth 1 exceeds"));
    assert!(err(&[2, 1, -2, 0, 0, 1]).contains("length 1"));
    assert!(err(&[2, 1, -2, 0, 0, 5]).contains("length 5"));
    assert!(err(&[2, 1, -2, 0, 2, 2]).contains("offset 2"));
    assert!(err(&[2, 1, -2, 0, -1, 2]).contains("negative"));
    assert!(err(&[2, 1, -2, 0, 1]).contains("ends inside"));
}

#[test]
fn rejects_unfinished_loops() {
    // Cube stream without its last faces.
    let e = err(&[2, 1, 1, 4, 1, 1, 4, 1, 4, 1, 4]);
    assert!(e.contains("ends with a loop of"), "{e}");
    // A component with no face at all.
    assert!(err(&[2]).contains("used by no face"));
}

#[test]
fn truncations_and_corruptions_never_panic() {
    let mut streams = vec![cube_stream(), torus_stream()];
    let mut ci = cube();
    ci.extend(flat(&[
        &[8, 9, 10],
        &[8, 11, 9],
        &[8, 10, 11],
        &[9, 11, 10],
    ]));
    streams.push(encode_connectivity(12, &ci, false).unwrap().stream);
    for s in &streams {
        assert!(decode_connectivity(s).is_ok());
        for cut in 0..s.len() {
            let _ = decode_connectivity(&s[..cut]);
        }
        for i in 0..s.len() {
            for v in [-7, -3, -2, -1, 0, 1, 2, 3, 4, 5, 100, i32::MIN, i32::MAX] {
                let mut t = s.clone();
                t[i] = v;
                let _ = decode_connectivity(&t);
            }
        }
    }
    // Every truncation of the cube stream is rejected (none is a valid mesh).
    let s = cube_stream();
    for cut in 0..s.len() {
        assert!(decode_connectivity(&s[..cut]).is_err(), "cut {cut}");
    }
}

fn cube_stream() -> Vec<i32> {
    vec![2, 1, 1, 4, 1, 1, 4, 1, 4, 1, 4, 4, 4]
}
fn torus_stream() -> Vec<i32> {
    vec![
        2, 1, -2, 0, 1, 3, 1, 1, 0, 1, 4, 1, 4, 4, 1, 4, 4, 1, 4, 4, 4, 4,
    ]
}
