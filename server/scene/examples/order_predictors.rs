//! The cost of keeping a mesh's vertex order (docs/coded-format.md §7.1, §11.12): for every
//! IndexedFaceSet of the given files, the decoder's vertices mapped back to their input
//! positions, and deflate -9 of that map written as gaps from four predictors.
//!
//! `cargo run --release -p wrl-scene --example order_predictors -- ../shared/corpus/*/*.wrl`

use std::io::Write;
use wrl_codec::mesh::encode_connectivity;
use wrl_scene::extract::{extract_ifs, find_nodes};
use wrl_scene::usage::Usage;
fn deflate(bytes: &[u8]) -> usize {
    let mut enc = flate2::write::DeflateEncoder::new(Vec::new(), flate2::Compression::new(9));
    enc.write_all(bytes).unwrap();
    enc.finish().unwrap().len()
}
fn main() {
    let files: Vec<String> = std::env::args().skip(1).collect();
    let mut td = 0;
    let (mut ta, mut tb, mut tc, mut tcoord, mut tn) = (0, 0, 0, 0, 0);
    for p in files {
        let text = std::fs::read(&p).unwrap();
        let tree = wrl_syntax::parse(text.clone());
        let usage = Usage::of_tree(&tree);
        for f in find_nodes(&tree, "IndexedFaceSet") {
            let Ok(a) = extract_ifs(&f, &usage) else {
                continue;
            };
            let Ok(cc) = encode_connectivity(a.points.len(), &a.coord_index, true) else {
                continue;
            };
            let dups: std::collections::HashSet<u32> = cc.dup_pairs().iter().map(|p| p.0).collect();
            let perm: Vec<i64> = cc
                .vertex_source()
                .iter()
                .enumerate()
                .filter(|(i, _)| !dups.contains(&(*i as u32)))
                .map(|(_, &v)| v as i64)
                .collect();
            // A: delta from previous + 1
            let mut prev = -1i64;
            let a_vals: Vec<i64> = perm
                .iter()
                .map(|&p| {
                    let w = p - prev - 1;
                    prev = p;
                    w
                })
                .collect();
            // B: from smallest unused
            let mut used = vec![false; perm.len()];
            let mut s = 0usize;
            let b_vals: Vec<i64> = perm
                .iter()
                .map(|&p| {
                    while s < used.len() && used[s] {
                        s += 1;
                    }
                    let w = p - s as i64;
                    used[p as usize] = true;
                    w
                })
                .collect();
            // C: from max-so-far + 1
            let mut mx = -1i64;
            let c_vals: Vec<i64> = perm
                .iter()
                .map(|&p| {
                    let w = p - mx - 1;
                    mx = mx.max(p);
                    w
                })
                .collect();
            // D: neighbour with the largest id below i, + 1
            let src = cc.vertex_source();
            let nv = src.len();
            let mut best = vec![u32::MAX; nv];
            for j in 0..cc.conn.num_faces() {
                let f = cc.conn.face(j);
                for &a in f {
                    for &b in f {
                        if b < a && (best[a as usize] == u32::MAX || b > best[a as usize]) {
                            best[a as usize] = b;
                        }
                    }
                }
            }
            let mut prevd = -1i64;
            let d_vals: Vec<i64> = (0..nv)
                .filter(|i| !dups.contains(&(*i as u32)))
                .map(|i| {
                    let p = src[i] as i64;
                    let pr = if best[i] != u32::MAX {
                        src[best[i] as usize] as i64 + 1
                    } else {
                        prevd + 1
                    };
                    prevd = p;
                    p - pr
                })
                .collect();
            let dd = {
                let t: String = d_vals
                    .iter()
                    .map(|x| x.to_string())
                    .collect::<Vec<_>>()
                    .join(" ");
                deflate(t.as_bytes())
            };
            td += dd;
            let txt = |v: &[i64]| {
                v.iter()
                    .map(|x| x.to_string())
                    .collect::<Vec<_>>()
                    .join(" ")
            };
            let (da, db, dc) = (
                deflate(txt(&a_vals).as_bytes()),
                deflate(txt(&b_vals).as_bytes()),
                deflate(txt(&c_vals).as_bytes()),
            );
            let coordtxt =
                deflate(txt(&cc.stream.iter().map(|&x| x as i64).collect::<Vec<_>>()).as_bytes());
            if perm.len() > 2000 {
                println!("{p} n={} previous {da} smallest-unused {db} largest {dc} neighbour {dd} labels {coordtxt}", perm.len());
            }
            ta += da;
            tb += db;
            tc += dc;
            tcoord += coordtxt;
            tn += perm.len();
        }
    }
    println!("all: {tn} vertices; deflate bytes of the gaps from: the previous {ta}, the smallest unused {tb}, the largest so far {tc}, the latest neighbour {td}; the label streams {tcoord}");
}
