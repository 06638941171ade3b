//! The node's parameters as ROS sees them: a flat map from dotted names
//! (`advice.trust_radius`, `aircraft.left1.span`) to typed values, read from
//! a `--params-file` in the `ros__parameters` layout, overridden by
//! `-p name:=value`, served to `ros2 param`, and assembled into a
//! [`NodeConfig`] by [`Parameters::config`].
//!
//! Every parameter is declared with the type of its default and a
//! descriptor ([`descriptor`]): its config field's doc comment, its range
//! where bounded, and `read_only` where the node refuses changes. Files and
//! `-p` may give an integer for a double (as YAML writes `20` for `20.0`);
//! any other type change is an error naming the parameter.
//!
//! A file's keys for this node by name (`formation_drag_node`, `/ns/node`)
//! must all be parameters of it: an unknown one is a typo, refused. Keys
//! under a wildcard (`/**`, `/ns/*`) are shared with other nodes, as one
//! file for a whole launch is: those this node does not declare are left
//! to the others, with one warning per file, as rcl ignores overrides no
//! one declares.

use std::collections::BTreeMap;

use ros2_client::ParameterValue;
use ros2_client::parameters::{NumericRange, ParameterDescriptor};
use serde_json::{Map, Number, Value as Json};
use serde_norway::Value as Yaml;

use super::config::{self, ConfigError, NodeConfig, Range};

/// A parameters file that cannot be read, or parameters that cannot be
/// loaded.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    /// The file could not be read.
    #[error("cannot read the parameters file {path}: {source}")]
    Read {
        /// The file as given.
        path: String,
        /// Why.
        source: std::io::Error,
    },
    /// A file, an override or the configuration they make is refused.
    #[error(transparent)]
    Params(#[from] ParamError),
}

/// Parameters that cannot be loaded.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum ParamError {
    /// A parameters file does not parse, or is not in the
    /// `ros__parameters` layout.
    #[error("cannot parse the parameters file {path}: {why}")]
    File {
        /// The file as given.
        path: String,
        /// What is wrong with it.
        why: String,
    },
    /// A parameter (the field) the node does not declare.
    #[error("unknown parameter `{0}`")]
    Unknown(String),
    /// A value of another type than the parameter's.
    #[error("parameter `{name}` must be {expected}, got {got}")]
    Type {
        /// The parameter's dotted name.
        name: String,
        /// Its type, in words (`a double`).
        expected: String,
        /// The value given: its type and, cut to 64 characters, the value.
        got: String,
    },
    /// A `-p` argument (the field) that is not `name:=value`.
    #[error("cannot parse `-p {0}`: expected name:=value")]
    Override(String),
    /// A value that does not parse as YAML, or is longer than the node
    /// takes.
    #[error("parameter `{name}`: cannot read the value `{text}`: {why}")]
    Value {
        /// The parameter's dotted name.
        name: String,
        /// The value, cut to 64 characters (or its size, when too long).
        text: String,
        /// Why it cannot be read.
        why: String,
    },
    /// The configuration the parameters make is invalid.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// A run-time change of a read-only parameter (the field).
    #[error("parameter `{0}` cannot change while the node runs: restart it with the new value")]
    ReadOnly(String),
}

/// The flat parameter map.
#[derive(Clone, Debug, PartialEq)]
pub struct Parameters {
    values: BTreeMap<String, ParameterValue>,
}

/// What `ros2 param describe` shows of the parameter `name` (declared as
/// `value`): [`config::description`], [`config::range`] and whether it is read-only
/// ([`config::is_fixed`]).
pub fn descriptor(name: &str, value: &ParameterValue) -> ParameterDescriptor {
    let range = match config::range(name) {
        Some(Range::Float([from_value, to_value])) => NumericRange::FloatingPointRange {
            from_value,
            to_value,
            step: 0.0,
        },
        Some(Range::Integer([from_value, to_value])) => NumericRange::IntegerRange {
            from_value,
            to_value,
            step: 0,
        },
        None => NumericRange::NotSpecified,
    };
    ParameterDescriptor {
        description: config::description(name).unwrap_or_default(),
        read_only: config::is_fixed(name),
        range,
        ..ParameterDescriptor::from_value(name, value)
    }
}

/// Whether a parameters-file key is shared with other nodes (its last
/// token a wildcard: `/**`, `/*`, `/ns/*`) rather than naming one.
fn shared_key(pattern: &str) -> bool {
    matches!(pattern.rsplit('/').next(), Some("*" | "**"))
}

/// The longest string and the most array elements a parameter may take:
/// ids, frames and topic names are short, and a reply must fit a sample.
const MAX_STRING: usize = 1024;
const MAX_ELEMENTS: usize = 1024;

/// At most the first 64 characters of `text`, marked when cut: what an
/// error echoes of a value.
fn prefix(text: &str) -> String {
    match text.char_indices().nth(64) {
        Some((at, _)) => format!("{}… ({} bytes)", &text[..at], text.len()),
        None => text.to_owned(),
    }
}

/// Refuses a string or array longer than the node takes.
fn bounded(name: &str, v: &ParameterValue) -> Result<(), ParamError> {
    use ParameterValue as P;
    let (size, limit, unit) = match v {
        P::String(s) => (s.len(), MAX_STRING, "bytes"),
        P::StringArray(a) => match a.iter().map(String::len).max() {
            Some(l) if l > MAX_STRING => (l, MAX_STRING, "bytes"),
            _ => (a.len(), MAX_ELEMENTS, "elements"),
        },
        P::BooleanArray(a) => (a.len(), MAX_ELEMENTS, "elements"),
        P::IntegerArray(a) => (a.len(), MAX_ELEMENTS, "elements"),
        P::DoubleArray(a) => (a.len(), MAX_ELEMENTS, "elements"),
        P::ByteArray(a) => (a.len(), MAX_ELEMENTS, "elements"),
        _ => return Ok(()),
    };
    if size > limit {
        return Err(ParamError::Value {
            name: name.into(),
            text: format!("of {size} {unit}"),
            why: format!("over the {limit} {unit} allowed"),
        });
    }
    Ok(())
}

fn type_name(v: &ParameterValue) -> &'static str {
    match v {
        ParameterValue::NotSet => "not set",
        ParameterValue::Boolean(_) => "a bool",
        ParameterValue::Integer(_) => "an integer",
        ParameterValue::Double(_) => "a double",
        ParameterValue::String(_) => "a string",
        ParameterValue::ByteArray(_) => "a byte array",
        ParameterValue::BooleanArray(_) => "a bool array",
        ParameterValue::IntegerArray(_) => "an integer array",
        ParameterValue::DoubleArray(_) => "a double array",
        ParameterValue::StringArray(_) => "a string array",
    }
}

/// `value` as the type of `declared`, where an integer may stand for a
/// double and an empty array for any array.
fn coerce(name: &str, declared: &ParameterValue, value: ParameterValue) -> Result<ParameterValue, ParamError> {
    use ParameterValue as P;
    bounded(name, &value)?;
    let v = match (declared, value) {
        (P::Double(_), P::Integer(i)) => P::Double(i as f64),
        (P::DoubleArray(_), P::IntegerArray(a)) => P::DoubleArray(a.into_iter().map(|i| i as f64).collect()),
        (P::DoubleArray(_), P::StringArray(a)) if a.is_empty() => P::DoubleArray(vec![]),
        (P::IntegerArray(_), P::StringArray(a)) if a.is_empty() => P::IntegerArray(vec![]),
        (d, v) if std::mem::discriminant(d) == std::mem::discriminant(&v) => v,
        (d, v) => {
            return Err(ParamError::Type {
                name: name.into(),
                expected: type_name(d).into(),
                got: format!("{} ({})", type_name(&v), prefix(&format!("{v:?}"))),
            });
        }
    };
    Ok(v)
}

/// A YAML value as a parameter value: scalars, and sequences of one
/// scalar type (integers and doubles mixed make a double array).
fn from_yaml(name: &str, y: &Yaml) -> Result<ParameterValue, ParamError> {
    use ParameterValue as P;
    let unsupported = || ParamError::Type {
        name: name.into(),
        expected: "a bool, number, string or an array of one of them".into(),
        got: prefix(&format!("{y:?}")),
    };
    Ok(match y {
        Yaml::Bool(b) => P::Boolean(*b),
        Yaml::Number(n) if n.is_i64() => P::Integer(n.as_i64().ok_or_else(unsupported)?),
        Yaml::Number(n) => P::Double(n.as_f64().ok_or_else(unsupported)?),
        Yaml::String(s) => P::String(s.clone()),
        Yaml::Sequence(items) => {
            let scalars: Vec<P> = items.iter().map(|i| from_yaml(name, i)).collect::<Result<_, _>>()?;
            if scalars.iter().all(|s| matches!(s, P::Boolean(_))) && !scalars.is_empty() {
                P::BooleanArray(scalars.iter().map(|s| matches!(s, P::Boolean(true))).collect())
            } else if scalars.iter().all(|s| matches!(s, P::Integer(_))) && !scalars.is_empty() {
                P::IntegerArray(
                    scalars
                        .iter()
                        .filter_map(|s| if let P::Integer(i) = s { Some(*i) } else { None })
                        .collect(),
                )
            } else if scalars.iter().all(|s| matches!(s, P::Integer(_) | P::Double(_))) && !scalars.is_empty() {
                P::DoubleArray(
                    scalars
                        .iter()
                        .filter_map(|s| match s {
                            P::Integer(i) => Some(*i as f64),
                            P::Double(d) => Some(*d),
                            _ => None,
                        })
                        .collect(),
                )
            } else if scalars.iter().all(|s| matches!(s, P::String(_))) {
                P::StringArray(
                    scalars
                        .into_iter()
                        .filter_map(|s| if let P::String(t) = s { Some(t) } else { None })
                        .collect(),
                )
            } else {
                return Err(unsupported());
            }
        }
        _ => return Err(unsupported()),
    })
}

/// A JSON leaf (from the typed defaults) as a parameter value.
fn from_json(v: &Json) -> Option<ParameterValue> {
    use ParameterValue as P;
    Some(match v {
        Json::Bool(b) => P::Boolean(*b),
        Json::Number(n) if n.is_f64() => P::Double(n.as_f64()?),
        Json::Number(n) => P::Integer(n.as_i64()?),
        Json::String(s) => P::String(s.clone()),
        Json::Array(a) if a.iter().all(Json::is_string) => {
            P::StringArray(a.iter().filter_map(|s| s.as_str().map(String::from)).collect())
        }
        Json::Array(a) => P::DoubleArray(a.iter().filter_map(Json::as_f64).collect()),
        _ => return None,
    })
}

fn to_json(v: &ParameterValue) -> Json {
    use ParameterValue as P;
    let num = |d: f64| Number::from_f64(d).map_or(Json::Null, Json::Number);
    match v {
        P::NotSet => Json::Null,
        P::Boolean(b) => Json::Bool(*b),
        P::Integer(i) => Json::Number((*i).into()),
        P::Double(d) => num(*d),
        P::String(s) => Json::String(s.clone()),
        P::ByteArray(a) => Json::Array(a.iter().map(|b| Json::Number((*b).into())).collect()),
        P::BooleanArray(a) => Json::Array(a.iter().map(|b| Json::Bool(*b)).collect()),
        P::IntegerArray(a) => Json::Array(a.iter().map(|i| Json::Number((*i).into())).collect()),
        P::DoubleArray(a) => Json::Array(a.iter().map(|d| num(*d)).collect()),
        P::StringArray(a) => Json::Array(a.iter().map(|s| Json::String(s.clone())).collect()),
    }
}

/// Appends the leaves of `v` under `prefix` to `out`.
fn flatten(prefix: &str, v: &Json, out: &mut BTreeMap<String, ParameterValue>) {
    match v {
        Json::Object(m) => {
            for (k, v) in m {
                let name = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                flatten(&name, v, out);
            }
        }
        leaf => {
            if let Some(p) = from_json(leaf) {
                out.insert(prefix.to_owned(), p);
            }
        }
    }
}

/// Appends the leaves of a `ros__parameters` mapping under `prefix`.
fn flatten_yaml(prefix: &str, y: &Yaml, out: &mut Vec<(String, Yaml)>) {
    match y {
        Yaml::Mapping(m) => {
            for (k, v) in m {
                let key = match k {
                    Yaml::String(s) => s.clone(),
                    other => format!("{other:?}"),
                };
                let name = if prefix.is_empty() {
                    key
                } else {
                    format!("{prefix}.{key}")
                };
                flatten_yaml(&name, v, out);
            }
        }
        leaf => out.push((prefix.to_owned(), leaf.clone())),
    }
}

/// Whether a parameters-file key (`/**`, `node`, `/ns/node`, `/*/node`,
/// `/**/node`) names the node `fqn` (`/ns/node`).
pub fn node_matches(pattern: &str, fqn: &str) -> bool {
    fn go(p: &[&str], n: &[&str]) -> bool {
        match (p.first(), n.first()) {
            (None, None) => true,
            (Some(&"**"), _) => go(&p[1..], n) || (!n.is_empty() && go(p, &n[1..])),
            (Some(&"*"), Some(_)) => go(&p[1..], &n[1..]),
            (Some(a), Some(b)) if a == b => go(&p[1..], &n[1..]),
            _ => false,
        }
    }
    let tokens = |s: &str| {
        s.split('/')
            .filter(|t| !t.is_empty())
            .map(String::from)
            .collect::<Vec<_>>()
    };
    let (p, n) = (tokens(pattern), tokens(fqn));
    let p: Vec<&str> = p.iter().map(String::as_str).collect();
    let n: Vec<&str> = n.iter().map(String::as_str).collect();
    // A bare node name matches the node in any namespace.
    if !pattern.starts_with('/') && p.len() == 1 {
        return n.last() == p.first();
    }
    go(&p, &n)
}

impl Default for Parameters {
    fn default() -> Self {
        Parameters::from_config(&NodeConfig::default())
    }
}

impl Parameters {
    /// The parameters of a typed configuration, with `aircraft.<id>.*`
    /// spelled out for every aircraft.
    pub fn from_config(config: &NodeConfig) -> Self {
        let json = serde_json::to_value(config).unwrap_or(Json::Null);
        let mut values = BTreeMap::new();
        flatten("", &json, &mut values);
        let mut p = Parameters { values };
        p.spell_out_aircraft();
        p
    }

    /// Declares `aircraft.<id>.*` for every listed id from `wing.*` where
    /// not given.
    fn spell_out_aircraft(&mut self) {
        let ids = match self.values.get("aircraft_ids") {
            Some(ParameterValue::StringArray(ids)) => ids.clone(),
            _ => vec![],
        };
        let template: Vec<(String, ParameterValue)> = self
            .values
            .iter()
            .filter_map(|(k, v)| k.strip_prefix("wing.").map(|key| (key.to_owned(), v.clone())))
            .collect();
        for id in ids {
            for (key, v) in &template {
                self.values
                    .entry(format!("aircraft.{id}.{key}"))
                    .or_insert_with(|| v.clone());
            }
        }
    }

    /// The parameters of the node `fqn` from `files` in order, then the
    /// `-p` `overrides`, as rcl loads them (the node and the replay both).
    pub fn load(files: &[impl AsRef<str>], overrides: &[String], fqn: &str) -> Result<Self, LoadError> {
        let mut params = Parameters::default();
        for path in files {
            let path = path.as_ref();
            let text = crate::bounded::read_text(std::path::Path::new(path)).map_err(|source| LoadError::Read {
                path: path.to_owned(),
                source,
            })?;
            params.load_file(path, &text, fqn)?;
        }
        for o in overrides {
            params.apply_override(o)?;
        }
        Ok(params)
    }

    /// Reads a parameters file for the node `fqn`: every top-level key
    /// that matches it, in file order, later keys winning. Returns the
    /// names under shared keys that this node does not declare, ignored.
    pub fn load_file(&mut self, path: &str, text: &str, fqn: &str) -> Result<Vec<String>, ParamError> {
        let file_err = |why: String| ParamError::File { path: path.into(), why };
        formation_drag::scene::check_yaml_depth(text).map_err(file_err)?;
        let doc: Yaml = serde_norway::from_str(text).map_err(|e| file_err(e.to_string()))?;
        let Yaml::Mapping(nodes) = doc else {
            return Err(file_err(
                "the top level must map node names to `ros__parameters`".into(),
            ));
        };
        let mut leaves = Vec::new();
        let mut ignored = Vec::new();
        let mut matched = false;
        for (key, body) in &nodes {
            let Some(pattern) = key.as_str() else {
                return Err(file_err(format!("node key {key:?} is not a string")));
            };
            // Every key, this node's or not, must be a node's: a file of
            // other keys is not a parameters file (rcl refuses it too).
            let params = body
                .as_mapping()
                .and_then(|m| m.get("ros__parameters"))
                .ok_or_else(|| {
                    // A scene (the CLI's input, given here by mistake) is said
                    // to be one.
                    file_err(match nodes.contains_key("surfaces") {
                        true => "this is a scene (for `formation-drag solve`/`optimize`), not a parameters file: \
                             a parameters file maps node names to `ros__parameters` (config/formation_drag.yaml)"
                            .into(),
                        false => format!(
                            "`{}` has no `ros__parameters` mapping (a parameters file maps node names, such as \
                         `/**` or `{}`, to `ros__parameters`)",
                            crate::bounded::echo(pattern),
                            fqn.rsplit('/').next().unwrap_or(fqn)
                        ),
                    })
                })?;
            if !node_matches(pattern, fqn) {
                continue;
            }
            matched = true;
            let mut these = Vec::new();
            flatten_yaml("", params, &mut these);
            leaves.extend(these.into_iter().map(|(name, y)| (name, y, shared_key(pattern))));
        }
        // Aircraft ids first: they declare `aircraft.<id>.*`.
        leaves.sort_by_key(|(name, ..)| name != "aircraft_ids" && !name.starts_with("wing."));
        for (name, y, shared) in leaves {
            let v = from_yaml(&name, &y)?;
            match self.set_loading(&name, v) {
                Err(ParamError::Unknown(_)) if shared => ignored.push(name),
                done => done?,
            }
        }
        if !matched {
            tracing::warn!(
                "{path}: no key names this node ({fqn}): nothing in it applies, and the node runs on its defaults \
                 for every parameter this file meant to set"
            );
        }
        if !ignored.is_empty() {
            tracing::warn!(
                "{path}: ignoring {} parameter(s) this node does not declare, under a key shared with other nodes: {}",
                ignored.len(),
                crate::bounded::echo(&ignored.join(", "))
            );
        }
        Ok(ignored)
    }

    /// Applies `-p name:=value` (the value parsed as YAML, as rcl does).
    pub fn apply_override(&mut self, arg: &str) -> Result<(), ParamError> {
        let (name, text) = arg.split_once(":=").ok_or_else(|| ParamError::Override(arg.into()))?;
        let y: Yaml = serde_norway::from_str(text).map_err(|e| ParamError::Value {
            name: name.into(),
            text: prefix(text),
            why: if !text.is_empty() && text.bytes().all(|b| b.is_ascii_digit() || b == b'-') {
                "an integer out of range".into()
            } else {
                e.to_string()
            },
        })?;
        let v = from_yaml(name, &y)?;
        self.set_loading(name, v)
    }

    /// A start-up set: any declared parameter, type-coerced; setting the
    /// aircraft list or the wing template re-declares the aircraft.
    fn set_loading(&mut self, name: &str, v: ParameterValue) -> Result<(), ParamError> {
        let declared = self.values.get(name).ok_or_else(|| ParamError::Unknown(name.into()))?;
        let v = coerce(name, declared, v)?;
        if let Some(key) = name.strip_prefix("wing.") {
            // Aircraft that still follow the template follow the new value.
            let old = declared.clone();
            for (k, a) in self.values.iter_mut() {
                if k.starts_with("aircraft.") && k.ends_with(&format!(".{key}")) && *a == old {
                    *a = v.clone();
                }
            }
        }
        self.values.insert(name.to_owned(), v);
        if name == "aircraft_ids" {
            self.values.retain(|k, _| !k.starts_with("aircraft."));
            self.spell_out_aircraft();
        }
        Ok(())
    }

    /// Every parameter, for declaration to ROS.
    pub fn iter(&self) -> impl Iterator<Item = (&String, &ParameterValue)> {
        self.values.iter()
    }

    /// The value of the parameter `name`, if declared.
    pub fn get(&self, name: &str) -> Option<&ParameterValue> {
        self.values.get(name)
    }

    /// The parameters with `name` set to `value` at run time, checked: the
    /// name must be declared and changeable, the type unchanged (an integer
    /// may stand for a double), and the whole configuration valid.
    pub fn with_runtime_change(&self, name: &str, value: &ParameterValue) -> Result<(Self, NodeConfig), ParamError> {
        let declared = self.values.get(name).ok_or_else(|| ParamError::Unknown(name.into()))?;
        if config::is_fixed(name) {
            return Err(ParamError::ReadOnly(name.into()));
        }
        let v = coerce(name, declared, value.clone())?;
        let mut next = self.clone();
        next.values.insert(name.to_owned(), v);
        let config = next.config()?;
        Ok((next, config))
    }

    /// The typed configuration, validated.
    pub fn config(&self) -> Result<NodeConfig, ParamError> {
        let mut root = Map::new();
        for (name, v) in &self.values {
            let mut node = &mut root;
            let mut parts = name.split('.').peekable();
            while let Some(part) = parts.next() {
                if parts.peek().is_none() {
                    node.insert(part.to_owned(), to_json(v));
                } else {
                    node = node
                        .entry(part.to_owned())
                        .or_insert_with(|| Json::Object(Map::new()))
                        .as_object_mut()
                        .ok_or_else(|| ParamError::Unknown(name.clone()))?;
                }
            }
        }
        if let Some((name, _)) = self.values.iter().find(|(_, v)| match v {
            ParameterValue::Double(d) => !d.is_finite(),
            ParameterValue::DoubleArray(a) => a.iter().any(|d| !d.is_finite()),
            _ => false,
        }) {
            return Err(ParamError::Config(ConfigError::new(name.clone(), "must be finite")));
        }
        let config: NodeConfig = serde_path_to_error::deserialize(Json::Object(root))
            .map_err(|e| ParamError::Config(ConfigError::new(e.path().to_string(), e.inner().to_string())))?;
        config.validate()?;
        Ok(config)
    }
}
