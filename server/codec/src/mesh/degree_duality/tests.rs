use super::*;
use proptest::prelude::*;
use std::collections::BTreeSet;

fn faces_of(ci: &[i32]) -> Vec<Vec<u32>> {
    ci.split(|&i| i == -1)
        .filter(|f| !f.is_empty())
        .map(|f| f.iter().map(|&i| i as u32).collect())
        .collect()
}

/// Each face rotated to start at its smallest vertex (its cyclic order and orientation kept).
fn canonical(faces: &[Vec<u32>]) -> BTreeSet<Vec<u32>> {
    faces
        .iter()
        .map(|f| {
            let k = (0..f.len()).min_by_key(|&i| f[i]).unwrap();
            (0..f.len()).map(|j| f[(k + j) % f.len()]).collect()
        })
        .collect()
}

fn ci_of(faces: &[Vec<u32>]) -> Vec<i32> {
    let mut out = Vec::new();
    for f in faces {
        out.extend(f.iter().map(|&v| v as i32));
        out.push(-1);
    }
    out
}

/// Encodes, decodes and checks that the decoded faces are the input's under the permutation.
fn round_trip(ci: &[i32]) -> Encoded {
    let e = encode(ci).unwrap_or_else(|e| panic!("refused: {e}"));
    let decoded = decode(&e.bytes).expect("decodes");
    let mut perm = e.new_to_old.clone();
    perm.sort_unstable();
    perm.dedup();
    assert_eq!(perm.len(), e.new_to_old.len(), "a permutation");
    let mapped: Vec<Vec<u32>> = faces_of(&decoded)
        .iter()
        .map(|f| f.iter().map(|&v| e.new_to_old[v as usize]).collect())
        .collect();
    assert_eq!(mapped.len(), faces_of(ci).len());
    assert_eq!(canonical(&mapped), canonical(&faces_of(ci)));
    e
}

fn tetrahedron() -> Vec<Vec<u32>> {
    vec![vec![0, 2, 1], vec![0, 1, 3], vec![0, 3, 2], vec![1, 2, 3]]
}

fn cube() -> Vec<Vec<u32>> {
    vec![
        vec![0, 2, 3, 1],
        vec![4, 5, 7, 6],
        vec![0, 1, 5, 4],
        vec![2, 6, 7, 3],
        vec![0, 4, 6, 2],
        vec![1, 3, 7, 5],
    ]
}

/// A grid of w × h quads; `wrap` glues it into a torus.
fn grid(w: u32, h: u32, wrap: bool) -> Vec<Vec<u32>> {
    let (vw, vh) = if wrap { (w, h) } else { (w + 1, h + 1) };
    let id = |i: u32, j: u32| (i % vw) + vw * (j % vh);
    let mut out = Vec::new();
    for j in 0..h {
        for i in 0..w {
            out.push(vec![id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    out
}

/// Renumbers the used vertices 0.. in order of first use.
fn compact(faces: &[Vec<u32>]) -> Vec<Vec<u32>> {
    let mut map = HashMap::new();
    faces
        .iter()
        .map(|f| {
            f.iter()
                .map(|&v| {
                    let n = map.len() as u32;
                    *map.entry(v).or_insert(n)
                })
                .collect()
        })
        .collect()
}

#[test]
fn a_tetrahedron_round_trips() {
    round_trip(&ci_of(&tetrahedron()));
}

#[test]
fn a_cube_of_quads_round_trips() {
    let e = round_trip(&ci_of(&cube()));
    assert!(e.bytes.len() < 12, "{} bytes", e.bytes.len());
}

#[test]
fn a_grid_with_a_hole_round_trips() {
    let mut g = grid(3, 3, false);
    g.remove(4);
    round_trip(&ci_of(&g));
    // An open grid (one boundary) and a strip.
    round_trip(&ci_of(&grid(5, 4, false)));
    round_trip(&ci_of(&grid(7, 1, false)));
    round_trip(&ci_of(&[vec![0, 1, 2]]));
}

#[test]
fn two_components_round_trip() {
    let mut faces = tetrahedron();
    faces.extend(cube().iter().map(|f| f.iter().map(|v| v + 4).collect()));
    let mut g = grid(4, 4, false);
    g.remove(5);
    faces.extend(g.iter().map(|f| f.iter().map(|v| v + 12).collect()));
    round_trip(&ci_of(&faces));
}

#[test]
fn a_torus_round_trips_through_a_merge() {
    let e = round_trip(&ci_of(&grid(6, 5, true)));
    assert!(e.merges >= 1, "splits {} merges {}", e.splits, e.merges);
    let e = round_trip(&ci_of(&grid(20, 17, true)));
    assert!(e.merges >= 1);
    // A torus with holes.
    let mut g = grid(8, 8, true);
    g.remove(20);
    g.remove(45);
    round_trip(&ci_of(&g));
}

#[test]
fn mixed_triangles_quads_and_pentagons_round_trip() {
    // A pentagonal prism, one side quad split into two triangles.
    let mut faces = vec![vec![0, 4, 3, 2, 1], vec![5, 6, 7, 8, 9]];
    for i in 0..5u32 {
        let (a, b) = (i, (i + 1) % 5);
        if i == 2 {
            faces.push(vec![a, b, b + 5]);
            faces.push(vec![a, b + 5, a + 5]);
        } else {
            faces.push(vec![a, b, b + 5, a + 5]);
        }
    }
    round_trip(&ci_of(&faces));
}

#[test]
fn meshes_it_cannot_code_are_refused_with_a_reason() {
    let bad: [(&[i32], &str); 5] = [
        (&[0, 1, 2, -1, 0, 1, 3, -1], "non-manifold edge"),
        (&[0, 1, 1, 2, -1], "repeated vertex"),
        (&[0, 1, -1], "fewer than 3"),
        (&[0, 1, 3, -1], "isolated vertex"),
        // Two triangles sharing only a vertex.
        (&[0, 1, 2, -1, 0, 3, 4, -1], "two boundary fans"),
    ];
    for (ci, why) in bad {
        let e = encode(ci).expect_err("refused");
        assert!(e.0.contains(why), "{e} for {ci:?}");
    }
    assert!(encode(&[]).is_err());
}

fn random_mesh(w: u32, h: u32, splits: &[u8], removed: &[bool], wrap: bool) -> Vec<Vec<u32>> {
    let mut out = Vec::new();
    for (k, q) in grid(w, h, wrap).into_iter().enumerate() {
        if removed[k % removed.len()] && k > 0 {
            continue;
        }
        match splits[k % splits.len()] % 3 {
            0 => out.push(q),
            1 => {
                out.push(vec![q[0], q[1], q[2]]);
                out.push(vec![q[0], q[2], q[3]]);
            }
            _ => {
                out.push(vec![q[0], q[1], q[3]]);
                out.push(vec![q[1], q[2], q[3]]);
            }
        }
    }
    compact(&out)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Quads split at random into triangles, some faces removed (holes), on a plane or a
    /// torus: a round trip, or a refusal for a vertex where two holes meet.
    #[test]
    fn generated_meshes_round_trip(
        w in 3u32..12, h in 3u32..12,
        splits in prop::collection::vec(any::<u8>(), 1..40),
        removed in prop::collection::vec(prop::bool::weighted(0.15), 1..40),
        wrap in any::<bool>(),
    ) {
        let faces = random_mesh(w, h, &splits, &removed, wrap);
        let ci = ci_of(&faces);
        match encode(&ci) {
            Ok(_) => { round_trip(&ci); }
            Err(e) => prop_assert!(
                e.0.contains("boundary fans") || e.0.contains("non-manifold vertex")
                    || e.0.contains("visits a vertex twice"),
                "{}", e
            ),
        }
        // Without removed faces the mesh is always codable.
        let ci = ci_of(&random_mesh(w, h, &splits, &[false], wrap));
        round_trip(&ci);
    }
}

// The robustness properties take PROPTEST_CASES (256 by default) for longer runs.
proptest! {

    /// Random bytes decode to faces or an error, never a panic or a hang.
    #[test]
    fn random_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..300)) {
        let _ = decode(&bytes);
    }

    /// A truncated or corrupted stream is an error or other faces, never a panic; a truncated
    /// one is always an error.
    #[test]
    fn damaged_streams_never_panic(
        w in 3u32..8, h in 3u32..8,
        splits in prop::collection::vec(any::<u8>(), 1..20),
        wrap in any::<bool>(),
        cut in 1usize..16,
        flips in prop::collection::vec(any::<(usize, u8)>(), 1..4),
    ) {
        let e = encode(&ci_of(&random_mesh(w, h, &splits, &[false], wrap))).unwrap();
        let mut t = e.bytes.clone();
        t.truncate(t.len().saturating_sub(cut));
        prop_assert!(decode(&t).is_err());
        let mut c = e.bytes.clone();
        for (at, x) in flips {
            let n = c.len();
            c[at % n] ^= x | 1;
        }
        let _ = decode(&c);
    }
}
