//! What cofre writes: pictures and flight files.

pub mod export;
pub mod svg;
pub mod viewer;
