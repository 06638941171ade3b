//! Secure DDS (SROS2) from the environment, as rcl reads it: whether to
//! secure the participant (`ROS_SECURITY_ENABLE`), what to do when it cannot
//! be (`ROS_SECURITY_STRATEGY`), and which enclave's files to use
//! (`ROS_SECURITY_KEYSTORE`, the enclave from `--ros-args --enclave` or
//! `ROS_SECURITY_ENCLAVE_OVERRIDE`). The node, `sim` and `echo` all make their
//! DDS participant through `context_options`.
//!
//! The enclave's files are checked here before RustDDS gets them, so that a
//! missing, unreadable or tampered one is named: RustDDS reports a bad
//! signature without saying which document carried it.

use std::path::PathBuf;

use ros2_client::{Context, ContextOptions};

/// The files of an enclave, in the SROS2 keystore layout
/// (`<keystore>/enclaves/<enclave>/`), as rmw_dds_common names them.
pub const ENCLAVE_FILES: [&str; 6] = [
    "identity_ca.cert.pem",
    "cert.pem",
    "key.pem",
    "permissions_ca.cert.pem",
    "governance.p7s",
    "permissions.p7s",
];

/// Why the participant cannot be secured.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum SecurityError {
    /// A `ROS_SECURITY_*` variable has a value it cannot take (one that rcl
    /// would silently take as off, or permissive).
    #[error("{name} is `{value}`: expected {expected}")]
    Variable {
        /// The variable, e.g. `ROS_SECURITY_ENABLE`.
        name: &'static str,
        /// Its value, as set.
        value: String,
        /// The values it may take, in words.
        expected: &'static str,
    },
    /// Security is enabled but no keystore is given.
    #[error("ROS_SECURITY_ENABLE is true but ROS_SECURITY_KEYSTORE is not set")]
    NoKeystore,
    /// The enclave (the field) is not an absolute ROS name.
    #[error("enclave `{0}` is not an absolute ROS name (such as /formation_drag/node)")]
    EnclaveName(String),
    /// The keystore has no directory for the enclave.
    #[error("enclave `{enclave}` is not in the keystore: no directory {}", dir.display())]
    NoEnclave {
        /// The enclave's name, e.g. `/formation_drag/node`.
        enclave: String,
        /// Where its directory should be, `<keystore>/enclaves/<enclave>`.
        dir: PathBuf,
    },
    /// One of the enclave's [`ENCLAVE_FILES`] (the field, its path) is not
    /// there.
    #[error("{} is missing", .0.display())]
    Missing(PathBuf),
    /// One of the enclave's files cannot be read, does not parse, or does
    /// not check (signature, key, validity).
    #[error("{} is not valid: {why}", path.display())]
    Invalid {
        /// The file.
        path: PathBuf,
        /// What is wrong with it.
        why: String,
    },
    /// The enclave's files check, but RustDDS refused the secured
    /// participant on them.
    #[error("RustDDS refused the files of enclave `{enclave}` ({}): {reason}", dir.display())]
    Refused {
        /// The enclave's name.
        enclave: String,
        /// The enclave's directory.
        dir: PathBuf,
        /// RustDDS's error.
        reason: String,
    },
    /// Security is enabled but this build has no DDS security (the
    /// `security` feature is off).
    #[error(
        "ROS_SECURITY_ENABLE is true but this build has no DDS security: rebuild with the default features (this build had `--no-default-features`), \
         or set ROS_SECURITY_STRATEGY=Permissive to run unsecured"
    )]
    NotBuilt,
    /// RustDDS refused an unsecured participant: not a security matter,
    /// which the node reports as a ROS error.
    #[error("DDS participant: {0}")]
    Participant(String),
}

/// What to do when the participant cannot be secured.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Strategy {
    /// Refuse to start.
    Enforce,
    /// Run unsecured, and say so.
    Permissive,
}

/// The `ROS_SECURITY_*` variables, read.
#[derive(Clone, Debug, PartialEq)]
pub struct SecurityEnv {
    /// Whether `ROS_SECURITY_ENABLE` is `true`: secure the participant.
    pub enable: bool,
    /// `ROS_SECURITY_STRATEGY`: `Enforce`, or `Permissive` (also when unset).
    pub strategy: Strategy,
    /// `ROS_SECURITY_KEYSTORE`: the SROS2 keystore's directory.
    pub keystore: Option<PathBuf>,
    /// `ROS_SECURITY_ENCLAVE_OVERRIDE`: takes precedence over `--enclave`,
    /// as in rcl.
    pub enclave_override: Option<String>,
}

impl SecurityEnv {
    /// From the process's environment.
    pub fn from_env() -> Result<Self, SecurityError> {
        Self::from_lookup(|name| std::env::var(name).ok())
    }

    /// From `get`, a variable's value by name; an empty value counts as
    /// unset. rcl enables security on `true` alone and enforces on
    /// `Enforce` alone; any other value of either is refused here, rather
    /// than taken as "off" or "permissive" (a mistyped `Enforce` would
    /// otherwise run unsecured).
    pub fn from_lookup(get: impl Fn(&str) -> Option<String>) -> Result<Self, SecurityError> {
        let var = |name: &str| get(name).filter(|v| !v.is_empty());
        let enable = match var("ROS_SECURITY_ENABLE").as_deref() {
            None | Some("false") => false,
            Some("true") => true,
            Some(v) => {
                return Err(SecurityError::Variable {
                    name: "ROS_SECURITY_ENABLE",
                    value: v.into(),
                    expected: "true or false",
                });
            }
        };
        let strategy = match var("ROS_SECURITY_STRATEGY").as_deref() {
            None | Some("Permissive") => Strategy::Permissive,
            Some("Enforce") => Strategy::Enforce,
            Some(v) => {
                return Err(SecurityError::Variable {
                    name: "ROS_SECURITY_STRATEGY",
                    value: v.into(),
                    expected: "Enforce or Permissive",
                });
            }
        };
        Ok(SecurityEnv {
            enable,
            strategy,
            keystore: var("ROS_SECURITY_KEYSTORE").map(PathBuf::from),
            enclave_override: var("ROS_SECURITY_ENCLAVE_OVERRIDE"),
        })
    }

    /// The enclave's directory: the override, else `enclave` (from
    /// `--enclave`), else `/`, under `<keystore>/enclaves`.
    pub fn enclave(&self, enclave: Option<&str>) -> Result<Enclave, SecurityError> {
        let keystore = self.keystore.as_ref().ok_or(SecurityError::NoKeystore)?;
        let name = self.enclave_override.as_deref().or(enclave).unwrap_or("/");
        let valid = name == "/" || (name.starts_with('/') && name[1..].split('/').all(super::args::valid_token));
        if !valid {
            return Err(SecurityError::EnclaveName(name.into()));
        }
        let dir = keystore.join("enclaves").join(name.trim_start_matches('/'));
        if !dir.is_dir() {
            return Err(SecurityError::NoEnclave {
                enclave: name.into(),
                dir,
            });
        }
        Ok(Enclave { name: name.into(), dir })
    }
}

/// An enclave of the keystore that exists.
#[derive(Clone, Debug, PartialEq)]
pub struct Enclave {
    /// The enclave's ROS name, e.g. `/formation_drag/node` (`/` the root
    /// enclave).
    pub name: String,
    /// Its directory, `<keystore>/enclaves/<name>`.
    pub dir: PathBuf,
}

/// How a participant was set up, for its log.
#[derive(Debug, PartialEq)]
pub enum Secured {
    /// `ROS_SECURITY_ENABLE` is not true.
    Off,
    /// Secured with this enclave's files.
    Enclave(Enclave),
    /// Permissive, and it could not be secured: unsecured, for this reason.
    Unsecured(SecurityError),
}

impl Secured {
    /// Says in the log how `who`'s participant runs: secured (info) or,
    /// under Permissive, unsecured and why (a warning).
    pub fn log(&self, who: &str) {
        match self {
            Secured::Off => {}
            Secured::Enclave(e) => tracing::info!("{who}: secure DDS, enclave {} ({})", e.name, e.dir.display()),
            Secured::Unsecured(why) => {
                tracing::warn!("{who}: running UNSECURED (ROS_SECURITY_STRATEGY=Permissive): {why}")
            }
        }
    }
}

/// The DDS participant on `domain_id`, secured as `env` says with the
/// enclave `enclave` (from `--enclave`, if given), and how it was set up.
/// A participant that RustDDS refuses on the enclave's files (a
/// permissions document of another subject, say) is a
/// [`SecurityError::Refused`] naming the enclave.
pub fn context(domain_id: u16, env: &SecurityEnv, enclave: Option<&str>) -> Result<(Context, Secured), SecurityError> {
    let (options, secured) = context_options(domain_id, env, enclave)?;
    let context = Context::with_options(options).map_err(|e| match &secured {
        Secured::Enclave(en) => SecurityError::Refused {
            enclave: en.name.clone(),
            dir: en.dir.clone(),
            reason: e.to_string(),
        },
        _ => SecurityError::Participant(e.to_string()),
    })?;
    Ok((context, secured))
}

/// The participant's options on `domain_id`, secured as `env` says with
/// the enclave `enclave`. An enclave that cannot be used is an error under
/// Enforce; under Permissive the options are unsecured and
/// [`Secured::Unsecured`] says why.
fn context_options(
    domain_id: u16,
    env: &SecurityEnv,
    enclave: Option<&str>,
) -> Result<(ContextOptions, Secured), SecurityError> {
    let plain = || ContextOptions::new().domain_id(domain_id);
    if !env.enable {
        return Ok((plain(), Secured::Off));
    }
    let secured = secure(plain(), || env.enclave(enclave)).map(|(o, e)| (o, Secured::Enclave(e)));
    match secured {
        Err(why) if env.strategy == Strategy::Permissive => Ok((plain(), Secured::Unsecured(why))),
        other => other,
    }
}

/// `options` with DDS Security on the files of the enclave that
/// `enclave` resolves, once they check.
#[cfg(feature = "security")]
fn secure(
    options: ContextOptions,
    enclave: impl FnOnce() -> Result<Enclave, SecurityError>,
) -> Result<(ContextOptions, Enclave), SecurityError> {
    let enclave = enclave()?;
    files::check(&enclave.dir)?;
    // The keys are not encrypted (as sros2 writes them): no password.
    Ok((options.enable_security(&enclave.dir, String::new()), enclave))
}

/// Without the `security` feature there is nothing to secure with: said
/// before anything else, the enclave unresolved.
#[cfg(not(feature = "security"))]
fn secure(
    _: ContextOptions,
    _: impl FnOnce() -> Result<Enclave, SecurityError>,
) -> Result<(ContextOptions, Enclave), SecurityError> {
    Err(SecurityError::NotBuilt)
}

/// The checks of an enclave's files, with OpenSSL (which RustDDS's
/// security links already).
#[cfg(feature = "security")]
mod files {
    use std::path::{Path, PathBuf};

    use openssl::error::ErrorStack;
    use openssl::pkcs7::{Pkcs7, Pkcs7Flags};
    use openssl::pkey::{PKey, Private};
    use openssl::stack::Stack;
    use openssl::x509::X509;
    use openssl::x509::store::X509StoreBuilder;

    use super::SecurityError;

    /// Checks that every file of the enclave in `dir` is there and sound:
    /// the certificates parse; `cert.pem` is signed by
    /// `identity_ca.cert.pem`, is in its validity, and `key.pem` is its
    /// key; both documents are S/MIME signed by `permissions_ca.cert.pem`
    /// over their content as it is.
    pub fn check(dir: &Path) -> Result<(), SecurityError> {
        let file = |name: &str| -> Result<(PathBuf, Vec<u8>), SecurityError> {
            let path = dir.join(name);
            match crate::bounded::read(&path, crate::bounded::TEXT_LIMIT) {
                Ok(bytes) => Ok((path, bytes)),
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => Err(SecurityError::Missing(path)),
                Err(e) => Err(invalid(&path, format!("cannot be read: {e}"))),
            }
        };
        let mut read = Vec::new();
        for name in super::ENCLAVE_FILES {
            read.push(file(name)?);
        }
        let [identity_ca, cert, key, permissions_ca, governance, permissions] =
            <[_; 6]>::try_from(read).unwrap_or_else(|_| unreachable!("one entry per file"));
        let identity_ca_x509 = certificate(&identity_ca)?;
        let cert_x509 = certificate(&cert)?;
        let permissions_ca_x509 = certificate(&permissions_ca)?;
        let signed_by_ca = identity_ca_x509
            .public_key()
            .and_then(|k| cert_x509.verify(&k))
            .map_err(|e| invalid(&cert.0, e))?;
        if !signed_by_ca {
            return Err(invalid(
                &cert.0,
                format!("it is not signed by {}", identity_ca.0.display()),
            ));
        }
        in_validity(&cert.0, &cert_x509)?;
        let key_pkey: PKey<Private> = PKey::private_key_from_pem(&key.1)
            .map_err(|e| invalid(&key.0, format!("not a PEM private key: {}", reasons(&e))))?;
        let matches = cert_x509
            .public_key()
            .map(|public| public.public_eq(&key_pkey))
            .map_err(|e| invalid(&cert.0, e))?;
        if !matches {
            return Err(invalid(&key.0, format!("it is not the key of {}", cert.0.display())));
        }
        for doc in [&governance, &permissions] {
            signed_by(doc, &permissions_ca.0, &permissions_ca_x509)?;
        }
        Ok(())
    }

    fn invalid(path: &Path, why: impl ToString) -> SecurityError {
        SecurityError::Invalid {
            path: path.to_owned(),
            why: why.to_string(),
        }
    }

    /// OpenSSL's reasons, without its source locations.
    fn reasons(e: &ErrorStack) -> String {
        let r: Vec<_> = e.errors().iter().filter_map(|e| e.reason()).collect();
        if r.is_empty() { e.to_string() } else { r.join(", ") }
    }

    fn certificate((path, bytes): &(PathBuf, Vec<u8>)) -> Result<X509, SecurityError> {
        X509::from_pem(bytes).map_err(|e| invalid(path, format!("not a PEM X.509 certificate: {}", reasons(&e))))
    }

    fn in_validity(path: &Path, cert: &X509) -> Result<(), SecurityError> {
        let now = openssl::asn1::Asn1Time::days_from_now(0).map_err(|e| invalid(path, e))?;
        if cert.not_before() > now {
            return Err(invalid(path, format!("it is not valid before {}", cert.not_before())));
        }
        if cert.not_after() < now {
            return Err(invalid(path, format!("it expired on {}", cert.not_after())));
        }
        Ok(())
    }

    /// The S/MIME document `doc` is signed by `ca` (at `ca_path`) itself,
    /// as DDS Security wants of the governance and permissions: the signer
    /// is looked for among `ca` alone (`NOINTERN`), so the certificate a
    /// document carries counts for nothing; the chain is not walked
    /// (`NOVERIFY`), `ca` being the trust anchor.
    fn signed_by((path, bytes): &(PathBuf, Vec<u8>), ca_path: &Path, ca: &X509) -> Result<(), SecurityError> {
        let (pkcs7, content) = Pkcs7::from_smime(bytes)
            .map_err(|e| invalid(path, format!("not an S/MIME signed document: {}", reasons(&e))))?;
        let content = content.ok_or_else(|| invalid(path, "it is not clear-signed (no multipart/signed content)"))?;
        let mut certs = Stack::new().map_err(|e| invalid(path, e))?;
        certs.push(ca.clone()).map_err(|e| invalid(path, e))?;
        let store = X509StoreBuilder::new().map_err(|e| invalid(path, e))?.build();
        pkcs7
            .verify(
                &certs,
                &store,
                Some(&content),
                None,
                Pkcs7Flags::NOINTERN | Pkcs7Flags::NOVERIFY,
            )
            .map_err(|e| {
                invalid(
                    path,
                    format!(
                        "its signature does not verify against {} (altered since signing, or signed by another CA: {})",
                        ca_path.display(),
                        reasons(&e)
                    ),
                )
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn env(vars: &[(&str, &str)]) -> Result<SecurityEnv, SecurityError> {
        SecurityEnv::from_lookup(|name| vars.iter().find(|(n, _)| *n == name).map(|(_, v)| v.to_string()))
    }

    #[test]
    fn reads_what_rcl_reads() {
        let off = env(&[]).unwrap();
        assert!(!off.enable);
        assert_eq!(off.strategy, Strategy::Permissive);
        let on = env(&[
            ("ROS_SECURITY_ENABLE", "true"),
            ("ROS_SECURITY_STRATEGY", "Enforce"),
            ("ROS_SECURITY_KEYSTORE", "/ks"),
            ("ROS_SECURITY_ENCLAVE_OVERRIDE", "/a/b"),
        ])
        .unwrap();
        assert_eq!(
            on,
            SecurityEnv {
                enable: true,
                strategy: Strategy::Enforce,
                keystore: Some("/ks".into()),
                enclave_override: Some("/a/b".into()),
            }
        );
        // Empty is unset, as in rcl.
        assert!(!env(&[("ROS_SECURITY_ENABLE", "")]).unwrap().enable);
    }

    #[test]
    fn refuses_values_rcl_would_take_silently() {
        for (name, value) in [
            ("ROS_SECURITY_ENABLE", "True"),
            ("ROS_SECURITY_ENABLE", "1"),
            ("ROS_SECURITY_STRATEGY", "enforce"),
        ] {
            match env(&[(name, value)]) {
                Err(SecurityError::Variable { name: n, value: v, .. }) => assert_eq!((n, v.as_str()), (name, value)),
                other => panic!("{name}={value}: {other:?}"),
            }
        }
    }

    /// A keystore directory with the enclaves `names` (empty directories).
    fn keystore(names: &[&str]) -> PathBuf {
        let root = std::env::temp_dir().join(format!(
            "formation_drag_security_{}_{}",
            std::process::id(),
            names.join("_").replace('/', "-")
        ));
        for n in names {
            std::fs::create_dir_all(root.join("enclaves").join(n.trim_start_matches('/'))).unwrap();
        }
        root
    }

    #[test]
    fn the_enclave_comes_from_the_override_then_the_argument_then_root() {
        let ks = keystore(&["/fd/node", "/fd/other", "/"]);
        let base = SecurityEnv {
            enable: true,
            strategy: Strategy::Enforce,
            keystore: Some(ks.clone()),
            enclave_override: None,
        };
        assert_eq!(base.enclave(Some("/fd/node")).unwrap().dir, ks.join("enclaves/fd/node"));
        assert_eq!(base.enclave(None).unwrap().name, "/");
        let over = SecurityEnv {
            enclave_override: Some("/fd/other".into()),
            ..base.clone()
        };
        assert_eq!(over.enclave(Some("/fd/node")).unwrap().name, "/fd/other");
        assert_eq!(
            base.enclave(Some("fd/node")),
            Err(SecurityError::EnclaveName("fd/node".into()))
        );
        assert_eq!(
            base.enclave(Some("/fd/../fd/node")),
            Err(SecurityError::EnclaveName("/fd/../fd/node".into()))
        );
        assert_eq!(
            base.enclave(Some("/fd/none")),
            Err(SecurityError::NoEnclave {
                enclave: "/fd/none".into(),
                dir: ks.join("enclaves/fd/none"),
            })
        );
        let no_keystore = SecurityEnv { keystore: None, ..base };
        assert_eq!(no_keystore.enclave(None), Err(SecurityError::NoKeystore));
        std::fs::remove_dir_all(ks).unwrap();
    }

    /// No keystore: the first thing wrong with the feature, and that the
    /// build has no security without it.
    #[test]
    fn enforce_refuses_permissive_runs_unsecured_and_says_why() {
        let why = || {
            if cfg!(feature = "security") {
                SecurityError::NoKeystore
            } else {
                SecurityError::NotBuilt
            }
        };
        let enforce = SecurityEnv {
            enable: true,
            strategy: Strategy::Enforce,
            keystore: None,
            enclave_override: None,
        };
        assert_eq!(context_options(0, &enforce, None).err(), Some(why()));
        let permissive = SecurityEnv {
            strategy: Strategy::Permissive,
            ..enforce.clone()
        };
        let (_, secured) = context_options(0, &permissive, None).unwrap();
        assert_eq!(secured, Secured::Unsecured(why()));
        let off = SecurityEnv {
            enable: false,
            ..enforce
        };
        assert_eq!(context_options(0, &off, None).unwrap().1, Secured::Off);
    }

    /// Built without the feature, a secured start under Enforce is refused
    /// even with an enclave in place, not run unsecured; under Permissive
    /// it runs unsecured and says why.
    #[cfg(not(feature = "security"))]
    #[test]
    fn without_the_feature_enforce_refuses() {
        let ks = keystore(&["/fd/plain"]);
        let enforce = SecurityEnv {
            enable: true,
            strategy: Strategy::Enforce,
            keystore: Some(ks.clone()),
            enclave_override: None,
        };
        assert_eq!(
            context_options(0, &enforce, Some("/fd/plain")).err(),
            Some(SecurityError::NotBuilt)
        );
        let permissive = SecurityEnv {
            strategy: Strategy::Permissive,
            ..enforce
        };
        assert_eq!(
            context_options(0, &permissive, Some("/fd/plain")).unwrap().1,
            Secured::Unsecured(SecurityError::NotBuilt)
        );
        std::fs::remove_dir_all(ks).unwrap();
    }

    /// A keystore made by `launch_scripts/make_keystore.sh` (openssl).
    #[cfg(feature = "security")]
    fn made_keystore(tag: &str) -> PathBuf {
        let root = std::env::temp_dir().join(format!("formation_drag_keystore_{}_{tag}", std::process::id()));
        let _ = std::fs::remove_dir_all(&root);
        let script = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../launch_scripts/make_keystore.sh");
        let out = std::process::Command::new("bash")
            .arg(script)
            .arg(&root)
            .arg("lead")
            .env_remove("ROS_DOMAIN_ID")
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        root
    }

    #[cfg(feature = "security")]
    #[test]
    fn the_keystore_scripts_enclaves_check() {
        let ks = made_keystore("good");
        for e in ["node", "sim", "echo", "aircraft/lead"] {
            files::check(&ks.join("enclaves/formation_drag").join(e)).unwrap();
        }
        std::fs::remove_dir_all(ks).unwrap();
    }

    #[cfg(feature = "security")]
    #[test]
    fn a_missing_or_bad_file_is_named() {
        let ks = made_keystore("bad");
        let other = made_keystore("other");
        let node = ks.join("enclaves/formation_drag/node");
        let lead = ks.join("enclaves/formation_drag/aircraft/lead");
        let other_node = other.join("enclaves/formation_drag/node");
        // `dir` is refused for its file `name`, for a reason that says `says`.
        let refused = |dir: &std::path::Path, name: &str, says: &str| match files::check(dir) {
            Err(SecurityError::Invalid { path, why }) => {
                assert_eq!(path, dir.join(name));
                assert!(why.contains(says), "{why}");
            }
            got => panic!("{name}: {got:?}"),
        };

        std::fs::remove_file(node.join("permissions.p7s")).unwrap();
        assert_eq!(
            files::check(&node),
            Err(SecurityError::Missing(node.join("permissions.p7s")))
        );
        std::fs::copy(lead.join("permissions.p7s"), node.join("permissions.p7s")).unwrap();
        // Another enclave's permissions are soundly signed: RustDDS refuses
        // them for their subject, which is not this certificate's.
        files::check(&node).unwrap();

        // One byte of the governance changed (the link replaced by a copy).
        let gov = std::fs::read_to_string(node.join("governance.p7s")).unwrap();
        std::fs::remove_file(node.join("governance.p7s")).unwrap();
        std::fs::write(node.join("governance.p7s"), gov.replacen("<id>0</id>", "<id>1</id>", 1)).unwrap();
        refused(&node, "governance.p7s", "signature does not verify");
        std::fs::write(node.join("governance.p7s"), gov).unwrap();
        files::check(&node).unwrap();

        std::fs::copy(lead.join("key.pem"), node.join("key.pem")).unwrap();
        refused(&node, "key.pem", "not the key of");
        std::fs::copy(other_node.join("cert.pem"), node.join("cert.pem")).unwrap();
        refused(&node, "cert.pem", "not signed by");
        std::fs::write(node.join("cert.pem"), "not a certificate").unwrap();
        refused(&node, "cert.pem", "not a PEM X.509 certificate");
        // Documents signed by another CA's permissions CA.
        std::fs::copy(other_node.join("permissions.p7s"), lead.join("permissions.p7s")).unwrap();
        refused(&lead, "permissions.p7s", "signature does not verify");
        std::fs::remove_dir_all(ks).unwrap();
        std::fs::remove_dir_all(other).unwrap();
    }
}
