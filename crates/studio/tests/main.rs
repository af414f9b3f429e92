//! The studio's server over real sockets.
