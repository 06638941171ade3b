//! `formation-drag replay IN_BAG --out OUT_BAG [--params F] [--csv FILE]`:
//! a recorded bag through the node's cycle on bag time, the advice written
//! to a new MCAP bag (and optionally CSV).
//!
//! Both outputs are claimed before the first message is read (the bag's
//! `OUT.partial`, locked; the CSV's `FILE.partial`, created new), written
//! as the replay goes, and moved into place only when the whole replay
//! is: a path that cannot be written is found at once, and a failed
//! replay leaves neither output behind.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use super::CliError;
use crate::bag::writer::{BagWriter, io_why};
use crate::bag::{BagError, BagReader};
use crate::node::config::NodeConfig;
use crate::node::cycle::{CycleOutput, NODE_NAME};
use crate::node::diagnostics::Updater;
use crate::node::msgs::{Time, WingAdvice};
use crate::node::params::{LoadError, ParamError, Parameters};
use crate::node::replay::{naming, replay};
use crate::node::topics::{self, OutputTopics, type_name};

/// The CSV columns, one row per aircraft per cycle.
const CSV_HEADER: &str = "t_s,id,status,drag_ratio,cl,alpha_deg,roll_moment,height,dx,dy,dz,recommended_dy,\
                          recommended_dz,predicted_drag_ratio,message\n";

fn csv_rows(t: u64, out: &CycleOutput, csv: &mut String) {
    for w in &out.advice.wings {
        let _ = writeln!(
            csv,
            "{:.9},{},{},{},{},{},{},{},{},{},{},{},{},{},\"{}\"",
            t as f64 * 1e-9,
            w.id,
            WingAdvice::status_name(w.status),
            w.drag_ratio,
            w.cl,
            w.alpha_deg,
            w.roll_moment,
            w.height,
            w.dx,
            w.dy,
            w.dz,
            w.recommended_dy,
            w.recommended_dz,
            w.predicted_drag_ratio,
            w.message.replace('"', "'")
        );
    }
}

/// The CSV being written: into `FILE.partial`, renamed to `FILE` when the
/// replay is done.
struct Csv {
    path: PathBuf,
    partial: PathBuf,
    file: std::io::BufWriter<std::fs::File>,
    /// One cycle's rows, reused.
    rows: String,
}

impl Csv {
    /// Claims `FILE.partial` (refused if it exists: another replay may be
    /// writing it) and writes the header.
    fn create(path: &Path) -> Result<Self, CliError> {
        let mut partial = path.as_os_str().to_owned();
        partial.push(".partial");
        let partial = PathBuf::from(partial);
        let write = |source| CliError::Write {
            path: partial.display().to_string(),
            source,
        };
        if path.is_dir() {
            return Err(CliError::Write {
                path: path.display().to_string(),
                source: std::io::Error::new(std::io::ErrorKind::IsADirectory, "is a directory"),
            });
        }
        let f = std::fs::File::options()
            .write(true)
            .create_new(true)
            .open(&partial)
            .map_err(write)?;
        let mut file = std::io::BufWriter::new(f);
        file.write_all(CSV_HEADER.as_bytes()).map_err(write)?;
        Ok(Csv {
            path: path.to_owned(),
            partial,
            file,
            rows: String::new(),
        })
    }

    fn append(&mut self, t: u64, out: &CycleOutput) -> Result<(), BagError> {
        self.rows.clear();
        csv_rows(t, out, &mut self.rows);
        self.file.write_all(self.rows.as_bytes()).map_err(|e| BagError::Io {
            path: self.partial.clone(),
            source: std::io::Error::new(e.kind(), io_why(&e)),
        })
    }

    /// Flushes and moves the CSV into place.
    fn finish(self) -> Result<(), CliError> {
        let write = |source| CliError::Write {
            path: self.path.display().to_string(),
            source,
        };
        let f = self.file.into_inner().map_err(|e| write(e.into_error()))?;
        f.sync_all().map_err(write)?;
        std::fs::rename(&self.partial, &self.path).map_err(write)
    }

    fn abandon(self) {
        let _ = std::fs::remove_file(&self.partial);
    }
}

/// Writes one cycle's messages, and `/diagnostics` when `updater` says
/// they are due.
fn write_cycle(
    w: &mut BagWriter,
    (names, updater, config): (&OutputTopics, &mut Updater, &NodeConfig),
    t: u64,
    out: &CycleOutput,
) -> Result<(), BagError> {
    w.write(&names.advice, &type_name(topics::ADVICE), t, &out.advice)?;
    for (name, m) in names.drag_ratio.iter().zip(&out.drag_ratios) {
        w.write(name, &type_name(topics::FLOAT64), t, m)?;
    }
    for (name, m) in names.offset.iter().zip(&out.offsets) {
        w.write(name, &type_name(topics::VECTOR3_STAMPED), t, m)?;
    }
    for (name, m) in names.setpoint.iter().zip(&out.setpoints) {
        if let Some(m) = m {
            w.write(name, &type_name(topics::POSE), t, m)?;
        }
    }
    if let Some(d) = updater.due(&out.diagnostics, Time::from_nanos(t as i64), config) {
        w.write(&names.diagnostics, &type_name(topics::DIAGNOSTICS), t, &d)?;
    }
    if let Some(name) = &names.markers {
        w.write(name, &type_name(topics::MARKERS), t, &out.markers)?;
    }
    Ok(())
}

/// Runs the replay; returns the summary to print.
pub fn run(
    input: &Path,
    out: &Path,
    params: Option<&Path>,
    overrides: &[String],
    csv: Option<&Path>,
) -> Result<String, CliError> {
    let files: Vec<String> = params.iter().map(|f| f.display().to_string()).collect();
    let p = Parameters::load(&files, overrides, &format!("/{NODE_NAME}"))?;
    let config = p.config().map_err(LoadError::from)?;
    let settings = config
        .advice_settings()
        .map_err(|e| LoadError::from(ParamError::from(e)))?;
    topics::check(&config, &naming()).map_err(|e| CliError::Usage(e.to_string()))?;
    let mut bag = BagReader::open(input)?;
    let topics = OutputTopics::new(&config, &naming());
    let mut updater = Updater::new(&naming());
    let mut writer = BagWriter::create(out)?;
    let mut table = match csv.map(Csv::create).transpose() {
        Ok(t) => t,
        Err(e) => {
            writer.abandon();
            return Err(e);
        }
    };
    let bar = indicatif::ProgressBar::new(bag.declared_messages());
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} messages, {per_sec}, eta {eta}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let started = Instant::now();
    let result = replay(
        &mut bag,
        &config,
        &settings,
        |t, o| {
            if let Some(csv) = table.as_mut() {
                csv.append(t, o)?;
            }
            write_cycle(&mut writer, (&topics, &mut updater, &config), t, o)
        },
        |done| bar.set_position(done as u64),
    );
    bar.finish_and_clear();
    let seconds = started.elapsed().as_secs_f64();
    // The bag first (a failed replay abandons it), then the CSV, which is
    // abandoned unless the bag is in place.
    let written = match result {
        Ok(summary) => writer.finish().map(|w| (summary, w)),
        Err(e) => {
            writer.abandon();
            Err(e)
        }
    };
    let (summary, written) = match (written, table) {
        (Ok(w), Some(t)) => t.finish().map(|_| w)?,
        (Ok(w), None) => w,
        (Err(e), t) => {
            if let Some(t) = t {
                t.abandon();
            }
            return Err(CliError::Replay(e));
        }
    };
    let mut s = format!(
        "replayed {} messages ({} inputs, {} undecodable) into {} cycles in {:.3} s ({:.1} cycles/s): {}\n",
        summary.messages,
        summary.inputs,
        summary.undecodable,
        summary.cycles,
        seconds,
        summary.cycles as f64 / seconds.max(1e-9),
        written.display()
    );
    if summary.late > 0 {
        let _ = writeln!(
            s,
            "  {} messages were further out of log-time order than the reader's window, and were applied late",
            summary.late
        );
    }
    if summary.transforms_refused > 0 {
        let _ = writeln!(
            s,
            "  {} transforms of /tf and /tf_static were refused (a NaN, a loop, a frame given two parents)",
            summary.transforms_refused
        );
    }
    if !summary.no_pose.is_empty() {
        let _ = writeln!(
            s,
            "  the bag holds no pose of {}: {} every cycle",
            crate::bounded::echo(&summary.no_pose.join(", ")),
            if summary.no_pose.len() == 1 {
                "its row said no_data"
            } else {
                "their rows said no_data"
            }
        );
    }
    for (topic, why) in &summary.ignored {
        let _ = writeln!(s, "  ignored {topic}: {why}");
    }
    Ok(s)
}
