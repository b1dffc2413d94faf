//! The `fullcar` command line as a library: its commands and everything it writes (CSV, JSON,
//! tables, figures, the summary of `reproduce`), on top of the `fullcar` core library, which
//! computes every number, and the explorer `fullcar serve` puts in a browser. `main.rs` only
//! parses, runs and maps errors to exit codes.

pub mod cli;
pub mod output;
pub mod serve;
