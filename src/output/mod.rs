//! What cofre writes: pictures, flight files and the files themselves.

pub mod export;
pub mod io;
pub mod svg;
pub mod viewer;
