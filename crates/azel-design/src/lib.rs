//! Controller design and linear analysis (work in progress).
