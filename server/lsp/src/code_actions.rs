//! Code actions: encode the plain IndexedFaceSets and interpolators under the cursor or the
//! selection (one action per node type), decode the coded nodes there, encode or decode the
//! whole document. Each action is the scene layer's edits (`wrl_scene::encode` and
//! `wrl_scene::decode`), confined to the nodes' spans and the PROTO declarations block; a
//! node that cannot be coded gives a disabled action with the reason.
//!
//! For big documents and big nodes, the actions can come without their edits
//! ([`Action::deferred`]): a client asks for code actions on every cursor move, and coding a
//! 50 MB scene takes more than a second, so the edits are made by [`resolve`] when the client
//! resolves the action that was picked (`codeAction/resolve`).

use wrl_scene::coded::protos;
use wrl_scene::decode::{decode_selection, decode_selection_watched, Decoded};
use wrl_scene::edit::TextEdit;
use wrl_scene::encode::{
    encode_selection_indexed, encode_selection_watched, EncodeOptions, Encoded, NodeOutcome,
};
use wrl_scene::extract::{find_nodes_in, has_node_of};
use wrl_scene::syntax_view::NodeView;
use wrl_scene::watch::{Stopped, Watch};

use crate::document::Document;

/// What an action does (the server picks a protocol kind from it).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ActionKind {
    /// Encode the selected nodes of one type.
    Encode(&'static str),
    Decode,
    EncodeAll,
    DecodeAll,
    /// Fixes a diagnostic: a suggested name, or missing coded-node declarations.
    QuickFix,
}

/// One code action: a title and the edits of the document's text, or the reason it is
/// disabled (then there are no edits).
#[derive(Clone, Debug, PartialEq)]
pub struct Action {
    pub title: String,
    pub kind: ActionKind,
    pub edits: Vec<TextEdit>,
    pub disabled: Option<String>,
    /// The edits are not made yet: [`resolve`] makes them (for the same document version and
    /// range), or says why there are none.
    pub deferred: bool,
}

/// Text over this size (the document, for the whole-document actions; the nodes under the
/// cursor, for the others) is coded or decoded only when the action is resolved, for clients
/// that resolve actions. Below it, making the edits costs under about 50 ms.
pub const DEFER_ABOVE: usize = 1 << 20;

/// A document over this size gets its whole-document actions ("Encode all", "Decode all")
/// without their edits, for clients that resolve actions: coding a whole document costs about
/// 200 ms a megabyte (`--format auto` compares three codings after gzip), and a client asks
/// again after every keystroke, each time of a new version.
pub const DEFER_ALL_ABOVE: usize = 64 << 10;

/// The plain types encoding handles, in the order their actions are listed.
pub const CODABLE_TYPES: [&str; 4] = [
    "IndexedFaceSet",
    "PositionInterpolator",
    "OrientationInterpolator",
    "PointSet",
];

/// The actions for the byte range `range` (empty: the cursor), coding with `options`; with
/// `defer`, the costly ones come [`Action::deferred`] (see [`DEFER_ABOVE`]).
pub fn code_actions(
    doc: &Document,
    range: (u32, u32),
    options: &EncodeOptions,
    defer: bool,
) -> Vec<Action> {
    let tree = doc.tree();
    let mut out = quick_fixes(doc, range, &options.decoders);
    let overlapping = |types: &[&'static str], weight: fn(&NodeView<'_>) -> usize| {
        types
            .iter()
            .flat_map(|&ty| {
                find_nodes_in(tree, ty, Some(range))
                    .into_iter()
                    .map(move |f| (ty, weight(&f.node)))
            })
            .collect::<Vec<(&'static str, usize)>>()
    };
    let plain_here = overlapping(&CODABLE_TYPES, |node| node.0.text().len());
    if defer && plain_here.iter().map(|(_, len)| len).sum::<usize>() > DEFER_ABOVE {
        for ty in CODABLE_TYPES {
            let n = plain_here.iter().filter(|(t, _)| *t == ty).count();
            if n > 0 {
                out.push(deferred(encode_title(ty, n), ActionKind::Encode(ty)));
            }
        }
    } else {
        out.extend(encode_here(doc, range, options));
    }
    let coded_here = overlapping(&protos::CODED_TYPES, decode_weight);
    if defer && coded_here.iter().map(|(_, len)| len).sum::<usize>() > DEFER_ABOVE {
        out.push(deferred(decode_title(coded_here.len()), ActionKind::Decode));
    } else if let Some(d) = decode_here(doc, range) {
        out.push(d);
    }
    let big = defer && doc.text().len() > DEFER_ALL_ABOVE;
    if big && !doc.encoded_all_ready(options) {
        if has_node_of(tree, &CODABLE_TYPES, None) {
            out.push(deferred("Encode all".to_string(), ActionKind::EncodeAll));
        }
    } else if let Some(all) = encode_all(doc, options) {
        out.push(all);
    }
    if big && !doc.decoded_ready() {
        if has_node_of(tree, &protos::CODED_TYPES, None) {
            out.push(deferred("Decode all".to_string(), ActionKind::DecodeAll));
        }
    } else if let Some(all) = decode_all(doc) {
        out.push(all);
    }
    out
}

/// A version 3 node's `data` decodes to about this many bytes of text a character (WAIST 27,
/// Beethoven 17, the latency bench's generated sphere 45): decoding costs what it writes.
const DATA_EXPANSION: usize = 32;

/// What decoding `node` costs, as the bytes of plain text it is worth against [`DEFER_ABOVE`]:
/// its text, with its `data` string counted [`DATA_EXPANSION`] times (a 275 KB `data` holds
/// a million triangles, which took 166 ms to decode for one request).
fn decode_weight(node: &NodeView<'_>) -> usize {
    let data = node.field("data").map_or(0, |f| f.0.text().len());
    node.0.text().len() + data * (DATA_EXPANSION - 1)
}

fn deferred(title: String, kind: ActionKind) -> Action {
    Action {
        title,
        kind,
        edits: Vec::new(),
        disabled: None,
        deferred: true,
    }
}

fn encode_title(ty: &str, n: usize) -> String {
    if n == 1 {
        format!("Encode {ty}")
    } else {
        format!("Encode {n} {ty}s")
    }
}

fn decode_title(n: usize) -> String {
    if n == 1 {
        "Decode node".to_string()
    } else {
        format!("Decode {n} nodes")
    }
}

/// The edits of an action that came [`Action::deferred`], for the same document version and
/// range; `Err` says why there are none (the nodes cannot be coded, or are gone).
pub fn resolve(
    doc: &Document,
    kind: ActionKind,
    range: (u32, u32),
    options: &EncodeOptions,
) -> Result<Action, String> {
    let action = match kind {
        ActionKind::EncodeAll => encode_all(doc, options),
        ActionKind::DecodeAll => decode_all(doc),
        ActionKind::Encode(ty) => encode_here(doc, range, options)
            .into_iter()
            .find(|a| a.kind == ActionKind::Encode(ty)),
        ActionKind::Decode => decode_here(doc, range),
        ActionKind::QuickFix => None,
    };
    let action = action.ok_or_else(|| "there is no node for this action any more".to_string())?;
    match action.disabled {
        Some(reason) => Err(reason),
        None => Ok(action),
    }
}

/// One action per codable type among the nodes overlapping `range`, coded now.
fn encode_here(doc: &Document, range: (u32, u32), options: &EncodeOptions) -> Vec<Action> {
    let tree = doc.tree();
    let mut out = Vec::new();
    let here = encode_selection_indexed(tree, doc.index(), &doc.coding_options(options), range);
    for ty in CODABLE_TYPES {
        let nodes: Vec<&NodeOutcome> = here.nodes.iter().filter(|n| n.type_name == ty).collect();
        if nodes.is_empty() {
            continue;
        }
        let title = encode_title(ty, nodes.len());
        let coded: Vec<&NodeOutcome> = nodes.iter().copied().filter(|n| n.result.is_ok()).collect();
        if coded.is_empty() {
            out.push(Action {
                title,
                kind: ActionKind::Encode(ty),
                edits: Vec::new(),
                disabled: Some(refusals(&nodes)),
                deferred: false,
            });
            continue;
        }
        // The edits of this type's coded nodes, and the declarations of their coded types only.
        let mut edits: Vec<TextEdit> = here
            .edits
            .iter()
            .filter(|e| {
                coded
                    .iter()
                    .any(|n| n.start as usize <= e.start && e.end <= n.end as usize)
            })
            .cloned()
            .collect();
        let written: Vec<_> = coded
            .iter()
            .filter_map(|n| n.result.as_ref().ok())
            .collect();
        let types: Vec<&str> = written.iter().map(|c| c.coded_type).collect();
        let version_3: Vec<&str> = written
            .iter()
            .filter(|c| c.version_3)
            .map(|c| c.coded_type)
            .collect();
        edits.extend(protos::insert_missing(
            tree,
            &types,
            &version_3,
            &options.decoders,
        ));
        out.push(Action {
            title,
            kind: ActionKind::Encode(ty),
            edits,
            disabled: None,
            deferred: false,
        });
    }
    out
}

/// "Decode node" for the coded nodes overlapping `range`, decoded now.
fn decode_here(doc: &Document, range: (u32, u32)) -> Option<Action> {
    let decoded = decode_selection(doc.tree(), Some(range));
    (!decoded.nodes.is_empty()).then(|| {
        decode_action(
            decode_title(decoded.nodes.len()),
            ActionKind::Decode,
            decoded,
        )
    })
}

/// Quick fixes for the diagnostics that touch `range`: the suggested name of a misspelled node
/// type, field or event, and the PROTO declarations of coded nodes used without them.
pub fn quick_fixes(doc: &Document, range: (u32, u32), decoders: &protos::Decoders) -> Vec<Action> {
    let mut out = Vec::new();
    for d in doc.diagnostics().iter() {
        let touches = d.start <= range.1 && range.0 <= d.end;
        if let (true, Some(s)) = (touches, &d.suggestion) {
            out.push(Action {
                title: format!("Change to '{s}'"),
                kind: ActionKind::QuickFix,
                edits: vec![TextEdit {
                    start: d.start as usize,
                    end: d.end as usize,
                    insert: s.as_bytes().to_vec(),
                }],
                disabled: None,
                deferred: false,
            });
        }
    }
    let tree = doc.tree();
    // Only where a coded node is: then the file's other coded types count too.
    let here = protos::CODED_TYPES
        .iter()
        .any(|t| !find_nodes_in(tree, t, Some(range)).is_empty());
    if !here {
        // (A walk of the file for the coded types on every cursor move cost 20% of a code
        // action request on a file of 3,000 shapes.)
        return out;
    }
    let used: Vec<&str> = protos::CODED_TYPES
        .iter()
        .copied()
        .filter(|t| has_node_of(tree, &[t], None))
        .collect();
    if let Some(edit) =
        protos::insert_missing(tree, &used, &protos::version_3_types(tree), decoders)
    {
        out.push(Action {
            title: "Declare the coded node PROTOs".to_string(),
            kind: ActionKind::QuickFix,
            edits: vec![edit],
            disabled: None,
            deferred: false,
        });
    }
    out
}

/// "Encode all", when the document has a plain node to code.
pub fn encode_all(doc: &Document, options: &EncodeOptions) -> Option<Action> {
    encode_action(
        "Encode all".to_string(),
        ActionKind::EncodeAll,
        &doc.encoded_all(options),
    )
}

/// [`encode_all`] for the `wrlc.encodeAll` command: coded afresh under `watch`, which sees
/// each node and may stop the work (none of it is then kept), unless this version was coded
/// with these options already.
pub fn encode_all_watched(
    doc: &Document,
    options: &EncodeOptions,
    watch: &dyn Watch,
) -> Result<Option<Action>, Stopped> {
    if doc.encoded_all_ready(options) {
        return Ok(encode_all(doc, options));
    }
    let encoded =
        encode_selection_watched(doc.tree(), &doc.coding_options(options), None, Some(watch))?;
    Ok(encode_action(
        "Encode all".to_string(),
        ActionKind::EncodeAll,
        &encoded,
    ))
}

/// [`decode_all`] for the `wrlc.decodeAll` command, under `watch` as [`encode_all_watched`].
pub fn decode_all_watched(doc: &Document, watch: &dyn Watch) -> Result<Option<Action>, Stopped> {
    if doc.decoded_ready() {
        return Ok(decode_all(doc));
    }
    let decoded = decode_selection_watched(doc.tree(), None, Some(watch))?;
    Ok((!decoded.nodes.is_empty())
        .then(|| decode_action("Decode all".to_string(), ActionKind::DecodeAll, decoded)))
}

/// The `wrlc.encode` command: every codable node overlapping `range`, whatever its type (the
/// PROTO declarations included); `None` when there is none.
pub fn encode_range(doc: &Document, range: (u32, u32), options: &EncodeOptions) -> Option<Action> {
    encode_action(
        "Encode".to_string(),
        ActionKind::Encode("node"),
        &encode_selection_indexed(doc.tree(), doc.index(), &doc.coding_options(options), range),
    )
}

/// One action for every node of `encoded`: its edits, or disabled with the reasons when none
/// could be coded; `None` when there was no node to code.
fn encode_action(title: String, kind: ActionKind, encoded: &Encoded) -> Option<Action> {
    let Encoded { edits, nodes } = encoded;
    if nodes.is_empty() {
        return None;
    }
    let refs: Vec<&NodeOutcome> = nodes.iter().collect();
    let disabled = (!nodes.iter().any(|n| n.result.is_ok())).then(|| refusals(&refs));
    let edits = if disabled.is_some() {
        Vec::new()
    } else {
        edits.clone()
    };
    Some(Action {
        title,
        kind,
        edits,
        disabled,
        deferred: false,
    })
}

/// The `wrlc.decode` command: every coded node overlapping `range`.
pub fn decode_range(doc: &Document, range: (u32, u32)) -> Option<Action> {
    let decoded = decode_selection(doc.tree(), Some(range));
    (!decoded.nodes.is_empty())
        .then(|| decode_action("Decode".to_string(), ActionKind::Decode, decoded))
}

/// "Decode all", when the document has a coded node.
pub fn decode_all(doc: &Document) -> Option<Action> {
    let decoded = doc.decoded();
    if decoded.nodes.is_empty() {
        return None;
    }
    Some(decode_action(
        "Decode all".to_string(),
        ActionKind::DecodeAll,
        (*decoded).clone(),
    ))
}

fn decode_action(title: String, kind: ActionKind, decoded: Decoded) -> Action {
    let problems: Vec<String> = decoded
        .nodes
        .iter()
        .filter_map(|n| n.result.as_ref().err())
        .map(|p| p.message.clone())
        .collect();
    if problems.len() == decoded.nodes.len() {
        return Action {
            title,
            kind,
            edits: Vec::new(),
            disabled: Some(problems.join("; ")),
            deferred: false,
        };
    }
    Action {
        title,
        kind,
        edits: decoded.edits,
        disabled: None,
        deferred: false,
    }
}

/// Why none of `nodes` can be coded: the distinct reasons, each with its node's name.
fn refusals(nodes: &[&NodeOutcome]) -> String {
    let mut reasons: Vec<String> = Vec::new();
    for n in nodes {
        if let Err(r) = &n.result {
            let r = match &n.def_name {
                Some(name) if nodes.len() > 1 => format!("{name}: {r}"),
                _ => r.to_string(),
            };
            if !reasons.contains(&r) {
                reasons.push(r);
            }
        }
    }
    reasons.join("; ")
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::diagnostics::decode_problems;
    use wrl_scene::edit::apply_edits;

    /// A 6 × 6 grid of quads: big enough that coding makes it smaller.
    pub(crate) fn grid(def: &str) -> String {
        let n = 7;
        let mut points = Vec::new();
        for j in 0..n {
            for i in 0..n {
                points.push(format!(
                    "{} {} {}",
                    i as f64 * 0.5,
                    j as f64 * 0.25,
                    ((i * j) % 5) as f64 * 0.1
                ));
            }
        }
        let mut index = Vec::new();
        for j in 0..n - 1 {
            for i in 0..n - 1 {
                let a = j * n + i;
                index.push(format!("{} {} {} {} -1", a, a + 1, a + n + 1, a + n));
            }
        }
        format!(
            "Shape {{\n  geometry DEF {def} IndexedFaceSet {{\n    coord Coordinate {{ point [ {} ] }}\n    coordIndex [ {} ]\n  }}\n}}\n",
            points.join(", "),
            index.join(" ")
        )
    }

    fn scene() -> String {
        format!(
            "#VRML V2.0 utf8\n# kept\n{}{}Shape {{ geometry IndexedFaceSet {{ coord Coordinate {{ point [ 0 0 0, 1 0 0, 0 1 0 ] }} texCoord DEF T TextureCoordinate {{ point [ 0 0, 1 0, 0 1 ] }} coordIndex [ 0 1 2 -1 ] }} }}\nShape {{ geometry DEF Shared IndexedFaceSet {{ coord Coordinate {{ point [ 0 0 0, 1 0 0, 0 1 0 ] }} texCoord USE T coordIndex [ 0 1 2 -1 ] }} }}\n",
            grid("A"),
            grid("B")
        )
    }

    fn at(text: &str, needle: &str) -> u32 {
        text.find(needle).unwrap() as u32
    }

    fn apply(text: &str, a: &Action) -> String {
        String::from_utf8(apply_edits(text.as_bytes(), &a.edits)).unwrap()
    }

    #[test]
    fn encode_at_the_cursor_checks_and_decodes_back() {
        let text = scene();
        let doc = Document::new(&text, 1);
        let actions = code_actions(
            &doc,
            (at(&text, "A IndexedFaceSet"), at(&text, "A IndexedFaceSet")),
            &EncodeOptions::default(),
            false,
        );
        let titles: Vec<&str> = actions.iter().map(|a| a.title.as_str()).collect();
        assert_eq!(
            titles,
            ["Encode IndexedFaceSet", "Encode all"],
            "{actions:?}"
        );
        let enc = &actions[0];
        assert_eq!(enc.disabled, None);
        let coded = apply(&text, enc);
        assert!(
            coded.contains("DEF A CodedIndexedFaceSet") && coded.contains("DEF B IndexedFaceSet"),
            "{coded}"
        );
        assert!(coded.contains("PROTO CodedIndexedFaceSet") && coded.contains("# kept"));
        let coded_doc = Document::new(&coded, 2);
        assert_eq!(wrl_scene::check(coded_doc.tree()), vec![]);
        assert_eq!(decode_problems(&coded_doc), vec![]);
        // On the coded node: decode it; the declarations go with it.
        let p = at(&coded, "CodedIndexedFaceSet {");
        let actions = code_actions(&coded_doc, (p, p), &EncodeOptions::default(), false);
        let dec = actions
            .iter()
            .find(|a| a.kind == ActionKind::Decode)
            .expect("a decode action");
        assert_eq!(dec.title, "Decode node");
        let back = apply(&coded, dec);
        assert!(!back.contains("PROTO") && !back.contains("Coded"), "{back}");
        assert_eq!(wrl_scene::check(Document::new(&back, 3).tree()), vec![]);
    }

    #[test]
    fn a_selection_over_two_meshes_counts_them() {
        let text = scene();
        let doc = Document::new(&text, 1);
        let actions = code_actions(
            &doc,
            (at(&text, "A IndexedFaceSet"), at(&text, "B IndexedFaceSet")),
            &EncodeOptions::default(),
            false,
        );
        assert_eq!(actions[0].title, "Encode 2 IndexedFaceSets");
        let coded = apply(&text, &actions[0]);
        assert_eq!(coded.matches("CodedIndexedFaceSet {").count(), 2);
        assert_eq!(coded.matches("PROTO CodedIndexedFaceSet").count(), 1);
    }

    #[test]
    fn a_mesh_with_a_used_texture_coordinate_is_disabled_with_the_reason() {
        let text = scene();
        let doc = Document::new(&text, 1);
        let p = at(&text, "Shared IndexedFaceSet");
        let actions = code_actions(&doc, (p, p), &EncodeOptions::default(), false);
        let enc = &actions[0];
        assert_eq!(enc.title, "Encode IndexedFaceSet");
        assert_eq!(
            enc.disabled.as_deref(),
            Some("its texCoord node is shared (USE)")
        );
        assert!(enc.edits.is_empty());
    }

    #[test]
    fn encode_all_then_decode_all() {
        let text = scene();
        let doc = Document::new(&text, 1);
        let all = encode_all(&doc, &EncodeOptions::default()).unwrap();
        assert_eq!(all.disabled, None);
        let coded = apply(&text, &all);
        assert_eq!(
            coded.matches("CodedIndexedFaceSet {").count(),
            2,
            "the shared ones stay plain"
        );
        let coded_doc = Document::new(&coded, 2);
        assert_eq!(wrl_scene::check(coded_doc.tree()), vec![]);
        assert!(
            encode_all(&coded_doc, &EncodeOptions::default())
                .unwrap()
                .disabled
                .is_some(),
            "only the shared meshes are left"
        );
        let dec = decode_all(&coded_doc).unwrap();
        assert_eq!(dec.disabled, None);
        let back = apply(&coded, &dec);
        assert!(!back.contains("Coded") && !back.contains("PROTO"));
        assert!(decode_all(&Document::new(&back, 3)).is_none());
    }

    #[test]
    fn a_broken_coded_node_is_a_decode_problem() {
        let text = scene();
        let coded = apply(
            &text,
            &encode_all(&Document::new(&text, 1), &EncodeOptions::default()).unwrap(),
        );
        // Cut the coded connectivity short.
        let start = coded.find("coordIndex [").unwrap() + "coordIndex [".len();
        let end = start + coded[start..].find(']').unwrap();
        let broken = format!("{}2{}", &coded[..start], &coded[end..]);
        let doc = Document::new(&broken, 2);
        let problems = decode_problems(&doc);
        assert_eq!(problems.len(), 1, "{problems:?}");
        assert_eq!(problems[0].code, "coded-decode");
        let dec = decode_all(&doc).unwrap();
        assert_eq!(dec.disabled, None, "the other node still decodes");
    }

    #[test]
    fn quick_fixes_change_misspelled_names_and_declare_coded_protos() {
        let doc = Document::new("#VRML V2.0 utf8\nShape { apperance Appearance { } }\nShape { geometry CodedIndexedFaceSet { coordIndex [ 3 1 ] } }\n", 1);
        let at = doc
            .text()
            .windows(9)
            .position(|w| w == b"apperance")
            .unwrap() as u32;
        let fixes = quick_fixes(&doc, (at, at), &protos::Decoders::Embed);
        assert_eq!(fixes.len(), 1);
        assert_eq!(fixes[0].title, "Change to 'appearance'");
        let fixed = wrl_scene::edit::apply_edits(doc.text(), &fixes[0].edits);
        assert!(String::from_utf8(fixed)
            .unwrap()
            .contains("Shape { appearance Appearance"));
        let at = doc.text().windows(5).position(|w| w == b"Coded").unwrap() as u32;
        let fixes = quick_fixes(&doc, (at, at), &protos::Decoders::Embed);
        assert_eq!(
            fixes.iter().map(|f| f.title.as_str()).collect::<Vec<_>>(),
            ["Declare the coded node PROTOs"]
        );
        let declared = wrl_syntax::parse(wrl_scene::edit::apply_edits(doc.text(), &fixes[0].edits));
        assert_eq!(
            wrl_scene::coded::protos::declared(&declared),
            ["CodedIndexedFaceSet"]
        );
    }
}
