//! The barrier: the region, where UAVs must stand (Algorithm 1), the zones,
//! and the guarantees a formation gives (the certificate, failures,
//! intruders).

pub mod certificate;
pub mod coverage;
pub mod failures;
pub mod intruders;
pub mod potential_positions;
pub mod region;
pub mod zones;
