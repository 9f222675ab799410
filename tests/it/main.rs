//! cofre's integration tests, one binary with a suite per subject; most
//! run the real `cofre` binary in a temporary folder ([`common::Sandbox`]).

mod barrier;
mod cli;
mod common;
mod experiment;
mod first_hour;
mod fleets;
mod forged;
mod geo;
mod gis;
mod input;
mod layers;
mod mixed_ranges;
mod ogr;
mod outputs;
mod regions;
mod safety;
mod solvers;
mod viewer;
