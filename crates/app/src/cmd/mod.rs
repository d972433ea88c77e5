//! One module per subcommand.

pub mod events;
pub mod horizon;
pub mod illuminate;
pub mod info;
pub mod list;
pub mod render;
pub mod sky;
