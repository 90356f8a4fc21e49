//! Controller design and linear analysis for azimuth/elevation gimbals.

pub mod error;
pub mod map;
pub mod margins;
pub mod paper;
pub mod poly;
pub mod routh;
#[cfg(test)]
mod test_util;
pub mod tf;

pub use error::DesignError;
