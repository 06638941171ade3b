//! The ROS 2 command line, which ros2-client does not parse: everything
//! between `--ros-args` and `--` (or the end), as rcl reads it.
//!
//! - `--params-file F`, `-p`/`--param name:=value`
//! - `-r`/`--remap from:=to`, with `__ns:=/ns` and `__node:=name`
//!   (`__name` too), optionally prefixed `node:` to target one node
//! - `-e`/`--enclave /path`: the SROS2 enclave (`super::security`)
//! - `--log-level LEVEL` (every logger's) and `--log-level NAME:=LEVEL`
//!   (one logger's), as rcl takes them: [`LogLevels`], which
//!   [`super::logging`] applies
//! - `--log-config-file`, `--log-file-name` and the log switches are
//!   accepted and ignored (this node logs with `tracing` to stderr and
//!   `/rosout`).

/// A command line that cannot be used.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum ArgsError {
    /// A flag (the field) that takes a value came last, without one.
    #[error("`{0}` needs a value")]
    Missing(String),
    /// An argument after `--ros-args` (the field) that is not one rcl reads.
    #[error("unknown ROS argument `{0}`")]
    Unknown(String),
    /// A remap rule (the field) that is not `from:=to`, or has an empty side.
    #[error("cannot parse remap `{0}`: expected from:=to")]
    Remap(String),
    /// A namespace or node name (the first field) that is not valid as the
    /// second field says (`namespace`, `node name`).
    #[error("`{0}` is not a valid {1}")]
    Name(String, &'static str),
    /// A `--log-level` value (the field) that is neither `LEVEL` nor
    /// `LOGGER:=LEVEL` with a known level.
    #[error("`--log-level {0}`: expected LEVEL or LOGGER:=LEVEL, a level being debug, info, warn, error or fatal")]
    LogLevel(String),
    /// A remap whose `from` or `to` is not a valid topic name.
    #[error(
        "remap `{rule}`: `{name}` is not a valid topic name (tokens of letters, digits and _, not starting with a digit, joined by /)"
    )]
    RemapName {
        /// The remap rule, as given.
        rule: String,
        /// Its side that is not a valid topic name.
        name: String,
    },
    /// A ROS argument (the field) given before `--ros-args`.
    #[error("`{0}` is a ROS argument: give it after `--ros-args` (as in `--ros-args {0} ...`)")]
    BeforeRosArgs(String),
    /// An argument before `--ros-args` (the field) that the node does not take.
    #[error("unexpected argument `{0}` (the node takes only ROS arguments, after `--ros-args`; see --help)")]
    Unexpected(String),
}

/// What the node's own arguments (those before `--ros-args`) ask for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NodeCommand {
    /// Run the node.
    Run,
    /// Print the usage and exit (`-h`, `--help`).
    Help,
}

/// The node's usage, for `--help`.
pub const NODE_USAGE: &str = "\
formation_drag_node: tells the aircraft of a formation where to fly to cut induced drag.

usage: formation_drag_node [--help] [--ros-args [ROS ARGUMENTS]...]

ROS arguments, as rcl takes them:
  --params-file FILE         a parameters file (node names mapping to ros__parameters),
                             e.g. config/formation_drag.yaml
  -p, --param NAME:=VALUE    one parameter (`ros2 param list` names them all)
  -r, --remap FROM:=TO       a topic remap; __ns:=/NS and __node:=NAME move and rename the node
  -e, --enclave PATH         the SROS2 enclave (with ROS_SECURITY_ENABLE=true)
  --log-level [LOGGER:=]LEVEL   debug, info, warn, error or fatal

Environment: ROS_DOMAIN_ID, ROS_SECURITY_ENABLE, ROS_SECURITY_KEYSTORE, ROS_SECURITY_STRATEGY,
ROS_LOCALHOST_ONLY, RUST_LOG.
";

impl NodeCommand {
    /// Reads the node's own arguments ([`RosArgs::rest`]): `--help`, or
    /// nothing. A ROS argument before `--ros-args`, or anything else, is
    /// refused: run on the defaults, it would look like a run on the
    /// file or the values the user meant.
    pub fn from_rest(rest: &[String]) -> Result<Self, ArgsError> {
        if rest.iter().any(|a| a == "-h" || a == "--help") {
            return Ok(NodeCommand::Help);
        }
        match rest.first() {
            None => Ok(NodeCommand::Run),
            // A ROS argument written before `--ros-args` (rcl would take it
            // as the program's own and ignore it).
            Some(a) if flag(a).is_some() => Err(ArgsError::BeforeRosArgs(a.clone())),
            Some(a) => Err(ArgsError::Unexpected(a.clone())),
        }
    }
}

/// What the ROS arguments say.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RosArgs {
    /// `--params-file` files, in order.
    pub params_files: Vec<String>,
    /// `name:=value`, in order.
    pub overrides: Vec<String>,
    /// The node's namespace, from `__ns:=`.
    pub namespace: Option<String>,
    /// The node's name, from `__node:=` (or `__name:=`).
    pub node_name: Option<String>,
    /// Topic remaps, `(from, to)`, in order.
    pub remaps: Vec<(String, String)>,
    /// The SROS2 enclave, checked when security is on.
    pub enclave: Option<String>,
    /// `--log-level`.
    pub log_levels: LogLevels,
    /// The arguments that are not ROS's.
    pub rest: Vec<String>,
}

/// rcl's log severities (rcutils's names, any case).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LogLevel {
    /// Debug messages and up.
    Debug,
    /// Info messages and up.
    Info,
    /// Warnings and up.
    Warn,
    /// Errors and up.
    Error,
    /// Fatal errors only.
    Fatal,
}

impl std::str::FromStr for LogLevel {
    type Err = ();

    fn from_str(s: &str) -> Result<Self, ()> {
        Ok(match s.to_ascii_lowercase().as_str() {
            "debug" => LogLevel::Debug,
            "info" => LogLevel::Info,
            "warn" | "warning" => LogLevel::Warn,
            "error" => LogLevel::Error,
            "fatal" => LogLevel::Fatal,
            _ => return Err(()),
        })
    }
}

/// What `--log-level` said: the default level of every logger (the last
/// given), and levels of single loggers, in order (a later one for the
/// same logger wins).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LogLevels {
    /// Every logger's level: the last `--log-level LEVEL`.
    pub default: Option<LogLevel>,
    /// Single loggers' levels, `(name, level)`, in order given.
    pub loggers: Vec<(String, LogLevel)>,
}

impl LogLevels {
    /// Reads one `--log-level` value: `LEVEL` or `NAME:=LEVEL`, the name
    /// of `.`-separated tokens as rcl's logger names are.
    fn add(&mut self, value: &str) -> Result<(), ArgsError> {
        let bad = || ArgsError::LogLevel(value.into());
        match value.split_once(":=") {
            None => self.default = Some(value.parse().map_err(|_| bad())?),
            Some((name, level)) => {
                if !name.split('.').all(valid_token) {
                    return Err(bad());
                }
                self.loggers.push((name.into(), level.parse().map_err(|_| bad())?));
            }
        }
        Ok(())
    }
}

/// What a ROS argument is.
#[derive(Clone, Copy)]
enum Flag {
    ParamsFile,
    Param,
    Enclave,
    LogLevel,
    Remap,
    /// Accepted with its value, and ignored.
    IgnoredValue,
    /// Accepted, and ignored.
    Ignored,
}

/// Every ROS argument rcl reads, and what it is here: the parser's table,
/// and what the node refuses when it comes before `--ros-args`.
const FLAGS: [(&str, Flag); 16] = [
    ("--params-file", Flag::ParamsFile),
    ("-p", Flag::Param),
    ("--param", Flag::Param),
    ("-e", Flag::Enclave),
    ("--enclave", Flag::Enclave),
    ("--log-level", Flag::LogLevel),
    ("-r", Flag::Remap),
    ("--remap", Flag::Remap),
    ("--log-config-file", Flag::IgnoredValue),
    ("--log-file-name", Flag::IgnoredValue),
    ("--enable-rosout-logs", Flag::Ignored),
    ("--disable-rosout-logs", Flag::Ignored),
    ("--enable-stdout-logs", Flag::Ignored),
    ("--disable-stdout-logs", Flag::Ignored),
    ("--enable-external-lib-logs", Flag::Ignored),
    ("--disable-external-lib-logs", Flag::Ignored),
];

/// What the argument `a` is, if it is a ROS argument.
fn flag(a: &str) -> Option<Flag> {
    FLAGS.iter().find(|(f, _)| *f == a).map(|(_, k)| *k)
}

impl RosArgs {
    /// Parses the arguments after the program name; `node` is the node's
    /// default name, for `node:`-targeted remaps.
    pub fn parse<I: IntoIterator<Item = String>>(args: I, node: &str) -> Result<Self, ArgsError> {
        let mut out = RosArgs::default();
        let mut it = args.into_iter();
        let mut in_ros = false;
        while let Some(a) = it.next() {
            if a == "--ros-args" {
                in_ros = true;
                continue;
            }
            if !in_ros {
                out.rest.push(a);
                continue;
            }
            if a == "--" {
                in_ros = false;
                continue;
            }
            let mut value = |flag: &str| it.next().ok_or_else(|| ArgsError::Missing(flag.into()));
            match flag(&a) {
                Some(Flag::ParamsFile) => out.params_files.push(value(&a)?),
                Some(Flag::Param) => out.overrides.push(value(&a)?),
                Some(Flag::Enclave) => out.enclave = Some(value(&a)?),
                Some(Flag::LogLevel) => {
                    let level = value(&a)?;
                    out.log_levels.add(&level)?;
                }
                Some(Flag::Remap) => {
                    let rule = value(&a)?;
                    out.remap(&rule, node)?;
                }
                Some(Flag::IgnoredValue) => {
                    value(&a)?;
                }
                Some(Flag::Ignored) => {}
                None => return Err(ArgsError::Unknown(a)),
            }
        }
        if let Some(ns) = &out.namespace
            && !valid_namespace(ns)
        {
            return Err(ArgsError::Name(ns.clone(), "namespace"));
        }
        if let Some(n) = &out.node_name
            && !valid_token(n)
        {
            return Err(ArgsError::Name(n.clone(), "node name"));
        }
        Ok(out)
    }

    fn remap(&mut self, rule: &str, node: &str) -> Result<(), ArgsError> {
        let (from, to) = rule.split_once(":=").ok_or_else(|| ArgsError::Remap(rule.into()))?;
        // `node:from:=to` applies to the node of that name only.
        let from = match from.split_once(':') {
            Some((target, f)) if target == node || Some(target) == self.node_name.as_deref() => f,
            Some(_) => return Ok(()),
            None => from,
        };
        if from.is_empty() || to.is_empty() {
            return Err(ArgsError::Remap(rule.into()));
        }
        match from {
            "__ns" => self.namespace = Some(to.into()),
            "__node" | "__name" => self.node_name = Some(to.into()),
            _ => {
                // rcl refuses a rule with an invalid name as it parses it.
                if let Some(name) = [from, to].into_iter().find(|n| !valid_topic(n)) {
                    return Err(ArgsError::RemapName {
                        rule: rule.into(),
                        name: name.into(),
                    });
                }
                self.remaps.push((from.into(), to.into()))
            }
        }
        Ok(())
    }
}

/// A ROS name token: a letter or `_`, then letters, digits, `_`.
pub(crate) fn valid_token(s: &str) -> bool {
    let mut c = s.chars();
    matches!(c.next(), Some(ch) if ch.is_ascii_alphabetic() || ch == '_')
        && c.all(|ch| ch.is_ascii_alphanumeric() || ch == '_')
}

/// A topic name as a remap may give it: absolute (`/a/b`), relative
/// (`a/b`) or private (`~/a`, `~`), of tokens joined by `/`.
fn valid_topic(name: &str) -> bool {
    let body = match name.strip_prefix('~') {
        Some("") => return true,
        Some(rest) => match rest.strip_prefix('/') {
            Some(r) => r,
            None => return false,
        },
        None => name.strip_prefix('/').unwrap_or(name),
    };
    !body.is_empty() && body.split('/').all(valid_token)
}

fn valid_namespace(ns: &str) -> bool {
    ns == "/" || (ns.starts_with('/') && !ns.ends_with('/') && ns[1..].split('/').all(valid_token))
}

/// The fully qualified name of topic `name` for the node `node` in
/// namespace `ns`: absolute names stay, `~/x` is under the node, the rest
/// under the namespace.
pub fn expand(name: &str, ns: &str, node: &str) -> String {
    let base = if ns == "/" { String::new() } else { ns.to_owned() };
    if name.starts_with('/') {
        name.to_owned()
    } else if let Some(rest) = name.strip_prefix("~/") {
        format!("{base}/{node}/{rest}")
    } else if name == "~" {
        format!("{base}/{node}")
    } else {
        format!("{base}/{name}")
    }
}

/// Topic naming for one node: its namespace, name and remaps.
#[derive(Clone, Debug, PartialEq)]
pub struct Naming {
    /// The node's namespace, `/` when none is given.
    pub namespace: String,
    /// The node's name, the default unless remapped.
    pub node: String,
    remaps: Vec<(String, String)>,
}

impl Naming {
    /// The naming of a node named `default_node` unless `args` rename it.
    pub fn new(args: &RosArgs, default_node: &str) -> Self {
        Naming {
            namespace: args.namespace.clone().unwrap_or_else(|| "/".into()),
            node: args.node_name.clone().unwrap_or_else(|| default_node.into()),
            remaps: args.remaps.clone(),
        }
    }

    /// `/ns/node`.
    pub fn fqn(&self) -> String {
        expand("~", &self.namespace, &self.node)
    }

    /// The node's logger name as rcl forms it: `ns.node` (`/ns/node`
    /// without its leading `/`, `.` for the others).
    pub fn logger(&self) -> String {
        self.fqn().trim_start_matches('/').replace('/', ".")
    }

    /// The topic `name` resolves to: expanded, then the first remap whose
    /// expanded `from` equals it, applied.
    pub fn resolve(&self, name: &str) -> String {
        match self.remap_of(name) {
            Some((_, to)) => expand(to, &self.namespace, &self.node),
            None => expand(name, &self.namespace, &self.node),
        }
    }

    /// The remap `(from, to)` that applies to `name`, if one does.
    pub fn remap_of(&self, name: &str) -> Option<&(String, String)> {
        let full = expand(name, &self.namespace, &self.node);
        self.remaps
            .iter()
            .find(|(from, _)| expand(from, &self.namespace, &self.node) == full)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(s: &str) -> Result<RosArgs, ArgsError> {
        RosArgs::parse(s.split_whitespace().map(String::from), "formation_drag_node")
    }

    #[test]
    fn reads_what_rcl_reads() {
        let a = parse(
            "--rate 3 --ros-args --params-file f.yaml -p rate_hz:=10 -r __ns:=/sq -r __node:=fd \
             -r lead/pose:=/mocap/lead -r other:x:=y --log-level debug -e /fd/node -- tail",
        )
        .unwrap();
        assert_eq!(a.params_files, ["f.yaml"]);
        assert_eq!(a.overrides, ["rate_hz:=10"]);
        assert_eq!(a.namespace.as_deref(), Some("/sq"));
        assert_eq!(a.node_name.as_deref(), Some("fd"));
        assert_eq!(a.remaps, [("lead/pose".to_string(), "/mocap/lead".to_string())]);
        assert_eq!(a.enclave.as_deref(), Some("/fd/node"));
        assert_eq!(a.log_levels.default, Some(LogLevel::Debug));
        assert_eq!(a.rest, ["--rate", "3", "tail"]);
        let n = Naming::new(&a, "formation_drag_node");
        assert_eq!(n.fqn(), "/sq/fd");
        assert_eq!(n.resolve("lead/pose"), "/mocap/lead");
        assert_eq!(n.resolve("left1/pose"), "/sq/left1/pose");
        assert_eq!(n.resolve("/diagnostics"), "/diagnostics");
        assert_eq!(n.resolve("~/status"), "/sq/fd/status");
        assert_eq!(n.logger(), "sq.fd");
        assert_eq!(
            Naming::new(&RosArgs::default(), "formation_drag_node").logger(),
            "formation_drag_node"
        );
    }

    #[test]
    fn log_levels_as_rcl_takes_them() {
        let a = parse(
            "--ros-args --log-level WARN --log-level formation_drag_node:=debug --log-level rcl.logging:=Error \
             --log-level info",
        )
        .unwrap();
        assert_eq!(a.log_levels.default, Some(LogLevel::Info));
        assert_eq!(
            a.log_levels.loggers,
            [
                ("formation_drag_node".to_string(), LogLevel::Debug),
                ("rcl.logging".to_string(), LogLevel::Error)
            ]
        );
        for bad in ["verbose", "node:=loud", ":=debug", "a..b:=info", "x:="] {
            assert_eq!(
                parse(&format!("--ros-args --log-level {bad}")),
                Err(ArgsError::LogLevel(bad.into())),
                "{bad}"
            );
        }
        assert_eq!(
            parse("--ros-args --log-level"),
            Err(ArgsError::Missing("--log-level".into()))
        );
    }

    #[test]
    fn refuses_what_it_cannot_read() {
        assert_eq!(parse("--ros-args -p"), Err(ArgsError::Missing("-p".into())));
        assert_eq!(parse("--ros-args --bogus"), Err(ArgsError::Unknown("--bogus".into())));
        assert_eq!(parse("--ros-args -r nothing"), Err(ArgsError::Remap("nothing".into())));
        assert!(matches!(parse("--ros-args -r __ns:=bad"), Err(ArgsError::Name(..))));
        assert!(matches!(parse("--ros-args -r __node:=9x"), Err(ArgsError::Name(..))));
    }

    #[test]
    fn the_node_takes_help_and_refuses_its_other_own_arguments() {
        let rest = |s: &str| NodeCommand::from_rest(&parse(s).unwrap().rest);
        assert_eq!(rest("--ros-args -p rate_hz:=5"), Ok(NodeCommand::Run));
        assert_eq!(rest("--help"), Ok(NodeCommand::Help));
        assert_eq!(rest("-h --ros-args -p rate_hz:=5"), Ok(NodeCommand::Help));
        assert_eq!(
            rest("--params-file config/formation_drag.yaml"),
            Err(ArgsError::BeforeRosArgs("--params-file".into()))
        );
        assert_eq!(rest("-p rate_hz:=5"), Err(ArgsError::BeforeRosArgs("-p".into())));
        assert_eq!(rest("--rate 3"), Err(ArgsError::Unexpected("--rate".into())));
        let e = rest("--params-file f.yaml").unwrap_err().to_string();
        assert!(e.contains("after `--ros-args`"), "{e}");
    }

    /// A remap to a name no topic can have is refused naming the rule (it
    /// once failed only at the DDS topic, as `BadChar(' ')`, naming
    /// neither); so is one from such a name.
    #[test]
    fn invalid_remap_names_name_the_remap() {
        let args = |rule: &str| RosArgs::parse(["--ros-args", "-r", rule].map(String::from), "formation_drag_node");
        let e = args("lead/pose:=/mocap/le ad").unwrap_err();
        assert_eq!(
            e,
            ArgsError::RemapName {
                rule: "lead/pose:=/mocap/le ad".into(),
                name: "/mocap/le ad".into()
            }
        );
        assert!(e.to_string().starts_with("remap `lead/pose:=/mocap/le ad`"), "{e}");
        for bad in ["a//b:=c", "a:=9b", "a:=b/", "x:=~x", "a:=/"] {
            assert!(matches!(args(bad), Err(ArgsError::RemapName { .. })), "{bad}");
        }
        for good in ["a:=~/b", "~/a:=/b/c", "_a:=b_1/c"] {
            assert!(args(good).is_ok(), "{good}");
        }
    }
}
