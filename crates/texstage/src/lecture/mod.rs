//! The lecture's claims made visible and measured: [`numbers`] computes
//! the figures behind them (`texstage numbers`) from the CPU reference and
//! the geometry; [`contrast`] lays out its side-by-side pictures with a
//! difference panel (`texstage sheet`); [`marker`] draws the projected
//! light on a lighting picture.

pub mod contrast;
pub mod contrasts;
pub mod marker;
pub mod numbers;
