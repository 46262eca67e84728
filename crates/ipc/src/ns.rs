//! Namespaces and the per-process context.
//!
//! Two runs on one machine never mix: every service is named `gaitmix/<ns>/<topic>`, and every
//! file iceoryx2 creates (shared memory in `/dev/shm`, node and service records under
//! `/tmp/iceoryx2/`) starts with the prefix `gx_<ns>_` (`Config::global.prefix`), so processes of
//! another namespace cannot even see them. Every process of a run gets the same namespace (the
//! `--ns` option of every node); the config is built in code, never read from a file.
//!
//! A killed run leaves its files behind; the next [`Ipc::new`] of the same namespace removes
//! those of dead processes (iceoryx2 cleans dead nodes when a node is created), and
//! [`Namespace::purge_files`] removes every file of a namespace once no process of it lives.

use std::path::{Path, PathBuf};

use iceoryx2::config::Config;
use iceoryx2::node::{NodeState, NodeView};
use iceoryx2::prelude::*;

use crate::Svc;
use crate::error::{IpcError, Op};

/// A validated namespace, such as `h6` or `test-4711-lockstep`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Namespace {
    name: String,
}

impl Namespace {
    /// `[A-Za-z0-9._-]`, 1 to 48 bytes (it is also a file-name prefix).
    pub fn new(name: &str) -> Result<Self, IpcError> {
        let ok = !name.is_empty()
            && name.len() <= 48
            && name
                .bytes()
                .all(|b| b.is_ascii_alphanumeric() || b == b'-' || b == b'_' || b == b'.');
        if !ok {
            return Err(IpcError::Namespace(name.to_string()));
        }
        Ok(Namespace {
            name: name.to_string(),
        })
    }

    /// A namespace of its own for one test: `<tag>-<pid>-<n>` (`n` counts the calls in this
    /// process).
    pub fn for_test(tag: &str) -> Result<Self, IpcError> {
        use std::sync::atomic::{AtomicU64, Ordering};
        static N: AtomicU64 = AtomicU64::new(0);
        let n = N.fetch_add(1, Ordering::Relaxed);
        Namespace::new(&format!("{tag}-{}-{n}", std::process::id()))
    }

    /// The name.
    pub fn as_str(&self) -> &str {
        &self.name
    }

    /// The service name of `topic`: `gaitmix/<ns>/<topic>`.
    pub fn service(&self, topic: &str) -> Result<ServiceName, IpcError> {
        ServiceName::new(&format!("gaitmix/{}/{topic}", self.name))
            .map_err(|e| IpcError::op_from(Op::Name, topic.to_string(), e))
    }

    /// The node name of `module`: `gaitmix/<ns>/<module>`.
    pub fn node_name(&self, module: &str) -> Result<NodeName, IpcError> {
        NodeName::new(&format!("gaitmix/{}/{module}", self.name))
            .map_err(|e| IpcError::op_from(Op::Name, module.to_string(), e))
    }

    /// The file-name prefix of every iceoryx2 file of this namespace: `gx_<ns>_`.
    pub fn file_prefix(&self) -> String {
        format!("gx_{}_", self.name)
    }

    /// The iceoryx2 config of this namespace (built in code).
    pub fn config(&self) -> Result<Config, IpcError> {
        let mut config = Config::default();
        config.global.prefix = FileName::new(self.file_prefix().as_bytes())
            .map_err(|e| IpcError::op_from(Op::Name, "prefix", e))?;
        Ok(config)
    }

    /// Every iceoryx2 file of this namespace, in `/dev/shm` and under `/tmp/iceoryx2`.
    pub fn files(&self) -> Vec<PathBuf> {
        let prefix = self.file_prefix();
        let mut out = Vec::new();
        walk(Path::new("/dev/shm"), &prefix, &mut out);
        walk(Path::new("/tmp/iceoryx2"), &prefix, &mut out);
        out.sort();
        out
    }

    /// True when some process of this machine maps or holds open a file of this namespace in
    /// `/dev/shm` (read from `/proc/*/maps` and `/proc/*/fd`; processes this one may not inspect
    /// are skipped). False means every such file is left over by processes that are gone, and
    /// [`Namespace::purge_files`] is safe even when the files themselves are garbage (a truncated
    /// or overwritten management file that iceoryx2 would wait on forever).
    pub fn in_use(&self) -> bool {
        let shm = format!("/dev/shm/{}", self.file_prefix());
        let me = std::process::id().to_string();
        let Ok(procs) = std::fs::read_dir("/proc") else {
            return true;
        };
        for p in procs.flatten() {
            let pid = p.file_name();
            let Some(pid) = pid.to_str() else { continue };
            if pid == me || !pid.bytes().all(|b| b.is_ascii_digit()) {
                continue;
            }
            let dir = p.path();
            if let Ok(maps) = std::fs::read_to_string(dir.join("maps"))
                && maps.lines().any(|l| l.contains(&shm))
            {
                return true;
            }
            if let Ok(fds) = std::fs::read_dir(dir.join("fd"))
                && fds.flatten().any(|f| {
                    std::fs::read_link(f.path())
                        .is_ok_and(|t| t.to_string_lossy().starts_with(&shm))
                })
            {
                return true;
            }
        }
        false
    }

    /// A file of this namespace in `/dev/shm` with no bytes, if there is one: truncated under the
    /// run, or for an instant while iceoryx2 creates it. iceoryx2 0.10 waits without end to open
    /// an empty one (it takes it for one being created), so a cleanup that would open it is
    /// skipped.
    pub fn empty_file(&self) -> Option<PathBuf> {
        let prefix = self.file_prefix();
        std::fs::read_dir("/dev/shm").ok()?.flatten().find_map(|e| {
            let name = e.file_name();
            (name.to_string_lossy().starts_with(&prefix)
                && e.metadata().is_ok_and(|m| m.is_file() && m.len() == 0))
            .then(|| e.path())
        })
    }

    /// Deletes every iceoryx2 file of this namespace; returns how many. Only when no process of
    /// the namespace is alive (a test's teardown, or `gaitmix launch` after its children ended).
    pub fn purge_files(&self) -> usize {
        self.files()
            .iter()
            .filter(|f| std::fs::remove_file(f).is_ok())
            .count()
    }
}

fn walk(dir: &Path, prefix: &str, out: &mut Vec<PathBuf>) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    for e in rd.flatten() {
        let p = e.path();
        if p.is_dir() {
            walk(&p, prefix, out);
        } else if e.file_name().to_string_lossy().starts_with(prefix) {
            out.push(p);
        }
    }
}

/// What [`Ipc::peers`] found.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Peers {
    /// Modules of live nodes.
    pub alive: Vec<String>,
    /// Modules of dead nodes (cleaned up by this call).
    pub dead: Vec<String>,
}

/// One process's connection to a namespace: its iceoryx2 node and config.
pub struct Ipc {
    ns: Namespace,
    config: Config,
    node: Node<Svc>,
}

impl Ipc {
    /// The node of `module` (`gaitmix/<ns>/<module>`). Creating it removes the resources of dead
    /// nodes of the namespace (a killed run's shared memory). iceoryx2 is told to leave SIGINT
    /// and SIGTERM to the application.
    pub fn new(ns: &Namespace, module: &str) -> Result<Self, IpcError> {
        Self::with_config(ns, module, ns.config()?)
    }

    /// The node of `module` without the clean-up at creation: [`Ipc::peers`] then sees the dead
    /// nodes of a killed run (and removes them), so a launcher can say what it found.
    pub fn inspector(ns: &Namespace, module: &str) -> Result<Self, IpcError> {
        let mut config = ns.config()?;
        config.global.node.cleanup_dead_nodes_on_creation = false;
        Self::with_config(ns, module, config)
    }

    fn with_config(ns: &Namespace, module: &str, config: Config) -> Result<Self, IpcError> {
        quiet();
        let node = NodeBuilder::new()
            .name(&ns.node_name(module)?)
            .config(&config)
            .signal_handling_mode(SignalHandlingMode::Disabled)
            .create::<Svc>()
            .map_err(|e| IpcError::op_from(Op::CreateNode, "", e))?;
        Ok(Ipc {
            ns: ns.clone(),
            config,
            node,
        })
    }

    /// The namespace.
    pub fn namespace(&self) -> &Namespace {
        &self.ns
    }

    pub(crate) fn node(&self) -> &Node<Svc> {
        &self.node
    }

    /// Removes the ports of dead nodes (a killed peer) from every service: afterwards a reader's
    /// `writers()` no longer counts them. Returns how many nodes were cleaned. Lists the node
    /// directory: a fault path, not for every tick.
    pub fn cleanup(&self) -> u64 {
        if let Some(f) = self.ns.empty_file() {
            Self::say_empty(&f);
            return 0;
        }
        self.node.try_cleanup_dead_nodes().cleanups
    }

    /// Once per process: why the dead-node cleanup is skipped.
    fn say_empty(f: &Path) {
        static SAID: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);
        if !SAID.swap(true, std::sync::atomic::Ordering::Relaxed) {
            crate::say!(
                "[{}] {} is empty (truncated under the run): dead-node cleanup skipped from here (iceoryx2 waits forever on an empty file it opens)",
                crate::signal::tag(),
                f.display()
            );
        }
    }

    /// The live and dead nodes of the namespace, by module name; cleans up the dead (unless a
    /// file of the namespace is empty: see [`Namespace::empty_file`]).
    pub fn peers(&self) -> Result<Peers, IpcError> {
        let mut peers = Peers::default();
        let empty = self.ns.empty_file();
        let prefix = format!("gaitmix/{}/", self.ns.as_str());
        let module = |name: Option<String>| {
            name.map(|n| n.strip_prefix(&prefix).map_or(n.clone(), str::to_string))
                .unwrap_or_else(|| "?".to_string())
        };
        Node::<Svc>::list(&self.config, |state| {
            match state {
                NodeState::Alive(view) => peers.alive.push(module(
                    view.details().as_ref().map(|d| d.name().to_string()),
                )),
                NodeState::Dead(view) => {
                    peers.dead.push(module(
                        view.details().as_ref().map(|d| d.name().to_string()),
                    ));
                    if empty.is_none() {
                        let _ = view.try_remove_stale_resources();
                    }
                }
                _ => {}
            }
            CallbackProgression::Continue
        })
        .map_err(|e| IpcError::op_from(Op::Nodes, "", e))?;
        Ok(peers)
    }
}

/// iceoryx2 logs warnings as multi-kB debug dumps on stderr (e.g. when it cleans a dead node);
/// gaitmix reports faults itself. Errors still print, as one short line each ([`ShortLog`]).
fn quiet() {
    set_log_level(LogLevel::Error);
    static LOG: ShortLog = ShortLog;
    let _ = set_logger(&LOG);
}

/// iceoryx2's messages as one line of at most 240 bytes, tagged with the process's module: its
/// fatal errors print the whole debug dump of the structure they found broken (kilobytes, on a
/// corrupted shared-memory file), which hides the line that says what happened. Formats into a
/// fixed buffer: no allocation.
struct ShortLog;

impl iceoryx2_log::Log for ShortLog {
    fn log(&self, level: LogLevel, origin: core::fmt::Arguments, message: core::fmt::Arguments) {
        use core::fmt::Write;
        struct Cut {
            buf: [u8; 240],
            len: usize,
        }
        impl Write for Cut {
            fn write_str(&mut self, s: &str) -> core::fmt::Result {
                for &b in s.as_bytes() {
                    if self.len == self.buf.len() {
                        return Err(core::fmt::Error);
                    }
                    self.buf[self.len] = if b == b'\n' { b' ' } else { b };
                    self.len += 1;
                }
                Ok(())
            }
        }
        let mut line = Cut {
            buf: [0; 240],
            len: 0,
        };
        let _ = write!(
            line,
            "[{}] iceoryx2 {level:?}: {message} ({origin})",
            crate::signal::tag()
        );
        // Cut at a character boundary.
        let text = match core::str::from_utf8(&line.buf[..line.len]) {
            Ok(t) => t,
            Err(e) => core::str::from_utf8(&line.buf[..e.valid_up_to()]).unwrap_or(""),
        };
        crate::say!("{text}");
    }
}
