//! UAVs in time: the motion model, the fleet's separation, departure delays,
//! transit layers, and trajectory crossings.

pub mod crossings;
pub mod layers;
pub mod motion;
pub mod schedule;
pub mod separation;
