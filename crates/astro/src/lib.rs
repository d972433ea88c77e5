//! Astronomy for scenery3d: pure computation, no rendering dependencies.
//!
//! Time scales and calendars ([`calendar`], [`time`]), ΔT with its uncertainty ([`delta_t`]),
//! Earth orientation ([`orientation`]), the Sun, the Moon and the planets ([`series`],
//! [`vsop_correction`], [`ephem`]), places for an observer ([`topocentric`], [`sky`]),
//! brightness ([`photometry`]), events ([`events`], [`search`]), the Hipparcos stars
//! ([`stars`]), Stellarium's light model ([`light`]) and the clear sky's scattered light
//! ([`atmosphere`]). Models, frames and measured accuracy: `docs/ASTRONOMY.md`; the data's
//! sources: `tools/astro-reference`, `tools/hipparcos`, `tools/ephemeris-data`.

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
pub mod track;
pub mod trig;
pub mod utc;
pub mod vsop_correction;
