//! `formation-drag replay IN_BAG --out OUT_BAG [--params F] [--csv FILE]`:
//! a recorded bag through the node's cycle on bag time, the advice written
//! to a new MCAP bag (and optionally CSV).

use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

use super::CliError;
use crate::bag::writer::BagWriter;
use crate::bag::{BagError, BagReader};
use crate::node::cycle::{CycleOutput, NODE_NAME};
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
            w.status,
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

/// Writes one cycle's messages.
fn write_cycle(w: &mut BagWriter, names: &OutputTopics, t: u64, out: &CycleOutput) -> Result<(), BagError> {
    w.write(&names.advice, &type_name(topics::ADVICE), t, &out.advice)?;
    for (name, m) in names.drag_ratio.iter().zip(&out.drag_ratios) {
        w.write(name, &type_name(topics::FLOAT64), t, m)?;
    }
    for (name, m) in names.offset.iter().zip(&out.offsets) {
        w.write(name, &type_name(topics::VECTOR3_STAMPED), t, m)?;
    }
    w.write(&names.diagnostics, &type_name(topics::DIAGNOSTICS), t, &out.diagnostics)?;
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
        .advice
        .settings()
        .map_err(|e| LoadError::from(ParamError::from(e)))?;
    let mut bag = BagReader::open(input)?;
    let topics = OutputTopics::new(&config, &naming());
    let mut writer = BagWriter::create(out)?;
    let mut table = csv.map(|_| CSV_HEADER.to_string());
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
                csv_rows(t, o, csv);
            }
            write_cycle(&mut writer, &topics, t, o)
        },
        |done| bar.set_position(done as u64),
    );
    bar.finish_and_clear();
    let summary = match result {
        Ok(s) => s,
        Err(e) => {
            writer.abandon();
            return Err(CliError::Replay(e));
        }
    };
    let seconds = started.elapsed().as_secs_f64();
    let written = writer.finish().map_err(CliError::Replay)?;
    if let (Some(path), Some(text)) = (csv, table) {
        std::fs::write(path, text).map_err(|source| CliError::Write {
            path: path.display().to_string(),
            source,
        })?;
    }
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
    for (topic, why) in &summary.ignored {
        let _ = writeln!(s, "  ignored {topic}: {why}");
    }
    Ok(s)
}
