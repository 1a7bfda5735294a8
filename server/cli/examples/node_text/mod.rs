//! The text of a node's field as written, for the corpus examples that read coded nodes
//! (draco_compare.rs, connectivity_compare.rs).

use wrl_scene::syntax_view::{NodeView, Value};

/// The text of field `name`'s value, or nothing when the node has no such field.
pub fn field_text<'a>(view: &NodeView<'a>, name: &str) -> &'a [u8] {
    view.field(name)
        .and_then(|f| f.value())
        .map(|v| value_text(view, v))
        .unwrap_or_default()
}

/// The text of a value inside the node.
fn value_text<'a>(view: &NodeView<'a>, v: Value<'a>) -> &'a [u8] {
    let base = view.0.start();
    let text = view.0.text();
    &text[(v.start() - base) as usize..(v.end() - base) as usize]
}
