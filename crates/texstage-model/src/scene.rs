//! Scene files (stub).
