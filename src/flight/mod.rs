//! UAVs in time: the motion model (with accelerating legs, [`profile`]), the
//! fleet's separation, departure delays, transit layers, and trajectory
//! crossings.

pub mod crossings;
pub mod layers;
pub mod motion;
pub mod profile;
pub mod schedule;
pub mod separation;
