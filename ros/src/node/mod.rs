//! The ROS 2 node: parameters and the ROS command line ([`params`],
//! [`args`], [`config`]), the messages ([`msgs`]), the inputs and their
//! checks ([`inputs`]), the pure cycle that turns them into advice
//! ([`cycle`]), and its life on DDS ([`ros`]), secured or not
//! ([`security`]): its clock ([`clock`]), the threads its cycles run on
//! ([`worker`]), what they cost ([`scale`]) and its [`watchdog`].

pub mod args;
pub mod clock;
pub mod config;
pub mod cycle;
pub mod inputs;
pub mod logging;
pub mod msgs;
pub mod optimizer;
pub mod params;
pub mod replay;
pub mod ros;
pub mod scale;
pub mod security;
pub mod sim;
pub mod topics;
pub mod watchdog;
pub mod worker;
