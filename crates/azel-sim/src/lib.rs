//! Closed-loop simulation of an azimuth/elevation platform (work in progress).

pub mod scenario;
