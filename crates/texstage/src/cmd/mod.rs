//! One module per `texstage` subcommand.

pub(crate) mod bench;
pub(crate) mod explain;
pub(crate) mod info;
pub(crate) mod keys;
pub(crate) mod render;
pub(crate) mod trace;
