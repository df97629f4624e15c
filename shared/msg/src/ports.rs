//! Opening LAVA's iceoryx2 ports with one set of service settings, so that every process
//! opens compatible services.
//!
//! Invariant: publishers and subscribers of one service are always created through
//! [`publisher`] and [`subscriber`], with the same buffer and history settings.

use iceoryx2::port::publisher::Publisher;
use iceoryx2::port::subscriber::Subscriber;
use iceoryx2::prelude::*;
use iceoryx2::service::builder::publish_subscribe::{
    PublishSubscribeCreateError, PublishSubscribeOpenError, PublishSubscribeOpenOrCreateError,
};
use std::fmt::Debug;
use thiserror::Error;

/// A publisher of `T` between processes.
pub type IpcPublisher<T> = Publisher<ipc::Service, T, ()>;
/// A subscriber of `T` between processes.
pub type IpcSubscriber<T> = Subscriber<ipc::Service, T, ()>;
/// An iceoryx2 node between processes.
pub type IpcNode = Node<ipc::Service>;

/// Samples a subscriber buffers (the newest win when it overflows).
pub const SUBSCRIBER_BUFFER: usize = 16;
/// Publishers a service admits (a restarted publisher may overlap a dead one until cleanup).
pub const MAX_PUBLISHERS: usize = 4;
/// Subscribers a service admits.
pub const MAX_SUBSCRIBERS: usize = 8;

/// An iceoryx2 step that failed.
#[derive(Debug, Error)]
#[error("iceoryx2 {step} for `{service}`: {message}")]
pub struct PortOpenError {
    /// Which step.
    pub step: &'static str,
    /// The service (empty for the node).
    pub service: String,
    /// iceoryx2's error.
    pub message: String,
}

fn err(step: &'static str, service: &str, e: impl Debug) -> PortOpenError {
    PortOpenError {
        step,
        service: service.to_owned(),
        message: format!("{e:?}"),
    }
}

type Factory<T> =
    iceoryx2::service::port_factory::publish_subscribe::PortFactory<ipc::Service, T, ()>;

/// Opens or creates service `name` with `open`; when it hangs in creation because a killed
/// process left it half-created, removes that orphan ([`crate::orphan`]) and tries once more.
fn open_or_create<T: Debug + ZeroCopySend + 'static>(
    name: &str,
    open: impl Fn() -> Result<Factory<T>, PublishSubscribeOpenOrCreateError>,
) -> Result<Factory<T>, PortOpenError> {
    match open() {
        Err(e) if hangs_in_creation(&e) => {
            let removed = crate::orphan::remove_orphaned_creation(name)
                .map_err(|io| err("remove orphaned service", name, io))?;
            if removed.is_empty() {
                return Err(err("open or create service", name, e));
            }
            tracing::warn!(service = name, files = ?removed, "removed a service a killed process left half-created");
            open().map_err(|e| err("open or create service (after removing an orphan)", name, e))
        }
        other => other.map_err(|e| err("open or create service", name, e)),
    }
}

fn hangs_in_creation(e: &PublishSubscribeOpenOrCreateError) -> bool {
    matches!(
        e,
        PublishSubscribeOpenOrCreateError::PublishSubscribeOpenError(
            PublishSubscribeOpenError::HangsInCreation
        ) | PublishSubscribeOpenOrCreateError::PublishSubscribeCreateError(
            PublishSubscribeCreateError::HangsInCreation
        )
    )
}

/// A node for this process.
pub fn node() -> Result<IpcNode, PortOpenError> {
    NodeBuilder::new()
        .create::<ipc::Service>()
        .map_err(|e| err("node", "", e))
}

fn service<T: Debug + ZeroCopySend + 'static>(
    node: &IpcNode,
    name: &str,
) -> Result<
    iceoryx2::service::port_factory::publish_subscribe::PortFactory<ipc::Service, T, ()>,
    PortOpenError,
> {
    let service_name = ServiceName::new(name).map_err(|e| err("service name", name, e))?;
    open_or_create(name, || {
        node.service_builder(&service_name)
            .publish_subscribe::<T>()
            .subscriber_max_buffer_size(SUBSCRIBER_BUFFER)
            .enable_safe_overflow(true)
            .max_publishers(MAX_PUBLISHERS)
            .max_subscribers(MAX_SUBSCRIBERS)
            .open_or_create()
    })
}

/// A publisher on service `name`.
pub fn publisher<T: Debug + ZeroCopySend + 'static>(
    node: &IpcNode,
    name: &str,
) -> Result<IpcPublisher<T>, PortOpenError> {
    service::<T>(node, name)?
        .publisher_builder()
        .create()
        .map_err(|e| err("publisher", name, e))
}

/// A subscriber on service `name`, connected to the publishers present now.
pub fn subscriber<T: Debug + ZeroCopySend + 'static>(
    node: &IpcNode,
    name: &str,
) -> Result<IpcSubscriber<T>, PortOpenError> {
    service::<T>(node, name)?
        .subscriber_builder()
        .buffer_size(SUBSCRIBER_BUFFER)
        .create()
        .map_err(|e| err("subscriber", name, e))
}

/// Frames a frame subscriber buffers (vision wants the newest; older ones are dropped).
pub const FRAME_BUFFER: usize = 2;
/// Subscribers a frame service admits (vision, a recorder, a test).
pub const FRAME_SUBSCRIBERS: usize = 4;
/// Publishers a frame service admits (the camera, or the simulator, plus a restarted one).
pub const FRAME_PUBLISHERS: usize = 2;

fn image_service<T: Debug + ZeroCopySend + 'static>(
    node: &IpcNode,
    name: &str,
) -> Result<
    iceoryx2::service::port_factory::publish_subscribe::PortFactory<ipc::Service, T, ()>,
    PortOpenError,
> {
    let service_name = ServiceName::new(name).map_err(|e| err("service name", name, e))?;
    open_or_create(name, || {
        node.service_builder(&service_name)
            .publish_subscribe::<T>()
            .subscriber_max_buffer_size(FRAME_BUFFER)
            .history_size(0)
            .enable_safe_overflow(true)
            .max_publishers(FRAME_PUBLISHERS)
            .max_subscribers(FRAME_SUBSCRIBERS)
            .open_or_create()
    })
}

fn frame_service(
    node: &IpcNode,
    name: &str,
) -> Result<
    iceoryx2::service::port_factory::publish_subscribe::PortFactory<
        ipc::Service,
        crate::CameraFrame,
        (),
    >,
    PortOpenError,
> {
    image_service::<crate::CameraFrame>(node, name)
}

/// A decision-picture publisher on service `name` (image settings: one loan at a time).
pub fn decision_publisher(
    node: &IpcNode,
    name: &str,
) -> Result<IpcPublisher<crate::decision::DecisionPicture>, PortOpenError> {
    image_service(node, name)?
        .publisher_builder()
        .max_loaned_samples(1)
        .create()
        .map_err(|e| err("publisher", name, e))
}

/// A decision-picture subscriber on service `name`.
pub fn decision_subscriber(
    node: &IpcNode,
    name: &str,
) -> Result<IpcSubscriber<crate::decision::DecisionPicture>, PortOpenError> {
    image_service(node, name)?
        .subscriber_builder()
        .buffer_size(FRAME_BUFFER)
        .create()
        .map_err(|e| err("subscriber", name, e))
}

/// A camera-frame publisher on service `name` (one loan at a time: each frame is written in
/// place in shared memory and sent).
pub fn frame_publisher(
    node: &IpcNode,
    name: &str,
) -> Result<IpcPublisher<crate::CameraFrame>, PortOpenError> {
    frame_service(node, name)?
        .publisher_builder()
        .max_loaned_samples(1)
        .create()
        .map_err(|e| err("publisher", name, e))
}

/// A camera-frame subscriber on service `name`.
pub fn frame_subscriber(
    node: &IpcNode,
    name: &str,
) -> Result<IpcSubscriber<crate::CameraFrame>, PortOpenError> {
    frame_service(node, name)?
        .subscriber_builder()
        .buffer_size(FRAME_BUFFER)
        .create()
        .map_err(|e| err("subscriber", name, e))
}
