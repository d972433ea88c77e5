//! Light-and-shadow analysis of a scenery3d scene under the astronomically correct sky.
//!
//! - [`illuminate`]: every interval in a span during which the Sun, the Moon or a planet lights
//!   a point of the model (exact ray casting against the scene's BVH), with the lit fraction of
//!   the disc at both ends and ΔT's uncertainty as a time uncertainty; a per-day calendar view.
//! - [`horizon`]: the horizon the model makes around an observer (highest altitude of geometry
//!   per azimuth) and the azimuths where the Sun and the Moon rise and set over it at the
//!   solstices, equinoxes and lunar standstills; [`plot`] draws it as a panorama PNG.
//!
//! Frames and units follow CONVENTIONS.md: positions in the world frame (x = East, y = North,
//! z = Up, metres), instants as Julian dates in UT1 unless a name says TT, angles in results in
//! degrees (azimuth from true north through east, altitude above the astronomical horizon,
//! apparent = refracted unless a name says airless). Nothing here touches a GPU. The result
//! structs serialise with serde; the command line (`scenery3d illuminate`, `scenery3d horizon`)
//! formats the Julian dates as time strings.

pub mod error;
pub mod geometry;
pub mod horizon;
pub mod illuminate;
pub mod plot;
pub mod terrain;
pub mod track;

pub use error::AnalysisError;
pub use geometry::{Geometry, TargetCheck};
pub use horizon::{horizon_profile, rise_set_points, HorizonProfile, RiseSetPoints};
pub use illuminate::{each_day, lit_intervals, DayLight, IlluminateOptions, Illumination, LitInterval, Target};
pub use plot::{plot_horizon, plot_horizon_png};
