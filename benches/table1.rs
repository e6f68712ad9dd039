//! `cargo bench`: the Table 1 benchmark, the same code as `sepao table1`. Options after `--`
//! are those of `sepao table1` (e.g. `cargo bench -- --frames 5 --sizes 5,11`); the results go
//! to `target/table1/` unless `--out` says otherwise.

use anyhow::Result;
use clap::Parser;
use sepao::bench::{table1, Table1Options};

#[derive(Parser)]
struct BenchCli {
    #[command(flatten)]
    options: Table1Options,
}

fn main() -> Result<()> {
    // cargo passes --bench to harness = false targets; it is not ours.
    let args = std::env::args().filter(|a| a != "--bench");
    let mut cli = BenchCli::parse_from(args);
    if cli.options.out.is_none() {
        cli.options.out = Some(std::path::PathBuf::from("target/table1"));
    }
    let report = table1(&cli.options)?;
    print!("{}", report.markdown);
    Ok(())
}
