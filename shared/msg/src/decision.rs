//! [`DecisionPicture`]: one decision of `lava-vision` as the operator sees it — the frame it
//! came from with the decision drawn over it (TargetNet's masks, the bowl, the subregion, the
//! target and the stroke), the primitive and its parameters, and whether it was published or
//! waits for the operator's approval (vision -> panel).
//!
//! Invariants: fixed size, no pointer; the image is [`FRAME_WIDTH`] x [`FRAME_HEIGHT`] RGB
//! like [`crate::CameraFrame`]; `status` and `pick` are plain integers. [`publish_decision`]
//! writes the picture straight into a loaned shared-memory sample (no 900 kB copy on the
//! stack).

use crate::frame::{FRAME_BYTES, FRAME_HEIGHT, FRAME_WIDTH};
use crate::header::Header;
use crate::ports::IpcPublisher;
use iceoryx2::prelude::ZeroCopySend;

/// [`DecisionPicture::status`]: the command was published.
pub const STATUS_PUBLISHED: u32 = 1;
/// [`DecisionPicture::status`]: the bite waits for the operator's approval.
pub const STATUS_AWAITING_APPROVAL: u32 = 2;

/// [`DecisionPicture::pick`]: no piece was chosen.
pub const PICK_NONE: u32 = 0;
/// [`DecisionPicture::pick`]: the chosen piece is this decision's target.
pub const PICK_TAKEN: u32 = 1;
/// [`DecisionPicture::pick`]: the chosen point is on no piece vision found.
pub const PICK_NOT_FOUND: u32 = 2;

/// What a decision picture says besides its image.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct DecisionMeta {
    /// Sequence = the proposal's id; capture = the frame's capture.
    pub header: Header,
    /// The command's sequence (0 while awaiting approval).
    pub command_sequence: u64,
    /// [`STATUS_PUBLISHED`] or [`STATUS_AWAITING_APPROVAL`].
    pub status: u32,
    /// A [`crate::CommandKind`] number.
    pub kind: u32,
    /// The command's parameters.
    pub params: [f64; 3],
    /// [`PICK_NONE`], [`PICK_TAKEN`] or [`PICK_NOT_FOUND`].
    pub pick: u32,
    /// Frame capture -> decision, ns.
    pub latency_ns: u64,
}

/// One decision with its picture.
#[derive(ZeroCopySend)]
#[repr(C)]
pub struct DecisionPicture {
    /// Sequence = the proposal's id; capture = the frame's capture; publish = when sent.
    pub header: Header,
    /// The command's sequence (0 while awaiting approval).
    pub command_sequence: u64,
    /// Frame capture -> decision, ns.
    pub latency_ns: u64,
    /// The command's parameters.
    pub params: [f64; 3],
    /// [`STATUS_PUBLISHED`] or [`STATUS_AWAITING_APPROVAL`].
    pub status: u32,
    /// A [`crate::CommandKind`] number.
    pub kind: u32,
    /// [`PICK_NONE`], [`PICK_TAKEN`] or [`PICK_NOT_FOUND`].
    pub pick: u32,
    /// Zero.
    pub reserved: u32,
    /// The frame with the decision drawn over it, RGB, row-major.
    pub rgb: [u8; FRAME_BYTES],
}

impl DecisionPicture {
    /// Everything but the image.
    pub fn meta(&self) -> DecisionMeta {
        DecisionMeta {
            header: self.header,
            command_sequence: self.command_sequence,
            status: self.status,
            kind: self.kind,
            params: self.params,
            pick: self.pick,
            latency_ns: self.latency_ns,
        }
    }
}

impl std::fmt::Debug for DecisionPicture {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("DecisionPicture")
            .field("meta", &self.meta())
            .finish_non_exhaustive()
    }
}

/// Why a decision picture was not sent.
#[derive(Debug, thiserror::Error)]
pub enum DecisionPublishError {
    /// The image is not 640 x 480 RGB.
    #[error("a decision picture needs {FRAME_BYTES} bytes of RGB ({FRAME_WIDTH} x {FRAME_HEIGHT}), got {0}")]
    WrongSize(usize),
    /// No shared-memory sample could be loaned.
    #[error("loan: {0}")]
    Loan(String),
    /// The sample could not be sent.
    #[error("send: {0}")]
    Send(String),
}

/// Writes `meta` and `rgb` into a loaned sample and sends it.
pub fn publish_decision(
    publisher: &IpcPublisher<DecisionPicture>,
    meta: &DecisionMeta,
    rgb: &[u8],
) -> Result<(), DecisionPublishError> {
    if rgb.len() != FRAME_BYTES {
        return Err(DecisionPublishError::WrongSize(rgb.len()));
    }
    let mut sample = publisher
        .loan_uninit()
        .map_err(|e| DecisionPublishError::Loan(format!("{e:?}")))?;
    let p = sample.payload_mut().as_mut_ptr();
    let mut header = meta.header;
    header.publish_ns = crate::clock::now_ns();
    // SAFETY: `p` points to the loaned, aligned, uninitialised DecisionPicture in shared
    // memory, which this thread owns exclusively until `assume_init`. Every field is written
    // through `addr_of_mut!` (no reference to uninitialised memory), the image with one copy
    // of exactly FRAME_BYTES bytes (checked above), so the sample is fully initialised when
    // `assume_init` runs.
    let sample = unsafe {
        std::ptr::addr_of_mut!((*p).header).write(header);
        std::ptr::addr_of_mut!((*p).command_sequence).write(meta.command_sequence);
        std::ptr::addr_of_mut!((*p).latency_ns).write(meta.latency_ns);
        std::ptr::addr_of_mut!((*p).params).write(meta.params);
        std::ptr::addr_of_mut!((*p).status).write(meta.status);
        std::ptr::addr_of_mut!((*p).kind).write(meta.kind);
        std::ptr::addr_of_mut!((*p).pick).write(meta.pick);
        std::ptr::addr_of_mut!((*p).reserved).write(0);
        std::ptr::copy_nonoverlapping(
            rgb.as_ptr(),
            std::ptr::addr_of_mut!((*p).rgb).cast::<u8>(),
            FRAME_BYTES,
        );
        sample.assume_init()
    };
    sample
        .send()
        .map(|_| ())
        .map_err(|e| DecisionPublishError::Send(format!("{e:?}")))
}
