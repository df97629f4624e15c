//! Protocol and controller versions.

/// The RTDE protocol version in force on a connection.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ProtocolVersion {
    /// Version 1 (CB3 before 3.3): no output frequency, no recipe ids on outputs.
    V1,
    /// Version 2: output frequency, recipe ids, text messages with a source.
    V2,
}

impl ProtocolVersion {
    /// The number on the wire.
    pub const fn number(self) -> u16 {
        match self {
            ProtocolVersion::V1 => 1,
            ProtocolVersion::V2 => 2,
        }
    }

    /// The version with this number, if the codec speaks it.
    pub const fn from_number(n: u16) -> Option<ProtocolVersion> {
        match n {
            1 => Some(ProtocolVersion::V1),
            2 => Some(ProtocolVersion::V2),
            _ => None,
        }
    }
}

/// The controller software version (the `v` reply): e.g. 5.11.1.108318.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub struct ControllerVersion {
    /// Major version: 3 for CB3, 5 for e-Series.
    pub major: u32,
    /// Minor version.
    pub minor: u32,
    /// Bug-fix version.
    pub bugfix: u32,
    /// Build number.
    pub build: u32,
}

impl ControllerVersion {
    /// True for an e-Series controller, which streams outputs at up to 500 Hz.
    pub const fn is_e_series(&self) -> bool {
        self.major > 3
    }
}
