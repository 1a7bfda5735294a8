//! Scene layer: the VRML97 node table, the scene model and validation.
pub mod field_type;
pub mod node_table;
