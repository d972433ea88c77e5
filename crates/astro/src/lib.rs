//! Astronomy for scenery3d: pure computation, no rendering dependencies.
//!
//! Present so far: civil calendars and Julian dates ([`calendar`]), the time strings of
//! CONVENTIONS.md ([`time`]) and ΔT with its uncertainty ([`delta_t`]). The rest of the engine (ΔT, Earth orientation, ephemerides,
//! photometry, events, stars, the light model) is issue 3's remaining work; its reference data
//! is already in `tests/data` and `data/` (see `tools/astro-reference`, `tools/hipparcos`,
//! `tools/ephemeris-data`).

pub mod atmosphere;
pub mod calendar;
pub mod chebyshev;
pub mod delta_t;
pub mod ephem;
pub mod events;
pub mod light;
pub mod orientation;
pub mod photometry;
pub mod search;
pub mod series;
pub mod sky;
pub mod stars;
pub mod time;
pub mod topocentric;
pub mod trig;
pub mod vsop_correction;
