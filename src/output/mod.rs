//! What cofre writes: pictures and files.

pub mod io;
pub mod svg;
