//! A mesh whose Coordinate is another node's (docs/coded-format.md §7.3): only its faces are
//! coded, and `order` maps the decoded vertices back to the indices of the shared points.

use wrl_codec::mesh::{decode_mesh, encode_mesh, Attribute, MeshInput, MeshOptions};

/// Each face rotated to start at its smallest vertex, the faces sorted: the same polygons with
/// the same orientation compare equal whatever their order and first corner.
fn polygons(coord_index: &[i32]) -> Vec<Vec<i32>> {
    let mut faces: Vec<Vec<i32>> = coord_index
        .split(|&v| v < 0)
        .filter(|f| !f.is_empty())
        .map(|f| {
            let at = (0..f.len()).min_by_key(|&i| f[i]).unwrap();
            f[at..].iter().chain(&f[..at]).copied().collect()
        })
        .collect();
    faces.sort();
    faces
}

/// Twelve points, of which the user mesh (a cube) uses eight, scattered and out of order.
fn user_of_shared_points() -> MeshInput {
    let mut points = vec![[9.0f32, 9.0, 9.0]; 12];
    let cube = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [1.0, 1.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
        [1.0, 0.0, 1.0],
        [1.0, 1.0, 1.0],
        [0.0, 1.0, 1.0],
    ];
    let place: [i32; 8] = [11, 3, 7, 0, 5, 10, 2, 8];
    for (p, &at) in cube.iter().zip(&place) {
        points[at as usize] = *p;
    }
    let faces = [
        [0, 3, 2, 1],
        [4, 5, 6, 7],
        [0, 1, 5, 4],
        [1, 2, 6, 5],
        [2, 3, 7, 6],
        [3, 0, 4, 7],
    ];
    let coord_index = faces
        .iter()
        .flat_map(|f| f.iter().map(|&v| place[v]).chain([-1]))
        .collect();
    MeshInput {
        points,
        coord_index,
        ..MeshInput::default()
    }
}

fn shared() -> MeshOptions {
    MeshOptions {
        shared_coord: true,
        ..MeshOptions::default()
    }
}

#[test]
fn only_the_faces_are_coded_and_decode_to_the_shared_indices() {
    let input = user_of_shared_points();
    let coded = encode_mesh(&input, &shared()).unwrap();
    assert!(coded.coord.is_empty(), "no positions: {:?}", coded.coord);
    assert_eq!((coded.iso, coded.version), (0, 2));
    assert_eq!(coded.order.len(), 8, "one entry per vertex the faces use");
    assert_eq!(coded.shared_coord, Some(12));
    let decoded = decode_mesh(&coded).unwrap();
    assert!(decoded.points.is_empty());
    assert_eq!(polygons(&decoded.coord_index), polygons(&input.coord_index));
}

#[test]
fn indexed_attributes_are_coded_as_for_any_mesh() {
    let mut input = user_of_shared_points();
    let corners = input.coord_index.iter().filter(|&&v| v >= 0).count();
    input.tex_coords = Some((0..corners).map(|i| [i as f32 / 32.0, 0.5]).collect());
    input.tex_coord_index = {
        let mut next = 0;
        input
            .coord_index
            .iter()
            .map(|&v| {
                if v < 0 {
                    -1
                } else {
                    next += 1;
                    next - 1
                }
            })
            .collect()
    };
    input.color = Some(Attribute {
        values: (0..6).map(|i| [i as f32 / 8.0, 0.0, 1.0]).collect(),
        index: Vec::new(),
        per_vertex: false,
    });
    let coded = encode_mesh(&input, &shared()).unwrap();
    let decoded = decode_mesh(&coded).unwrap();
    // Every corner keeps its vertex and texture coordinate (10 bits: within half a step).
    let corner = |ci: &[i32], ti: &[i32], tc: &[[f32; 2]]| {
        let mut c: Vec<(i32, i32)> = ci
            .iter()
            .zip(ti)
            .filter(|(&v, _)| v >= 0)
            .map(|(&v, &t)| (v, (tc[t as usize][0] * 32.0).round() as i32))
            .collect();
        c.sort();
        c
    };
    assert_eq!(
        corner(
            &decoded.coord_index,
            &decoded.tex_coord_index,
            decoded.tex_coords.as_ref().unwrap()
        ),
        corner(
            &input.coord_index,
            &input.tex_coord_index,
            input.tex_coords.as_ref().unwrap()
        )
    );
    assert_eq!(decoded.color.unwrap().values.len(), 6);
}

#[test]
fn a_map_outside_the_shared_points_or_twice_to_one_is_an_error() {
    let coded = encode_mesh(&user_of_shared_points(), &shared()).unwrap();
    let message = |c: &wrl_codec::mesh::CodedMesh| {
        let e = decode_mesh(c).unwrap_err();
        format!("{} {:?} {e}", e.field, e.index)
    };
    let mut fewer = coded.clone();
    fewer.shared_coord = Some(11);
    let m = message(&fewer);
    assert!(
        m.starts_with("order Some(") && m.contains("outside the shared Coordinate's 0 … 10"),
        "{m}"
    );
    let mut twice = coded.clone();
    twice.order[1] = -1; // p_1 = p_0 + 1 + w_1 = p_0
    let m = message(&twice);
    assert!(
        m.starts_with("order Some(1)") && m.contains("a second time"),
        "{m}"
    );
    let mut unmapped = coded.clone();
    unmapped.order.clear();
    assert!(message(&unmapped).contains("needs the vertex map"));
}

#[test]
fn per_vertex_values_without_an_index_are_not_coded_with_a_shared_coordinate() {
    let mut coded = encode_mesh(&user_of_shared_points(), &shared()).unwrap();
    coded.color = Some(Attribute {
        values: vec![[1.0, 0.0, 0.0]; 8],
        index: Vec::new(),
        per_vertex: true,
    });
    let e = decode_mesh(&coded).unwrap_err();
    assert_eq!(e.field, "color");
    assert!(e.to_string().contains("must be plain"), "{e}");
}

/// The example of docs/coded-format.md §7.3: a square on points 7, 2, 9, 4 of twelve.
#[test]
fn spec_7_3_square_on_shared_points() {
    let input = MeshInput {
        points: vec![[0.0; 3]; 12],
        coord_index: vec![7, 2, 9, 4, -1],
        ..MeshInput::default()
    };
    let coded = encode_mesh(&input, &shared()).unwrap();
    assert_eq!(coded.coord_index, vec![2, 1, 1, -4, 4]);
    assert_eq!(coded.order, vec![9, -6, 2, -6]);
    let decoded = decode_mesh(&coded).unwrap();
    assert_eq!(polygons(&decoded.coord_index), vec![vec![2, 9, 4, 7]]);
}
