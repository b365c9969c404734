//! The syntax layer: pest grammars (in `grammar/`) and the code that turns
//! their parse trees into plain values.
//!
//! **Architecture Invariant:** pest types never leave this module. Each
//! language has one `parse(&Source) -> Result<Value>` entry point, and every
//! complaint is a [`crate::Diagnostic`] with file:line:col.

pub mod rules;
