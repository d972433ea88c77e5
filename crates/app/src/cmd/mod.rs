//! One module per subcommand.

pub mod events;
pub mod horizon;
pub mod illuminate;
pub mod info;
pub mod list;
pub mod load_args;
pub mod output;
pub mod place;
pub mod render;
pub mod sky;
