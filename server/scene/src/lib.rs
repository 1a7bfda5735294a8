//! Scene layer: the VRML97 node table, typed views of the syntax tree, and validation.
pub mod builtin;
pub mod check;
pub mod coded;
pub mod decode;
pub mod decoded_arrays;
pub mod diagnostic;
pub mod edit;
pub mod encode;
pub mod extract;
pub mod field_type;
pub mod format;
pub mod gzip;
pub mod header;
pub mod names;
pub mod node_summary;
pub mod node_table;
mod shared_coord;
mod statement_env;
mod statement_runs;
pub mod stats;
pub mod syntax_view;
pub mod usage;
pub mod vendor;
pub mod watch;
pub mod x3d_table;

pub use check::{check, check_cached, has_errors, CheckCache};
pub use diagnostic::{Diagnostic, Severity};
