//! Every IndexedFaceSet of the corpus (animated, meshes, cad, features) is either read for
//! coding or refused with one of the reasons of coding-spec §8.6.

use std::collections::BTreeMap;

use wrl_scene::extract::{extract_ifs, find_nodes};
use wrl_scene::usage::Usage;

/// Reasons the extraction gives, by their start (the rest names the field or node).
const REASONS: [&str; 6] = [
    "its coord node",
    "its texCoord node",
    "its color node",
    "its normal node",
    "a field is bound with IS inside a PROTO body",
    "a ROUTE sends to its",
];

#[test]
fn every_corpus_ifs_is_read_or_refused_for_a_known_reason() {
    let mut read = 0;
    let mut refused: BTreeMap<String, usize> = BTreeMap::new();
    for (name, content) in wrl_corpus::corpus_files() {
        let category = name.split('/').next().unwrap();
        if !matches!(category, "animated" | "meshes" | "cad" | "features") {
            continue;
        }
        let Ok(bytes) = content else { continue };
        let tree = wrl_syntax::parse(bytes);
        let usage = Usage::of_tree(&tree);
        for found in find_nodes(&tree, "IndexedFaceSet") {
            match extract_ifs(&found, &usage) {
                Ok(ifs) => {
                    read += 1;
                    assert!(
                        ifs.coord_index.iter().all(|&i| i >= -1),
                        "{name}: negative index other than -1"
                    );
                }
                Err(r) => {
                    let known = REASONS.iter().any(|k| r.to_string().starts_with(k))
                        || r.to_string() == "it has no Coordinate node";
                    assert!(known, "{name}: unexpected refusal '{r}'");
                    *refused.entry(r.to_string()).or_insert(0) += 1;
                }
            }
        }
    }
    let total_refused: usize = refused.values().sum();
    eprintln!("IndexedFaceSets read: {read}, refused: {total_refused}: {refused:#?}");
    if read + total_refused > 0 {
        assert!(
            read * 100 >= (read + total_refused) * 95,
            "at least 95% can be read for coding"
        );
    }
}

#[test]
fn every_corpus_interpolator_is_read_or_refused_for_a_known_reason() {
    use wrl_scene::extract::extract_interpolator;
    let mut read = [0usize; 2];
    let mut refused: BTreeMap<String, usize> = BTreeMap::new();
    for (name, content) in wrl_corpus::corpus_files() {
        if !(name.starts_with("animated/") || name.starts_with("features/")) {
            continue;
        }
        let Ok(bytes) = content else { continue };
        let tree = wrl_syntax::parse(bytes);
        let usage = Usage::of_tree(&tree);
        for (i, (ty, per)) in [("PositionInterpolator", 3), ("OrientationInterpolator", 4)]
            .into_iter()
            .enumerate()
        {
            for found in find_nodes(&tree, ty) {
                match extract_interpolator(&found, &usage, per) {
                    Ok(_) => read[i] += 1,
                    Err(r) => {
                        let known = r.to_string().contains("bound with IS")
                            || r.to_string()
                                .starts_with("it has a field the coded node cannot hold")
                            || r.to_string().starts_with("a ROUTE sends to its")
                            || r.to_string().contains("numbers of keyValue");
                        assert!(known, "{name}: unexpected refusal '{r}'");
                        *refused.entry(r.to_string()).or_insert(0) += 1;
                    }
                }
            }
        }
    }
    eprintln!("Position/Orientation interpolators read: {read:?}; refused: {refused:#?}");
    assert!(
        read[0] + read[1] > 600,
        "the corpus has hundreds of interpolators"
    );
}
