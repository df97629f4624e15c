//! [`ShmSource`]: camera frames over iceoryx2, read in place from shared memory.
//!
//! Invariant: [`ShmSource::poll`] drains the subscriber and keeps only the newest sample,
//! which stays loaned (and its shared memory untouched by the publisher) until dropped.

use super::{FrameSource, SourceError, SourceFrame};
use iceoryx2::prelude::ipc;
use lava_msg::ports::{IpcNode, IpcSubscriber};
use lava_msg::CameraFrame;

/// A received frame sample.
pub type ShmSample = iceoryx2::sample::Sample<ipc::Service, CameraFrame, ()>;

/// Frames from an iceoryx2 service.
#[derive(Debug)]
pub struct ShmSource {
    service: String,
    node: IpcNode,
    subscriber: IpcSubscriber<CameraFrame>,
}

fn open_error(service: &str, e: impl std::fmt::Display) -> SourceError {
    SourceError::Open {
        what: format!("iceoryx2 service {service}"),
        message: e.to_string(),
    }
}

impl ShmSource {
    /// Subscribes to `service`.
    pub fn open(service: &str) -> Result<ShmSource, SourceError> {
        let node = lava_msg::ports::node().map_err(|e| open_error(service, e))?;
        let subscriber = lava_msg::ports::frame_subscriber(&node, service)
            .map_err(|e| open_error(service, e))?;
        Ok(ShmSource {
            service: service.to_owned(),
            node,
            subscriber,
        })
    }
}

impl FrameSource for ShmSource {
    fn poll(&mut self) -> Result<Option<SourceFrame>, SourceError> {
        let mut newest = None;
        loop {
            match self.subscriber.receive() {
                Ok(Some(s)) => newest = Some(s),
                Ok(None) => break,
                Err(e) => {
                    return Err(SourceError::Read {
                        what: self.describe(),
                        message: format!("{e:?}"),
                    })
                }
            }
        }
        Ok(newest.map(SourceFrame::Shm))
    }

    fn reopen(&mut self) -> Result<(), SourceError> {
        self.subscriber = lava_msg::ports::frame_subscriber(&self.node, &self.service)
            .map_err(|e| open_error(&self.service, e))?;
        Ok(())
    }

    fn describe(&self) -> String {
        format!("iceoryx2 service {}", self.service)
    }
}
