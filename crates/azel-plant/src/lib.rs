//! Physical model of the platform (work in progress).
