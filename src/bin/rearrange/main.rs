//! The `rearrange` command line: parse ([`args`]), run the command
//! ([`commands`]), choose the exit code.

mod args;
mod commands;

use clap::Parser;
use std::process::ExitCode;

#[global_allocator]
static ALLOC: rearrange::bench::CountingAllocator = rearrange::bench::CountingAllocator;

fn main() -> ExitCode {
    match commands::run(args::Cli::parse()) {
        Ok(code) => code,
        Err(e) => {
            // Bad input, usage or I/O: exit status 2, and no partial output file.
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}
