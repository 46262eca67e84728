//! The live view's server: Foxglove's WebSocket protocol (`foxglove.websocket.v1`, the
//! `foxglove` crate) on a TCP address, one JSON channel per log channel with the log's schema,
//! fed by a [`Tee`] of the run's log, so Foxglove sees the very messages a recorded run holds.
//!
//! The robot description is sent once per subscription to [`TOPIC_ROBOT_DESCRIPTION`] (the
//! protocol keeps no message for late clients), so a client that connects mid-run still gets the
//! URDF. Publishing costs the loop a JSON copy per message and nothing when no client listens
//! (the crate's channels drop messages without subscribers).

use std::sync::{Arc, Condvar, Mutex};
use std::time::{Duration, Instant};

use foxglove::websocket::{ChannelView, Client, ServerListener};
use foxglove::{
    ChannelBuilder, Context, FoxgloveError, PartialMetadata, RawChannel, Schema, WebSocketServer,
    WebSocketServerHandle,
};
use gaitmix_sim::log::{MESSAGE_ENCODING, SCHEMA_ENCODING, TOPIC_ROBOT_DESCRIPTION, Tee};

/// The address `--live` serves on when given none: Foxglove's default (`ws://localhost:8765`).
pub const DEFAULT_ADDR: &str = "127.0.0.1:8765";

/// Why the live view could not start.
#[derive(Debug, thiserror::Error)]
pub enum LiveError {
    /// The address is not `HOST:PORT`.
    #[error("live view address {addr:?}: expected HOST:PORT, e.g. {DEFAULT_ADDR}")]
    Address {
        /// As given.
        addr: String,
    },
    /// The address could not be bound (in use, not local, no permission).
    #[error("live view: cannot listen on {addr}: {source}")]
    Bind {
        /// As given.
        addr: String,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// The server failed otherwise.
    #[error("live view on {addr}: {source}")]
    Server {
        /// As given.
        addr: String,
        /// The crate's error.
        source: FoxgloveError,
    },
}

/// A running live-view server.
pub struct LiveServer {
    handle: Option<WebSocketServerHandle>,
    channels: Vec<Arc<RawChannel>>,
    host: String,
    subscribed: Arc<Subscribed>,
    // The context owns the channels; kept for the server's life.
    _context: Arc<Context>,
}

/// When a client last subscribed to a channel, for [`LiveServer::wait_for_subscriber`].
#[derive(Default)]
struct Subscribed {
    last: Mutex<Option<Instant>>,
    came: Condvar,
}

/// How long subscriptions must have been quiet before [`LiveServer::wait_for_subscriber`]
/// returns. A client subscribes to all its channels in one message, which the server takes a
/// channel at a time: the first subscription alone would start the run with the others not yet
/// subscribed, and their first messages lost.
const SUBSCRIBE_QUIET: Duration = Duration::from_millis(200);

/// How long the server keeps serving a connected client after the run ends, before it closes
/// the connection. The server queues each client's messages and sends them from its own task;
/// stopping drops what is still queued (the crate sends only the close frame), so without this
/// a client lost the run's last messages, some topics of the last frame and not others. The
/// protocol has no acknowledgement to wait for: the queue of a client that keeps up with the
/// 1 ms loop holds a frame or two, sent within milliseconds; a second covers a loaded machine.
const DRAIN_ON_STOP: Duration = Duration::from_secs(1);

/// Sends the URDF to each new subscriber of the robot description and notes subscriptions.
struct Listener {
    robot: Arc<RawChannel>,
    urdf_msg: Vec<u8>,
    subscribed: Arc<Subscribed>,
}

impl ServerListener for Listener {
    fn on_subscribe(&self, client: Client, channel: ChannelView) {
        if channel.topic() == TOPIC_ROBOT_DESCRIPTION {
            self.robot.log_with_meta_to_sink(
                &self.urdf_msg,
                PartialMetadata::with_log_time(0),
                client.sink_id(),
            );
        }
        if let Ok(mut last) = self.subscribed.last.lock() {
            *last = Some(Instant::now());
            self.subscribed.came.notify_all();
        }
    }
}

/// `HOST:PORT` split, the port a number (0: any free port).
fn split_addr(addr: &str) -> Result<(String, u16), LiveError> {
    let bad = || LiveError::Address {
        addr: addr.to_string(),
    };
    let (host, port) = addr.rsplit_once(':').ok_or_else(bad)?;
    let host = host.trim_start_matches('[').trim_end_matches(']');
    if host.is_empty() {
        return Err(bad());
    }
    Ok((host.to_string(), port.parse().map_err(|_| bad())?))
}

impl LiveServer {
    /// Starts serving on `addr` (`HOST:PORT`; port 0 picks a free one, see
    /// [`LiveServer::port`]) the log's channels, `channels` as
    /// [`gaitmix_sim::log::channel_schemas`] gives them, and `urdf` to every subscriber of the
    /// robot description.
    pub fn start(
        addr: &str,
        channels: &[(&str, &str, Vec<u8>)],
        urdf: &str,
    ) -> Result<LiveServer, LiveError> {
        let (host, port) = split_addr(addr)?;
        let server_error = |source| LiveError::Server {
            addr: addr.to_string(),
            source,
        };
        let context = Context::new();
        let mut raw = Vec::with_capacity(channels.len());
        for (topic, name, schema) in channels {
            let ch = ChannelBuilder::new(*topic)
                .context(&context)
                .message_encoding(MESSAGE_ENCODING)
                .schema(Schema::new(*name, SCHEMA_ENCODING, schema.clone()))
                .build_raw()
                .map_err(server_error)?;
            raw.push(ch);
        }
        let robot = raw
            .iter()
            .find(|c| c.topic() == TOPIC_ROBOT_DESCRIPTION)
            .cloned()
            .ok_or_else(|| {
                server_error(FoxgloveError::Unspecified(
                    "no robot description channel".into(),
                ))
            })?;
        let subscribed = Arc::new(Subscribed::default());
        let urdf_msg = serde_json::to_vec(&serde_json::json!({ "data": urdf }))
            .map_err(|e| server_error(FoxgloveError::Unspecified(e.into())))?;
        let listener = Listener {
            robot,
            urdf_msg,
            subscribed: Arc::clone(&subscribed),
        };
        let handle = WebSocketServer::new()
            .name("gaitmix")
            .bind(host.clone(), port)
            .context(&context)
            .listener(Arc::new(listener))
            .start_blocking()
            .map_err(|e| match e {
                FoxgloveError::Bind(source) => LiveError::Bind {
                    addr: addr.to_string(),
                    source,
                },
                source => server_error(source),
            })?;
        Ok(LiveServer {
            handle: Some(handle),
            channels: raw,
            host,
            subscribed,
            _context: context,
        })
    }

    /// The port it listens on.
    pub fn port(&self) -> u16 {
        self.handle.as_ref().map_or(0, WebSocketServerHandle::port)
    }

    /// The address to give Foxglove: `ws://HOST:PORT`.
    pub fn url(&self) -> String {
        let host = if self.host.contains(':') {
            format!("[{}]", self.host)
        } else {
            self.host.clone()
        };
        format!("ws://{host}:{}", self.port())
    }

    /// Blocks until a client has subscribed, and its subscriptions have been quiet for
    /// 200 ms (so every channel it asked for gets the run from its start).
    pub fn wait_for_subscriber(&self) {
        let Ok(mut last) = self.subscribed.last.lock() else {
            return;
        };
        loop {
            let wait = match *last {
                None => None,
                Some(at) => match SUBSCRIBE_QUIET.checked_sub(at.elapsed()) {
                    None | Some(Duration::ZERO) => return,
                    Some(left) => Some(left),
                },
            };
            last = match wait {
                None => match self.subscribed.came.wait(last) {
                    Ok(g) => g,
                    Err(_) => return,
                },
                Some(left) => match self.subscribed.came.wait_timeout(last, left) {
                    Ok((g, _)) => g,
                    Err(_) => return,
                },
            };
        }
    }

    /// The tee that publishes a log's messages on these channels.
    pub fn tee(&self) -> Box<dyn Tee> {
        Box::new(LiveTee {
            channels: self.channels.clone(),
        })
    }
}

impl Drop for LiveServer {
    fn drop(&mut self) {
        if let Some(h) = self.handle.take() {
            if h.client_count() > 0 {
                std::thread::sleep(DRAIN_ON_STOP);
            }
            h.stop().wait_blocking();
        }
    }
}

/// Publishes each log message on its channel, with the log time (sim time).
struct LiveTee {
    channels: Vec<Arc<RawChannel>>,
}

impl Tee for LiveTee {
    fn message(&mut self, channel: usize, log_time_ns: u64, data: &[u8]) {
        if let Some(c) = self.channels.get(channel) {
            c.log_with_meta(data, PartialMetadata::with_log_time(log_time_ns));
        }
    }
}
