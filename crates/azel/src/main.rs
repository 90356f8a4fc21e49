//! The `azel` command-line tool (work in progress).
fn main() {}
