//! Node types as the checker sees them (standard nodes, Scripts with their declarations,
//! PROTOs) and how a name resolves to one of their fields or events.

use std::cell::Cell;
use std::rc::Rc;

use crate::builtin;
use crate::field_type::{find_declared, Access, FieldType, NodeClasses, Origin};
use crate::node_table::{self, NodeDef};
use crate::vendor;

/// A field, eventIn or eventOut declared by a PROTO, EXTERNPROTO or Script.
#[derive(Clone, Debug)]
pub struct Decl {
    pub name: String,
    /// `None` when the declaration names a type that does not exist (already reported).
    pub ty: Option<FieldType>,
    pub access: Access,
    pub span: (u32, u32),
    /// For node fields: the classes of the inner fields it is bound to with IS.
    accepts: Cell<NodeClasses>,
}

impl Decl {
    pub fn new(name: String, ty: Option<FieldType>, access: Access, span: (u32, u32)) -> Decl {
        Decl {
            name,
            ty,
            access,
            span,
            accepts: Cell::new(NodeClasses::ANY),
        }
    }

    /// What an instance may pass in this field.
    pub fn accepts(&self) -> NodeClasses {
        self.accepts.get()
    }

    /// Restricts what an instance may pass in this field to what an IS-bound inner field takes.
    pub fn narrow_accepts(&self, inner: NodeClasses) {
        let current = self.accepts.get();
        let narrowed = NodeClasses(current.0 & inner.0);
        self.accepts.set(if narrowed.is_empty() {
            current
        } else {
            narrowed
        });
    }
}

#[derive(Debug)]
pub struct ProtoType {
    pub name: String,
    pub decls: Vec<Decl>,
    pub external: bool,
    /// The classes of the first node of the body (what the PROTO can stand for); unknown
    /// (empty) for EXTERNPROTOs and until the body has been read.
    classes: Cell<NodeClasses>,
    /// Interpolators of the body whose key or keyValue is bound with IS: their counts are
    /// checked at each instance.
    pub key_counts: std::cell::RefCell<Vec<super::interpolators::BoundCounts>>,
    /// The number of numbers in each interface field's default value.
    pub default_counts: std::collections::HashMap<String, usize>,
}

impl ProtoType {
    pub fn new(name: String, decls: Vec<Decl>, external: bool) -> ProtoType {
        ProtoType {
            name,
            decls,
            external,
            classes: Cell::new(NodeClasses::NONE),
            key_counts: Default::default(),
            default_counts: Default::default(),
        }
    }
    pub fn set_classes(&self, classes: NodeClasses) {
        self.classes.set(classes);
    }
}

/// What a name in a node body or ROUTE refers to, and in which role it is used: `set_x` of an
/// exposedField `x` is an eventIn, `x_changed` an eventOut, `x` itself the exposedField.
#[derive(Clone, Copy, Debug)]
pub struct Member {
    /// `None` for a vendor's field (no table says its type) and a declaration of an unknown type.
    pub ty: Option<FieldType>,
    pub role: Access,
    pub accepts: NodeClasses,
    /// Where a built-in member comes from; `None` for the declarations of PROTOs and Scripts.
    pub origin: Option<Origin>,
}

#[derive(Clone, Debug)]
pub enum NodeType {
    Builtin(&'static NodeDef),
    Script(Rc<Vec<Decl>>),
    Proto(Rc<ProtoType>),
    Unknown,
}

fn implied_role(declared: &str, used: &str, access: Access) -> Access {
    if declared == used {
        access
    } else if used.starts_with("set_") {
        Access::EventIn
    } else {
        Access::EventOut
    }
}

fn decl_member(decls: &[Decl], name: &str) -> Option<Member> {
    let d = find_declared(decls, name, |d| &d.name, |d| d.access)?;
    let accepts = if d.ty.is_some_and(FieldType::is_node) {
        d.accepts.get()
    } else {
        NodeClasses::NONE
    };
    Some(Member {
        ty: d.ty,
        role: implied_role(&d.name, name, d.access),
        accepts,
        origin: None,
    })
}

/// A member of a built-in node: its own, one X3D adds to it, or a vendor's known extension
/// (of unknown type, usable in every role).
fn builtin_member(def: &NodeDef, name: &str) -> Option<Member> {
    if let Some(f) = builtin::field(def, name) {
        return Some(Member {
            ty: Some(f.ty),
            role: implied_role(f.name, name, f.access),
            accepts: f.accepts,
            origin: Some(f.origin),
        });
    }
    if let Some((f, origin)) = builtin::old_name(def, name) {
        return Some(Member {
            ty: Some(f.ty),
            role: f.access,
            accepts: f.accepts,
            origin: Some(origin),
        });
    }
    vendor::field(def.name, name).map(|v| Member {
        ty: None,
        role: Access::ExposedField,
        accepts: NodeClasses::ANY,
        origin: Some(Origin::Vendor(v)),
    })
}

impl NodeType {
    pub fn name(&self) -> String {
        match self {
            NodeType::Builtin(d) => d.name.to_string(),
            NodeType::Script(_) => "Script".to_string(),
            NodeType::Proto(p) => p.name.clone(),
            NodeType::Unknown => "this".to_string(),
        }
    }

    /// Where a built-in node type comes from; `None` for Scripts' and PROTOs' own declarations.
    pub fn origin(&self) -> Option<Origin> {
        match self {
            NodeType::Builtin(d) => Some(d.origin),
            _ => None,
        }
    }

    pub fn is_unknown(&self) -> bool {
        matches!(self, NodeType::Unknown)
    }

    /// The classes of the node; empty when not known (nothing to check then).
    pub fn classes(&self) -> NodeClasses {
        match self {
            NodeType::Builtin(d) => builtin::classes(d),
            NodeType::Script(_) => NodeClasses::CHILD,
            NodeType::Proto(p) => p.classes.get(),
            NodeType::Unknown => NodeClasses::NONE,
        }
    }

    pub fn member(&self, name: &str) -> Option<Member> {
        match self {
            NodeType::Builtin(d) => builtin_member(d, name),
            NodeType::Script(decls) => decl_member(decls, name)
                .or_else(|| builtin_member(node_table::node_def("Script")?, name)),
            NodeType::Proto(p) => decl_member(&p.decls, name),
            NodeType::Unknown => None,
        }
    }

    /// The member a ROUTE may send to. Like common browsers, `x` also finds an eventIn
    /// declared as `set_x`.
    pub fn event_in(&self, name: &str) -> Option<Member> {
        let found = self.member(name).filter(|m| m.role.can_receive());
        found.or_else(|| {
            self.member(&format!("set_{name}"))
                .filter(|m| m.role.can_receive())
        })
    }

    /// The member a ROUTE may come from; `x` also finds an eventOut declared as `x_changed`.
    pub fn event_out(&self, name: &str) -> Option<Member> {
        let found = self.member(name).filter(|m| m.role.can_send());
        found.or_else(|| {
            self.member(&format!("{name}_changed"))
                .filter(|m| m.role.can_send())
        })
    }

    pub fn member_names(&self) -> Vec<String> {
        match self {
            NodeType::Builtin(d) => d.fields.iter().map(|f| f.name.to_string()).collect(),
            NodeType::Script(decls) => decls
                .iter()
                .map(|d| d.name.clone())
                .chain(
                    node_table::node_def("Script")
                        .into_iter()
                        .flat_map(|d| d.fields.iter().map(|f| f.name.to_string())),
                )
                .collect(),
            NodeType::Proto(p) => p.decls.iter().map(|d| d.name.clone()).collect(),
            NodeType::Unknown => Vec::new(),
        }
    }
}
