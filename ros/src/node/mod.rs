//! The ROS 2 node: parameters and the ROS command line ([`params`],
//! [`args`], [`config`]), the messages ([`msgs`]), the inputs and their
//! checks ([`inputs`]), the frames tf2 connects ([`tf`]), the pure cycle
//! that turns them into advice ([`cycle`]: each wing's state, `wing`,
//! mapped to the messages by `publish`) and the sweet spots it is
//! published with ([`sweet_spot`]), its `diagnostics`, its `lifecycle`
//! when managed (`managed`), and its life on DDS ([`ros`]), secured or
//! not (`security`): its clock (`clock`), the threads its cycles run on
//! (`worker`), what they cost (`scale`) and its `watchdog`.

pub mod args;
pub(crate) mod clock;
pub mod config;
pub mod cycle;
pub(crate) mod dds;
pub(crate) mod diagnostics;
pub(crate) mod error;
pub(crate) mod flight_path;
pub mod inputs;
pub(crate) mod lifecycle;
pub mod logging;
pub(crate) mod managed;
pub mod msgs;
pub(crate) mod optimizer;
pub mod params;
mod publish;
pub mod replay;
mod report;
pub mod ros;
pub(crate) mod scale;
pub(crate) mod security;
pub mod sim;
pub mod sweet_spot;
pub mod tf;
pub mod topics;
pub(crate) mod watchdog;
mod wing;
pub(crate) mod worker;
