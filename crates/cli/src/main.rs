//! `mobman`: simulate and inspect a skid-steering mobile manipulator from scenario files.

/// Prints a line on stdout; a closed stdout (`mobman run | head`) is not an error.
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout(), $($arg)*);
    }};
}

/// `n` of `noun` in a message: "1 run", "2 runs".
fn count(n: usize, noun: &str) -> String {
    if n == 1 {
        format!("1 {noun}")
    } else {
        format!("{n} {noun}s")
    }
}

/// An error if the output directory `out` is one of the input directories `dirs`, whose files
/// the command would replace (`why` says what it would do).
fn out_is_no_input(
    out: &std::path::Path,
    dirs: &[std::path::PathBuf],
    why: &str,
) -> anyhow::Result<()> {
    if let Ok(target) = out.canonicalize()
        && let Some(dir) = dirs
            .iter()
            .find(|d| d.canonicalize().is_ok_and(|d| d == target))
    {
        anyhow::bail!(
            "--out {} is the input {}: {why}; choose another --out",
            out.display(),
            dir.display()
        );
    }
    Ok(())
}

mod check;
mod inspect;
mod mjcf;
mod progress;
mod redraw;
mod run;
mod rundir;
mod scenario;
mod sweep;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Modelling, control and simulation of skid-steering mobile manipulators (the REX platform
/// with the paper's 5R arm or an arm from a URDF file).
#[derive(Parser)]
#[command(name = "mobman", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Simulate one scenario: writes trajectory.csv, summary.json, plots, animation.html and
    /// animation.gif.
    Run(run::RunOptions),
    /// Check a scenario's values without running it (exit 0 valid, 2 not); nothing is written.
    Check {
        /// Scenario file (TOML).
        scenario: PathBuf,
        /// Print the scenario on stdout with every default filled in (TOML that reads back
        /// the same).
        #[arg(long)]
        print: bool,
    },
    /// Rebuild animation.html and animation.gif in a run directory from its summary.json and
    /// trajectory.csv.
    Animate {
        /// The output directory of `mobman run`.
        dir: PathBuf,
        /// Print nothing but errors.
        #[arg(long)]
        quiet: bool,
    },
    /// Overlay two or more runs: paths, errors and torques, named by their scenarios.
    Compare {
        /// The output directories of `mobman run`.
        #[arg(required = true, num_args = 2..)]
        dirs: Vec<PathBuf>,
        /// Output directory.
        #[arg(long, default_value = "out/compare")]
        out: PathBuf,
        /// Print nothing but errors.
        #[arg(long)]
        quiet: bool,
    },
    /// Run every scenario of a sweep file, in parallel; resumable and shardable.
    Sweep(sweep::Options),
    /// Join the output directories of a sharded sweep into one results.csv.
    Merge {
        /// The shard directories.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// Output directory.
        #[arg(long, default_value = "out/merged")]
        out: PathBuf,
        /// Do not write the sweep's PNG/SVG plots.
        #[arg(long)]
        no_plots: bool,
    },
    /// Print every model term at given states as JSON, for cross-checking with other tools.
    Inspect {
        /// Scenario file (TOML); the built-in paper circle when absent.
        scenario: Option<PathBuf>,
        /// JSON file with `{"q": [5 + n numbers], "w": [3 + n numbers]}` (n arm joints: 10 and 8 for
        /// the 5R) or an array of such objects.
        #[arg(long)]
        state: PathBuf,
    },
    /// Write the scenario's robot as MJCF XML for the MuJoCo physics engine (docs/contact.md).
    Mjcf {
        /// Scenario file (TOML); the built-in paper circle when absent.
        scenario: Option<PathBuf>,
        /// Output file [default: stdout].
        #[arg(long)]
        out: Option<PathBuf>,
    },
}

/// Runs the command; `Ok(false)` when it finished but some run did not succeed.
fn run() -> anyhow::Result<bool> {
    match Cli::parse().command {
        Command::Run(opts) => run::run(&opts),
        Command::Sweep(opts) => sweep::run(&opts),
        Command::Merge {
            dirs,
            out,
            no_plots,
        } => sweep::merge(&dirs, &out, no_plots),
        Command::Check { scenario, print } => check::run(&scenario, print).map(|()| true),
        Command::Animate { dir, quiet } => redraw::animate(&dir, quiet).map(|()| true),
        Command::Compare { dirs, out, quiet } => redraw::compare(&dirs, &out, quiet).map(|()| true),
        Command::Inspect { scenario, state } => {
            inspect::run(scenario.as_deref(), &state).map(|()| true)
        }
        Command::Mjcf { scenario, out } => {
            mjcf::run(scenario.as_deref(), out.as_deref()).map(|()| true)
        }
    }
}

/// The exit status of an error: 1 when `inspect`'s terms at a valid state are not finite (the
/// state is out of the model's range: the model, not the input, has no result), else 2.
fn exit_status(err: &anyhow::Error) -> u8 {
    let term = |e: &(dyn std::error::Error + 'static)| {
        matches!(
            e.downcast_ref::<mobman_report::Error>(),
            Some(mobman_report::Error::TermNotFinite { .. })
        )
    };
    if err.chain().any(term) { 1 } else { 2 }
}

/// The exit status, one rule (docs/cli.md): 0 success; 1 a result was recorded, but a run in
/// it diverged or failed; 2 no result: bad input or usage (clap's own usage errors exit 2
/// too), or output that cannot be written.
fn main() -> ExitCode {
    if let Err(err) = mobman_draw::atomic::remove_temp_files_on_signal() {
        eprintln!("warning: {err:#}");
    }
    match run() {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        Err(err) => {
            eprintln!("error: {err:#}");
            ExitCode::from(exit_status(&err))
        }
    }
}
