//! Controllers for inertially stabilized azimuth/elevation platforms (work in progress).
#![cfg_attr(not(any(test, feature = "std")), no_std)]
