//! UAVs in time: the motion model, the fleet's separation, departure delays,
//! and trajectory crossings.

pub mod crossings;
pub mod motion;
pub mod schedule;
pub mod separation;
