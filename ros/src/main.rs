//! `formation-drag`: the command-line front end of the formation_drag model.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use formation_drag::sweep::{Axis, Param};
use formation_drag_ros::cli;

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
        /// Also each trailer's sweet spot: how far from the recommendation,
        /// along the principal axes of its drag's curvature, it keeps 90 %
        /// and 50 % of its saving (trimmed solves; scene length units).
        #[arg(long)]
        sweet_spot: bool,
    },
    /// Recompute the paper's Table 1 and figures into DIR/report.md.
    Paper {
        /// Output directory (relative: under the current directory).
        #[arg(long, default_value = "out/paper")]
        out: PathBuf,
        /// Δz scan step of Table 1, root chords.
        #[arg(long, default_value_t = 0.02)]
        step: f64,
    },
    /// Fly a simulated V formation and publish every aircraft's
    /// `<id>/pose` (PoseStamped, ENU `world`) and `<id>/altitude` (Range)
    /// over DDS, as formation_drag_node's default config expects.
    Sim {
        #[arg(long, default_value_t = 5)]
        count: usize,
        /// Steps per second, Hz.
        #[arg(long, default_value_t = 20.0)]
        rate: f64,
        /// Simulated seconds to fly (default: until killed).
        #[arg(long)]
        duration: Option<f64>,
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Position and height noise σ, m.
        #[arg(long, default_value_t = 0.05)]
        noise: f64,
        /// Drift amplitude, m.
        #[arg(long, default_value_t = 1.0)]
        drift: f64,
        /// Track, degrees counter-clockwise from east.
        #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
        heading: f64,
        /// The leader's height above ground, m.
        #[arg(long, default_value_t = 20.0)]
        altitude: f64,
        /// Publish /clock and stamp with the simulated clock.
        #[arg(long)]
        sim_time: bool,
        #[arg(long, default_value = "/")]
        namespace: String,
        /// The SROS2 enclave, used when ROS_SECURITY_ENABLE=true
        /// (ROS_SECURITY_ENCLAVE_OVERRIDE takes precedence), as
        /// `--ros-args --enclave` on the node.
        #[arg(long)]
        enclave: Option<String>,
    },
    /// Print formation_drag_node's advice as it arrives: a table per cycle,
    /// or YAML like `ros2 topic echo`.
    Echo {
        #[arg(long, default_value = "/drag_advice")]
        topic: String,
        /// Stop after this many messages.
        #[arg(long)]
        count: Option<usize>,
        #[arg(long)]
        yaml: bool,
        /// Fail if no message arrives within this many seconds.
        #[arg(long)]
        timeout: Option<f64>,
        /// The SROS2 enclave, as for `sim`.
        #[arg(long)]
        enclave: Option<String>,
    },
    /// Replay a rosbag2 bag (MCAP or sqlite3) through the node's cycle on
    /// bag time and record its advice into a new MCAP bag: the same bag
    /// gives the same output, bit for bit.
    Replay {
        /// The input bag directory (with metadata.yaml).
        bag: PathBuf,
        /// The output bag directory; must not exist.
        #[arg(long)]
        out: PathBuf,
        /// The node's parameters file (ros__parameters layout).
        #[arg(long)]
        params: Option<PathBuf>,
        /// A parameter override, name:=value (repeatable), as -p on the node.
        #[arg(short = 'p', long = "param")]
        param: Vec<String>,
        /// Also write every wing of every cycle as CSV.
        #[arg(long)]
        csv: Option<PathBuf>,
    },
    /// Sweep a scene over one or two of Δx, Δy, Δz, h, α; write CSV, and an
    /// SVG and PNG line or contour plot of every aircraft's C_D/C_D,s.
    Sweep {
        /// Scene YAML file.
        scene: PathBuf,
        #[arg(long, value_parser = param_parser())]
        param: Param,
        #[arg(long, allow_hyphen_values = true)]
        from: f64,
        #[arg(long, allow_hyphen_values = true)]
        to: f64,
        #[arg(long, default_value_t = 41)]
        steps: usize,
        /// A second axis, for a contour plot.
        #[arg(long, value_parser = param_parser())]
        param2: Option<Param>,
        #[arg(long, allow_hyphen_values = true)]
        from2: Option<f64>,
        #[arg(long, allow_hyphen_values = true)]
        to2: Option<f64>,
        #[arg(long, default_value_t = 21)]
        steps2: usize,
        /// Aircraft the first axis moves (repeatable; default: every trailer).
        #[arg(long)]
        aircraft: Vec<String>,
        /// Aircraft the second axis moves (repeatable; default: every trailer).
        #[arg(long)]
        aircraft2: Vec<String>,
        /// The scene's length unit, for the axes: `c` (the default: lengths
        /// are in the leader's root chord, as in the paper's cases) labels
        /// them Δy/c; any other (`m`) labels them Δy (m).
        #[arg(long, default_value = "c")]
        unit: String,
        /// Output directory (relative: under the current directory).
        #[arg(long, default_value = "out/sweep")]
        out: PathBuf,
    },
}

/// A sweep parameter by its name, the names listed in `--help`.
fn param_parser() -> impl clap::builder::TypedValueParser<Value = Param> {
    use clap::builder::TypedValueParser as _;
    clap::builder::PossibleValuesParser::new(Param::NAMES).try_map(|s| s.parse::<Param>())
}

/// Runs a model command on rayon's pool: called from outside it, every
/// parallel loop of the model would put this thread to sleep on a latch
/// and wake it again (a fifth of a replay's wall time). The live commands,
/// which wait on DDS, stay off it.
fn on_pool<T: Send>(command: impl FnOnce() -> T + Send) -> T {
    rayon::scope(|_| command())
}

fn main() -> ExitCode {
    // Our warnings; the DDS stack's noise off. `RUST_LOG=formation_drag::advice=debug`
    // shows the optimiser's iterations.
    // No node of the command writes `/rosout`: its sink stays unattached.
    let _ = formation_drag_ros::node::logging::init("warn", &Default::default(), "");
    let args = Args::parse();
    let result = match args.command {
        Command::Solve { scene, json } => on_pool(|| cli::solve::run(&scene, json)),
        Command::Optimize {
            scene,
            json,
            sweet_spot,
        } => on_pool(|| cli::optimize::run(&scene, json, sweet_spot)),
        Command::Paper { out, step } => on_pool(|| cli::paper::run(&out, step)),
        Command::Sim {
            count,
            rate,
            duration,
            seed,
            noise,
            drift,
            heading,
            altitude,
            sim_time,
            namespace,
            enclave,
        } => cli::live::sim(cli::live::SimRun {
            settings: formation_drag_ros::node::sim::SimSettings {
                count,
                seed,
                noise,
                drift,
                heading_deg: heading,
                altitude,
                ..Default::default()
            },
            rate_hz: rate,
            duration,
            sim_time,
            namespace,
            enclave,
        }),
        Command::Replay {
            bag,
            out,
            params,
            param,
            csv,
        } => on_pool(|| cli::replay::run(&bag, &out, params.as_deref(), &param, csv.as_deref())),
        Command::Echo {
            topic,
            count,
            yaml,
            timeout,
            enclave,
        } => cli::live::echo(&topic, count, yaml, timeout, enclave.as_deref()),
        Command::Sweep {
            scene,
            param,
            from,
            to,
            steps,
            param2,
            from2,
            to2,
            steps2,
            aircraft,
            aircraft2,
            unit,
            out,
        } => {
            let mut axes = vec![Axis {
                param,
                from,
                to,
                steps,
                aircraft,
            }];
            match (param2, from2, to2) {
                (Some(param), Some(from), Some(to)) => axes.push(Axis {
                    param,
                    from,
                    to,
                    steps: steps2,
                    aircraft: aircraft2,
                }),
                (None, None, None) => {}
                _ => {
                    eprintln!("error: --param2 needs --from2 and --to2");
                    return ExitCode::FAILURE;
                }
            }
            on_pool(|| cli::sweep::run(&scene, &axes, &unit, &out))
        }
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
