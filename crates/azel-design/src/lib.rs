//! Controller design and linear analysis for azimuth/elevation gimbals.

pub mod error;
pub mod poly;
pub mod routh;
pub mod tf;
#[cfg(test)]
mod test_util;

pub use error::DesignError;
