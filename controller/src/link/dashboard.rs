//! A minimal client of the dashboard server (port 29999): one command line out, one reply line
//! in, with a timeout.
//!
//! Invariant: the robot's dashboard receives only the fixed commands of [`DashboardCommand`]
//! (no text from a configuration, a message or a user reaches it).

use crate::link::error::LinkError;
use std::io::{BufRead, BufReader, Write};
use std::net::{SocketAddr, TcpStream};
use std::time::Duration;

const WHAT: &str = "dashboard";

/// Every command the controller ever sends to the robot's dashboard.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DashboardCommand {
    /// `stop`: stop the running program (closing the link).
    Stop,
    /// `unlock protective stop`.
    UnlockProtectiveStop,
    /// `is in remote control` (doctor).
    IsInRemoteControl,
}

impl DashboardCommand {
    /// All of them.
    pub const ALL: [DashboardCommand; 3] = [
        DashboardCommand::Stop,
        DashboardCommand::UnlockProtectiveStop,
        DashboardCommand::IsInRemoteControl,
    ];

    /// The command line.
    pub fn line(self) -> &'static str {
        match self {
            DashboardCommand::Stop => "stop",
            DashboardCommand::UnlockProtectiveStop => "unlock protective stop",
            DashboardCommand::IsInRemoteControl => "is in remote control",
        }
    }
}

/// A connected dashboard client.
#[derive(Debug)]
pub struct Dashboard {
    reader: BufReader<TcpStream>,
    writer: TcpStream,
    greeting: String,
}

impl Dashboard {
    /// Connects and reads the greeting line.
    pub fn connect(addr: SocketAddr, timeout: Duration) -> Result<Dashboard, LinkError> {
        let stream = super::tcp::connect(addr, timeout, WHAT)?;
        stream
            .set_read_timeout(Some(timeout))
            .map_err(|source| LinkError::Io { what: WHAT, source })?;
        let writer = stream
            .try_clone()
            .map_err(|source| LinkError::Io { what: WHAT, source })?;
        let mut d = Dashboard {
            reader: BufReader::new(stream),
            writer,
            greeting: String::new(),
        };
        d.greeting = d.read_line("dashboard greeting")?;
        Ok(d)
    }

    /// The greeting the server sent.
    pub fn greeting(&self) -> &str {
        &self.greeting
    }

    /// Sends one command and returns the reply line (without its newline).
    pub fn command(&mut self, command: DashboardCommand) -> Result<String, LinkError> {
        writeln!(self.writer, "{}", command.line())
            .map_err(|source| LinkError::Io { what: WHAT, source })?;
        self.read_line("dashboard reply")
    }

    /// `unlock protective stop`.
    pub fn unlock_protective_stop(&mut self) -> Result<(), LinkError> {
        let reply = self.command(DashboardCommand::UnlockProtectiveStop)?;
        if reply.starts_with("Protective stop releasing") {
            Ok(())
        } else {
            Err(LinkError::UnexpectedReply {
                request: "unlock protective stop",
                got: reply,
            })
        }
    }

    fn read_line(&mut self, waiting_for: &'static str) -> Result<String, LinkError> {
        let mut line = String::new();
        match self.reader.read_line(&mut line) {
            Ok(0) => Err(LinkError::Closed { what: WHAT }),
            Ok(_) => Ok(line.trim_end_matches(['\r', '\n']).to_owned()),
            Err(e)
                if matches!(
                    e.kind(),
                    std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut
                ) =>
            {
                Err(LinkError::Timeout {
                    waiting_for,
                    timeout: self
                        .reader
                        .get_ref()
                        .read_timeout()
                        .ok()
                        .flatten()
                        .unwrap_or_default(),
                })
            }
            Err(source) => Err(LinkError::Io { what: WHAT, source }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_dashboard_gets_only_the_fixed_commands() {
        let lines: Vec<&str> = DashboardCommand::ALL.iter().map(|c| c.line()).collect();
        assert_eq!(
            lines,
            ["stop", "unlock protective stop", "is in remote control"]
        );
        assert!(lines.iter().all(|l| !l.contains('\n')));
    }
}
