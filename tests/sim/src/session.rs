//! One RTDE client connection, server side, sans-IO.
//!
//! Owns the connection's negotiated protocol version, its output recipe (resolved to
//! [`Source`]s at set-up), its input recipes (ids 1, 2, 3, ... in set-up order, as ur_rtde
//! expects) and whether synchronisation is started. [`Session::handle`] takes one decoded
//! frame and appends exactly one reply (or none, for data and text) to the caller's buffer;
//! [`Session::pack_state`] appends a data package. A package that breaks the protocol returns
//! a [`SessionError`]: the server then sends it as a text message and closes the connection.

use crate::outputs::{self, Source};
use crate::registers::{self, RegisterRef};
use crate::robot::Robot;
use crate::shared_robot::SharedRobot;
use lava_rtde::register_protocol::{cmd, ServoJ, COMMAND_REGISTER};
use lava_rtde::{
    split_names, variables, ClientMessage, ControllerVersion, DecodeError, EncodeError, Frame,
    ProtocolVersion, Recipe, ServerMessage, Value,
};

/// Identifies a connection (for input ownership).
pub type ConnId = u64;

/// A protocol violation by the client.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SessionError {
    /// Bytes that are not a valid package.
    #[error("malformed package: {0}")]
    Malformed(#[from] DecodeError),
    /// Data for a recipe id this connection never set up.
    #[error("data package for input recipe {0}, which this connection has not set up")]
    UnknownRecipe(u8),
    /// An output frequency outside (0, 500] Hz.
    #[error("setup outputs: frequency {0} Hz is outside (0, 500]")]
    BadFrequency(f64),
    /// Set-up after start.
    #[error("{0} while synchronisation is running: pause first")]
    SetupWhileStarted(&'static str),
    /// A reply did not fit the output buffer (cannot happen with the server's buffer).
    #[error("reply does not fit: {0}")]
    Encode(#[from] EncodeError),
}

/// Where one input field goes.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Sink {
    Register(RegisterRef),
    /// An input the simulation does not model (speed slider, digital outputs, ...).
    Ignored,
}

#[derive(Debug, Clone)]
struct InputRecipe {
    recipe: Recipe,
    sinks: Vec<Sink>,
    holds_command: bool,
}

#[derive(Debug, Clone)]
struct OutputRecipe {
    recipe: Recipe,
    sources: Vec<Source>,
    every: u64,
}

/// Server side of one RTDE connection.
#[derive(Debug)]
pub struct Session {
    id: ConnId,
    version: ProtocolVersion,
    output: Option<OutputRecipe>,
    output_failed: bool,
    inputs: Vec<InputRecipe>,
    started: bool,
    scratch: Vec<Value>,
}

const REPLY_LIMIT: usize = 8192;

impl Session {
    /// A new connection. Until the client negotiates, protocol v1 is assumed.
    pub fn new(id: ConnId) -> Session {
        Session {
            id,
            version: ProtocolVersion::V1,
            output: None,
            output_failed: false,
            inputs: Vec::new(),
            started: false,
            scratch: Vec::new(),
        }
    }

    /// The connection id.
    pub fn id(&self) -> ConnId {
        self.id
    }
    /// The protocol version in force.
    pub fn version(&self) -> ProtocolVersion {
        self.version
    }
    /// True once the client sent `S` (and not `P` since).
    pub fn started(&self) -> bool {
        self.started
    }

    /// Handles one frame; a reply, if any, is appended to `out`.
    pub fn handle(
        &mut self,
        frame: Frame<'_>,
        shared: &mut SharedRobot,
        out: &mut Vec<u8>,
    ) -> Result<(), SessionError> {
        let msg = ClientMessage::decode(frame.kind, frame.payload, self.version)?;
        match msg {
            ClientMessage::RequestProtocolVersion { version } => {
                let max = shared.robot.config().max_protocol_version;
                let accepted = match ProtocolVersion::from_number(version) {
                    Some(v) if version <= max => {
                        self.version = v;
                        true
                    }
                    _ => false,
                };
                self.reply(ServerMessage::ProtocolVersionAccepted(accepted), out)
            }
            ClientMessage::GetUrcontrolVersion => {
                let [major, minor, bugfix, build] = shared.robot.config().version;
                let v = ControllerVersion {
                    major,
                    minor,
                    bugfix,
                    build,
                };
                self.reply(ServerMessage::UrcontrolVersion(v), out)
            }
            ClientMessage::Text(t) => {
                tracing::info!(
                    conn = self.id,
                    source = t.source,
                    "client message: {}",
                    t.message
                );
                Ok(())
            }
            ClientMessage::SetupOutputs { frequency, names } => {
                self.setup_outputs(frequency, names, shared, out)
            }
            ClientMessage::SetupInputs { names } => self.setup_inputs(names, shared, out),
            ClientMessage::Start => {
                self.started = !self.output_failed;
                self.reply(ServerMessage::Start(self.started), out)
            }
            ClientMessage::Pause => {
                self.started = false;
                self.reply(ServerMessage::Pause(true), out)
            }
            ClientMessage::Data { recipe_id, payload } => {
                self.apply_input(recipe_id, payload, &mut shared.robot)
            }
        }
    }

    /// Appends a data package of the current state if one is due at this tick.
    pub fn pack_state(&mut self, robot: &Robot, out: &mut Vec<u8>) -> Result<bool, SessionError> {
        let Some(o) = self.output.as_ref().filter(|_| self.started) else {
            return Ok(false);
        };
        if !robot.tick().is_multiple_of(o.every) {
            return Ok(false);
        }
        self.scratch.clear();
        self.scratch
            .extend(o.sources.iter().map(|s| outputs::read(robot, *s)));
        let at = out.len();
        out.resize(at + o.recipe.package_len(), 0);
        let n = o.recipe.encode(&self.scratch, &mut out[at..])?;
        out.truncate(at + n);
        Ok(true)
    }

    /// Releases this connection's inputs (on close).
    pub fn release(&self, shared: &mut SharedRobot) {
        shared.input_owners.retain(|_, owner| *owner != self.id);
    }

    fn reply(&self, msg: ServerMessage<'_>, out: &mut Vec<u8>) -> Result<(), SessionError> {
        let at = out.len();
        out.resize(at + REPLY_LIMIT, 0);
        let n = msg.encode(&mut out[at..], self.version);
        out.truncate(at + n.as_ref().copied().unwrap_or(0));
        n.map(|_| ()).map_err(SessionError::from)
    }

    fn setup_outputs(
        &mut self,
        frequency: Option<f64>,
        names: &str,
        shared: &SharedRobot,
        out: &mut Vec<u8>,
    ) -> Result<(), SessionError> {
        if self.started {
            return Err(SessionError::SetupWhileStarted("setup outputs"));
        }
        let period = shared.robot.config().period_s;
        let f = frequency.unwrap_or(1.0 / period);
        if !(f.is_finite() && f > 0.0 && f <= 500.0) {
            return Err(SessionError::BadFrequency(f));
        }
        let every = ((1.0 / (f * period)).round() as u64).max(1);
        let mut types = String::new();
        let mut fields = Vec::new();
        let mut sources = Vec::new();
        for name in split_names(names) {
            if !types.is_empty() {
                types.push(',');
            }
            match variables::lookup(name) {
                Some(info) => {
                    types.push_str(info.ty.wire_name());
                    fields.push(info.ty);
                    sources.push(outputs::resolve(name, info.ty));
                }
                None => types.push_str("NOT_FOUND"),
            }
        }
        let complete = fields.len() == split_names(names).count();
        self.output_failed = !complete;
        let v2 = self.version == ProtocolVersion::V2;
        self.output = complete.then(|| OutputRecipe {
            recipe: Recipe::new(v2.then_some(1), fields),
            sources,
            every,
        });
        self.reply(
            ServerMessage::SetupOutputs {
                recipe_id: Some(1),
                types: &types,
            },
            out,
        )
    }

    fn setup_inputs(
        &mut self,
        names: &str,
        shared: &mut SharedRobot,
        out: &mut Vec<u8>,
    ) -> Result<(), SessionError> {
        if self.started {
            return Err(SessionError::SetupWhileStarted("setup inputs"));
        }
        let mut types = String::new();
        let mut fields = Vec::new();
        let mut sinks = Vec::new();
        let mut ok = true;
        for name in split_names(names) {
            if !types.is_empty() {
                types.push(',');
            }
            let owner = shared.input_owners.get(name).copied();
            match variables::lookup(name).filter(|i| i.writable) {
                None => {
                    ok = false;
                    types.push_str("NOT_FOUND");
                }
                Some(_) if owner.is_some_and(|o| o != self.id) => {
                    ok = false;
                    types.push_str("IN_USE");
                }
                Some(info) => {
                    types.push_str(info.ty.wire_name());
                    fields.push(info.ty);
                    sinks.push(match registers::parse(name) {
                        Some((true, reg)) => Sink::Register(reg),
                        _ => Sink::Ignored,
                    });
                }
            }
        }
        let mut recipe_id = 0;
        if ok {
            for name in split_names(names) {
                shared.input_owners.insert(name.to_owned(), self.id);
            }
            let holds_command = sinks.contains(&Sink::Register(RegisterRef::Int(COMMAND_REGISTER)));
            recipe_id = u8::try_from(self.inputs.len() + 1).unwrap_or(0);
            self.inputs.push(InputRecipe {
                recipe: Recipe::new(Some(recipe_id), fields),
                sinks,
                holds_command,
            });
        }
        self.reply(
            ServerMessage::SetupInputs {
                recipe_id,
                types: &types,
            },
            out,
        )
    }

    fn apply_input(
        &mut self,
        recipe_id: u8,
        payload: &[u8],
        robot: &mut Robot,
    ) -> Result<(), SessionError> {
        let input = usize::from(recipe_id)
            .checked_sub(1)
            .and_then(|i| self.inputs.get(i))
            .ok_or(SessionError::UnknownRecipe(recipe_id))?;
        input.recipe.check(payload)?;
        let bank = &mut robot.registers.input;
        for (i, sink) in input.sinks.iter().enumerate() {
            let Sink::Register(reg) = *sink else { continue };
            let value = input.recipe.read(payload, i)?;
            match (reg, value) {
                (RegisterRef::Int(r), Value::Int32(x)) => bank.int[r] = x,
                (RegisterRef::Double(r), Value::Double(x)) => bank.double[r] = x,
                (RegisterRef::Bit(r), Value::Bool(b)) => {
                    bank.bits = (bank.bits & !(1u128 << r)) | (u128::from(b) << r)
                }
                (RegisterRef::BitWord(lo), Value::Uint32(w)) => {
                    bank.bits = (bank.bits & !(u128::from(u32::MAX) << lo)) | (u128::from(w) << lo)
                }
                _ => {}
            }
        }
        if input.holds_command {
            let servoj = (bank.int[COMMAND_REGISTER] == cmd::SERVOJ)
                .then(|| ServoJ::from_doubles(&bank.double));
            robot.note_command_written();
            if let Some(target) = servoj {
                robot.queue_servo_target(target);
            }
        }
        Ok(())
    }
}
