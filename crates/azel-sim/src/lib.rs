//! Closed-loop simulation (work in progress).
