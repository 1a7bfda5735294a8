//! The kinds of node that have a coded form: one name for each in the plain and in the coded
//! scene, so that no other file spells them.

use std::fmt;

/// A node type that `wrlc encode` codes, named by its plain form.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CodedKind {
    IndexedFaceSet,
    PositionInterpolator,
    OrientationInterpolator,
    /// docs/coded-format.md §15.
    PointSet,
}

impl CodedKind {
    pub const ALL: [CodedKind; 4] = [
        CodedKind::IndexedFaceSet,
        CodedKind::PositionInterpolator,
        CodedKind::OrientationInterpolator,
        CodedKind::PointSet,
    ];

    /// The two interpolators.
    pub const INTERPOLATORS: [CodedKind; 2] = [
        CodedKind::PositionInterpolator,
        CodedKind::OrientationInterpolator,
    ];

    /// The plain node type, as VRML97 names it.
    pub const fn plain(self) -> &'static str {
        match self {
            CodedKind::IndexedFaceSet => "IndexedFaceSet",
            CodedKind::PositionInterpolator => "PositionInterpolator",
            CodedKind::OrientationInterpolator => "OrientationInterpolator",
            CodedKind::PointSet => "PointSet",
        }
    }

    /// The coded node type (the PROTO that docs/coded-format.md declares).
    pub const fn coded(self) -> &'static str {
        match self {
            CodedKind::IndexedFaceSet => "CodedIndexedFaceSet",
            CodedKind::PositionInterpolator => "CodedPositionInterpolator",
            CodedKind::OrientationInterpolator => "CodedOrientationInterpolator",
            CodedKind::PointSet => "CodedPointSet",
        }
    }

    pub fn from_plain(name: &str) -> Option<CodedKind> {
        CodedKind::ALL.into_iter().find(|k| k.plain() == name)
    }

    pub fn from_coded(name: &str) -> Option<CodedKind> {
        CodedKind::ALL.into_iter().find(|k| k.coded() == name)
    }

    /// Numbers per keyValue element of an interpolator (3 for positions, 4 for rotations);
    /// `None` for meshes and point sets.
    pub fn values_per_key(self) -> Option<usize> {
        match self {
            CodedKind::IndexedFaceSet | CodedKind::PointSet => None,
            CodedKind::PositionInterpolator => Some(3),
            CodedKind::OrientationInterpolator => Some(4),
        }
    }
}

impl fmt::Display for CodedKind {
    /// The plain type name.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.plain())
    }
}

#[cfg(test)]
mod tests {
    use super::CodedKind;

    #[test]
    fn names_go_both_ways() {
        for k in CodedKind::ALL {
            assert_eq!(CodedKind::from_plain(k.plain()), Some(k));
            assert_eq!(CodedKind::from_coded(k.coded()), Some(k));
            assert_eq!(k.coded(), format!("Coded{k}"));
            assert!(crate::node_table::node_def(k.plain()).is_some());
        }
        assert_eq!(CodedKind::from_plain("CodedIndexedFaceSet"), None);
    }
}
