//! [`MemoryServer`]: the simulator's RTDE server sessions and robot behind in-memory byte
//! pipes, so tests drive an RTDE client against the real server session without sockets,
//! threads or a wall clock; [`MemoryStream`] is one connection's client end as
//! `std::io::Read + Write`.
//!
//! Each connection has a receive buffer for what its client wrote and an output buffer for
//! what the server answers. [`MemoryServer::receive`] handles every whole package at once
//! (the replies are appended to the output), [`MemoryServer::step`] advances the robot one
//! period and appends a data package to every started connection that is due one. Buffers
//! are allocated at [`MemoryServer::connect`]; after set-up, steady streaming allocates
//! nothing. A connection's write side can be limited ([`MemoryServer::set_accept_limit`]) to
//! model a socket whose send buffer is full.

use crate::robot::Robot;
use crate::session::{ConnId, Session, SessionError};
use crate::shared_robot::SharedRobot;
use lava_config::SimConfig;
use lava_rtde::{StreamBuffer, DEFAULT_MAX_PACKAGE};
use std::cell::RefCell;
use std::io::{self, ErrorKind, Read, Write};
use std::rc::Rc;

/// Bytes a connection's output may hold before its client must read.
const OUTPUT_CAPACITY: usize = 1 << 20;

#[derive(Debug)]
struct Conn {
    session: Session,
    rx: StreamBuffer,
    out: Vec<u8>,
    accept_limit: Option<usize>,
    closed: bool,
}

/// The simulator with in-memory connections.
#[derive(Debug)]
pub struct MemoryServer {
    /// The robot and its inputs' owners, as the socket server shares them.
    pub shared: SharedRobot,
    conns: Vec<Conn>,
}

impl MemoryServer {
    /// A server around a robot of this configuration.
    pub fn new(cfg: SimConfig) -> MemoryServer {
        MemoryServer {
            shared: SharedRobot::new(Robot::new(cfg)),
            conns: Vec::new(),
        }
    }

    /// Opens a connection; returns its index.
    pub fn connect(&mut self) -> usize {
        let id = self.conns.len() as ConnId + 1;
        self.conns.push(Conn {
            session: Session::new(id),
            rx: StreamBuffer::new(64 * 1024, DEFAULT_MAX_PACKAGE),
            out: Vec::with_capacity(OUTPUT_CAPACITY),
            accept_limit: None,
            closed: false,
        });
        self.conns.len() - 1
    }

    /// Takes bytes connection `conn`'s client wrote and handles every whole package. A
    /// protocol violation closes the connection (as the socket server does) and is returned.
    pub fn receive(&mut self, conn: usize, mut bytes: &[u8]) -> Result<(), SessionError> {
        let Some(c) = self.conns.get_mut(conn) else {
            return Ok(());
        };
        while !bytes.is_empty() && !c.closed {
            let spare = c.rx.spare();
            let n = spare.len().min(bytes.len());
            spare[..n].copy_from_slice(&bytes[..n]);
            c.rx.commit(n);
            bytes = &bytes[n..];
            loop {
                let frame = match c.rx.peek() {
                    Ok(Some(f)) => f,
                    Ok(None) => break,
                    Err(e) => {
                        c.closed = true;
                        return Err(e.into());
                    }
                };
                let len = frame.len;
                if let Err(e) = c.session.handle(frame, &mut self.shared, &mut c.out) {
                    c.closed = true;
                    c.session.release(&mut self.shared);
                    return Err(e);
                }
                c.rx.consume(len);
            }
        }
        Ok(())
    }

    /// Advances the robot one period and streams state to every started connection.
    pub fn step(&mut self) -> Result<(), SessionError> {
        self.shared.robot.step();
        for c in self.conns.iter_mut().filter(|c| !c.closed) {
            c.session.pack_state(&self.shared.robot, &mut c.out)?;
        }
        Ok(())
    }

    /// What the server has written to connection `conn` and its client has not read.
    pub fn output(&self, conn: usize) -> &[u8] {
        self.conns.get(conn).map_or(&[], |c| c.out.as_slice())
    }

    /// Drops the first `n` bytes of connection `conn`'s output (its client read them).
    pub fn consume_output(&mut self, conn: usize, n: usize) {
        if let Some(c) = self.conns.get_mut(conn) {
            let n = n.min(c.out.len());
            c.out.drain(..n);
        }
    }

    /// Appends raw bytes to connection `conn`'s output (a malformed package, say).
    pub fn inject(&mut self, conn: usize, bytes: &[u8]) {
        if let Some(c) = self.conns.get_mut(conn) {
            c.out.extend_from_slice(bytes);
        }
    }

    /// Limits how many more bytes connection `conn`'s client may write (None: no limit).
    pub fn set_accept_limit(&mut self, conn: usize, limit: Option<usize>) {
        if let Some(c) = self.conns.get_mut(conn) {
            c.accept_limit = limit;
        }
    }

    /// True once the server closed connection `conn`.
    pub fn is_closed(&self, conn: usize) -> bool {
        self.conns.get(conn).is_none_or(|c| c.closed)
    }

    /// Closes connection `conn` from the client's side (its inputs are released).
    pub fn disconnect(&mut self, conn: usize) {
        if let Some(c) = self.conns.get_mut(conn) {
            c.closed = true;
            c.session.release(&mut self.shared);
        }
    }

    fn accept(&mut self, conn: usize, wanted: usize) -> io::Result<usize> {
        let Some(c) = self.conns.get_mut(conn) else {
            return Err(ErrorKind::NotConnected.into());
        };
        if c.closed {
            return Err(ErrorKind::BrokenPipe.into());
        }
        let n = c.accept_limit.map_or(wanted, |l| l.min(wanted));
        if n == 0 && wanted > 0 {
            return Err(ErrorKind::WouldBlock.into());
        }
        if let Some(l) = c.accept_limit.as_mut() {
            *l -= n;
        }
        Ok(n)
    }
}

/// One connection's client end: reads what the server wrote, writes to the server (which
/// handles the packages at once). Reading with nothing to read is `WouldBlock`, like a
/// non-blocking socket; after the server closed the connection it reads end of stream.
#[derive(Debug, Clone)]
pub struct MemoryStream {
    server: Rc<RefCell<MemoryServer>>,
    conn: usize,
}

impl MemoryStream {
    /// Opens a connection on a shared server.
    pub fn connect(server: &Rc<RefCell<MemoryServer>>) -> MemoryStream {
        let conn = server.borrow_mut().connect();
        MemoryStream {
            server: server.clone(),
            conn,
        }
    }

    /// The connection's index on the server.
    pub fn conn(&self) -> usize {
        self.conn
    }
}

impl Read for MemoryStream {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        let mut s = self.server.borrow_mut();
        let out = s.output(self.conn);
        if out.is_empty() {
            return if s.is_closed(self.conn) {
                Ok(0)
            } else {
                Err(ErrorKind::WouldBlock.into())
            };
        }
        let n = out.len().min(buf.len());
        buf[..n].copy_from_slice(&out[..n]);
        s.consume_output(self.conn, n);
        Ok(n)
    }
}

impl Write for MemoryStream {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        let mut s = self.server.borrow_mut();
        let n = s.accept(self.conn, buf.len())?;
        // A protocol violation closes the connection; the client sees it on its next read.
        let _ = s.receive(self.conn, &buf[..n]);
        Ok(n)
    }

    fn flush(&mut self) -> io::Result<()> {
        Ok(())
    }
}
