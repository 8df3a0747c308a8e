//! Where a recording goes, and whether it can go there.

use std::net::{TcpStream, ToSocketAddrs};
use std::path::PathBuf;
use std::time::Duration;

use rerun::external::re_uri::RedapUri;

use super::error::{RecordError, Result};

/// The viewer address `--connect` uses without a URL (the SDK's default).
pub const DEFAULT_VIEWER_URL: &str = "rerun+http://127.0.0.1:9876/proxy";

/// How long [`Sink::check`] waits for a viewer to accept a connection.
const CONNECT_TIMEOUT: Duration = Duration::from_secs(2);

/// Destination of a [`crate::record::Recorder`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Sink {
    /// A `.rrd` file, created eagerly (so an unwritable path fails before anything runs) and
    /// written with deterministic ids, so the same inputs give the same content (`rerun rrd
    /// compare`); not always the same bytes (the SDK's footer index order and blueprint ids
    /// vary).
    File(PathBuf),
    /// Spawn a Rerun viewer from `PATH` and stream to it.
    Spawn,
    /// Stream to a running viewer; `None` uses [`DEFAULT_VIEWER_URL`].
    Connect(Option<String>),
}

impl Sink {
    /// Fails, naming the problem, unless the recording can be delivered: the file can be
    /// written, the `rerun` viewer is on `PATH`, or a viewer accepts connections at the URL.
    /// Commands call it before any work, so a typo costs nothing.
    ///
    /// Without this check the SDK's gRPC client retries an absent viewer silently, and the
    /// final flush waits for it forever.
    pub fn check(&self) -> Result<()> {
        match self {
            Sink::File(path) => crate::writable::check_writable(path)
                .map_err(|source| RecordError::NotWritable { path: path.clone(), source }),
            Sink::Spawn => on_path("rerun").then_some(()).ok_or_else(|| {
                RecordError::Viewer("--spawn needs the `rerun` viewer on PATH (pip install rerun-sdk==0.36.3)".into())
            }),
            Sink::Connect(url) => reachable(url.as_deref().unwrap_or(DEFAULT_VIEWER_URL)),
        }
    }
}

fn on_path(program: &str) -> bool {
    std::env::var_os("PATH").is_some_and(|paths| std::env::split_paths(&paths).any(|dir| dir.join(program).is_file()))
}

fn reachable(url: &str) -> Result<()> {
    let viewer = |problem: String| RecordError::Viewer(format!("cannot reach a Rerun viewer at {url}: {problem}"));
    let Ok(RedapUri::Proxy(uri)) = url.parse::<RedapUri>() else {
        return Err(viewer("not a viewer URL (expected e.g. rerun+http://127.0.0.1:9876/proxy)".into()));
    };
    // `Host` displays IPv6 addresses in brackets, which the resolver does not take.
    let host = uri.origin.host.to_string();
    let host = host.trim_start_matches('[').trim_end_matches(']');
    let addrs = (host, uri.origin.port).to_socket_addrs().map_err(|err| viewer(err.to_string()))?;
    let mut last = String::from("no address");
    for addr in addrs {
        match TcpStream::connect_timeout(&addr, CONNECT_TIMEOUT) {
            Ok(_) => return Ok(()),
            Err(err) => last = err.to_string(),
        }
    }
    Err(viewer(format!("{last} (start one with `rerun`, or use --spawn)")))
}
