//! `mobman`: simulate and inspect a skid-steering mobile manipulator from scenario files.

mod atomic;
mod figures;
mod inspect;
mod plot;
mod report;
mod run;
mod scenario;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Modelling, control and simulation of the REX skid-steering platform with a 5R arm.
#[derive(Parser)]
#[command(name = "mobman", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Simulate one scenario: writes trajectory.csv, summary.json and plots.
    Run {
        /// Scenario file (TOML); the built-in paper circle when absent.
        scenario: Option<PathBuf>,
        /// Output directory [default: out/<scenario name>].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Do not write PNG/SVG plots.
        #[arg(long)]
        no_plots: bool,
        /// Print nothing but errors.
        #[arg(long)]
        quiet: bool,
    },
    /// Print every model term at given states as JSON, for cross-checking with other tools.
    Inspect {
        /// Scenario file (TOML); the built-in paper circle when absent.
        scenario: Option<PathBuf>,
        /// JSON file with `{"q": [10 numbers], "w": [8 numbers]}` or an array of such objects.
        #[arg(long)]
        state: PathBuf,
    },
}

fn run() -> anyhow::Result<ExitCode> {
    match Cli::parse().command {
        Command::Run {
            scenario,
            out,
            no_plots,
            quiet,
        } => {
            let opts = run::RunOptions {
                scenario: scenario.as_deref(),
                out,
                no_plots,
                quiet,
            };
            if !run::run(&opts)? {
                return Ok(ExitCode::FAILURE);
            }
        }
        Command::Inspect { scenario, state } => inspect::run(scenario.as_deref(), &state)?,
    }
    Ok(ExitCode::SUCCESS)
}

fn main() -> ExitCode {
    match run() {
        Ok(code) => code,
        Err(err) => {
            eprintln!("error: {err:#}");
            ExitCode::FAILURE
        }
    }
}
