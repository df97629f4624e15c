//! Opening the robot's TCP connections, with the error naming which server and address.

use crate::link::error::LinkError;
use std::net::{SocketAddr, TcpStream};
use std::time::Duration;

/// Connects to `addr` within `timeout`, with Nagle off (every package goes out at once).
pub fn connect(
    addr: SocketAddr,
    timeout: Duration,
    what: &'static str,
) -> Result<TcpStream, LinkError> {
    let stream =
        TcpStream::connect_timeout(&addr, timeout).map_err(|source| LinkError::Connect {
            what,
            addr: addr.to_string(),
            source,
        })?;
    stream
        .set_nodelay(true)
        .map_err(|source| LinkError::Io { what, source })?;
    Ok(stream)
}
