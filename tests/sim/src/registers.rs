//! The controller's general-purpose RTDE registers, inputs and outputs.
//!
//! Owns register values and, for each input integer register, the control tick at which an
//! input package last wrote it (the RTDE watchdog watches that). Register indices are 0..48
//! for integers and doubles and 0..128 for bits, as on the real controller.

/// Integer and double registers per direction.
pub const WORD_REGISTERS: usize = 48;

/// One direction's registers.
#[derive(Debug, Clone, PartialEq)]
pub struct RegisterBank {
    /// `*_int_register_N`.
    pub int: [i32; WORD_REGISTERS],
    /// `*_double_register_N`.
    pub double: [f64; WORD_REGISTERS],
    /// `*_bit_register_N`, bit N of the 128.
    pub bits: u128,
}

impl Default for RegisterBank {
    fn default() -> Self {
        RegisterBank {
            int: [0; WORD_REGISTERS],
            double: [0.0; WORD_REGISTERS],
            bits: 0,
        }
    }
}

/// Which register a variable name denotes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RegisterRef {
    /// An integer register.
    Int(usize),
    /// A double register.
    Double(usize),
    /// One bit register.
    Bit(usize),
    /// 32 bit registers as one UINT32, starting at this bit.
    BitWord(usize),
}

/// Parses `input_int_register_7`, `output_bit_registers32_to_63` and the like into
/// (is_input, register).
pub fn parse(name: &str) -> Option<(bool, RegisterRef)> {
    let (input, rest) = if let Some(r) = name.strip_prefix("input_") {
        (true, r)
    } else {
        (false, name.strip_prefix("output_")?)
    };
    let index = |s: &str| s.parse::<usize>().ok();
    if let Some(n) = rest.strip_prefix("int_register_") {
        return index(n)
            .filter(|i| *i < WORD_REGISTERS)
            .map(|i| (input, RegisterRef::Int(i)));
    }
    if let Some(n) = rest.strip_prefix("double_register_") {
        return index(n)
            .filter(|i| *i < WORD_REGISTERS)
            .map(|i| (input, RegisterRef::Double(i)));
    }
    if let Some(n) = rest.strip_prefix("bit_register_") {
        return index(n)
            .filter(|i| *i < 128)
            .map(|i| (input, RegisterRef::Bit(i)));
    }
    if let Some(n) = rest.strip_prefix("bit_registers") {
        let (lo, _) = n.split_once("_to_")?;
        return index(lo)
            .filter(|i| *i == 0 || *i == 32)
            .map(|i| (input, RegisterRef::BitWord(i)));
    }
    None
}

/// Input and output registers with the input write times.
#[derive(Debug, Clone, PartialEq)]
pub struct Registers {
    /// Written by RTDE clients.
    pub input: RegisterBank,
    /// Written by the control program.
    pub output: RegisterBank,
    /// Tick of the last input package that held each input integer register.
    pub int_written_at: [u64; WORD_REGISTERS],
}

impl Default for Registers {
    fn default() -> Self {
        Registers {
            input: RegisterBank::default(),
            output: RegisterBank::default(),
            int_written_at: [0; WORD_REGISTERS],
        }
    }
}
