//! One module per `texstage` subcommand.

pub(crate) mod bench;
pub(crate) mod compare;
pub(crate) mod explain;
pub(crate) mod info;
pub(crate) mod keys;
pub(crate) mod profiles;
pub(crate) mod render;
pub(crate) mod trace;
pub(crate) mod validate;
