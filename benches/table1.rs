//! `cargo bench`: the Table 1 benchmark, run as `sepao table1` (the binary cargo built for this
//! target). Options after `--` are those of `sepao table1` (e.g. `cargo bench -- --frames 5
//! --sizes 5,11`); the results go to `target/table1/` unless `--out` says otherwise.

use std::process::{Command, ExitCode};

fn main() -> ExitCode {
    // cargo passes --bench to harness = false targets; it is not ours.
    let args: Vec<String> = std::env::args().skip(1).filter(|a| a != "--bench").collect();
    let mut command = Command::new(env!("CARGO_BIN_EXE_sepao"));
    command.arg("table1").args(&args);
    if !args.iter().any(|a| a == "--out" || a.starts_with("--out=")) {
        command.args(["--out", "target/table1"]);
    }
    match command.status() {
        Ok(status) if status.success() => ExitCode::SUCCESS,
        Ok(_) => ExitCode::FAILURE,
        Err(e) => {
            eprintln!("cargo bench: cannot run {}: {e}", env!("CARGO_BIN_EXE_sepao"));
            ExitCode::FAILURE
        }
    }
}
