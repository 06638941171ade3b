//! `formation-drag`: the command-line front end of the formation_drag model.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use formation_drag::cli;

#[derive(Parser)]
#[command(
    name = "formation-drag",
    version,
    about = "Induced drag of wing formations in and out of ground effect"
)]
struct Args {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Solve a scene: per surface the trimmed α, C_L, C_Di, C_D/C_D,s and
    /// rolling moment, and the formation total.
    Solve {
        /// Scene YAML file.
        scene: PathBuf,
        /// Print one JSON object instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Recommend each trailer's (Δy, Δz) to the leader that minimises the
    /// scene's `advice.objective`, within its bounds, trust radius,
    /// separation and roll limits.
    Optimize {
        /// Scene YAML file (its `advice:` section holds the settings).
        scene: PathBuf,
        /// Print one JSON object instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Recompute the paper's Table 1 and figures into DIR/report.md.
    Paper {
        /// Output directory.
        #[arg(long, default_value = "out/paper")]
        out: PathBuf,
        /// Δz scan step of Table 1, root chords.
        #[arg(long, default_value_t = 0.02)]
        step: f64,
    },
}

fn main() -> ExitCode {
    let args = Args::parse();
    let result = match args.command {
        Command::Solve { scene, json } => cli::solve::run(&scene, json),
        Command::Optimize { scene, json } => cli::optimize::run(&scene, json),
        Command::Paper { out, step } => cli::paper::run(&out, step),
    };
    match result {
        Ok(text) => {
            print!("{text}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
