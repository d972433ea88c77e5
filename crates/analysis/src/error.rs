//! The errors of the analysis: bad input that the command line reports as `error: …` with
//! exit code 1 (CONVENTIONS.md).

/// Why an analysis cannot run. Every message says what was wrong and what to give instead.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AnalysisError {
    /// `to ≤ from`, or a non-finite bound.
    #[error("the span is empty or reversed (from JD {from} to JD {to}, UT); give --to after --from")]
    EmptySpan {
        /// Start, Julian date UT.
        from: f64,
        /// End, Julian date UT.
        to: f64,
    },
    /// A bound outside the astronomy engine's range ([`astro::time::SUPPORTED_YEARS`]).
    #[error("the span reaches {year:.1} (JD {jd}), outside the years -5000 … +5000 the astronomy engine supports")]
    OutOfRange {
        /// The offending Julian date, UT.
        jd: f64,
        /// Its Julian epoch, years.
        year: f64,
    },
    /// A coordinate or vector that is not finite (or a zero normal).
    #[error("{what} must be finite numbers (got {value:?})")]
    NotFinite {
        /// Which input.
        what: &'static str,
        /// What was given.
        value: [f64; 3],
    },
    /// A setting outside its meaningful range.
    #[error("{what} = {value} is not allowed: {why}")]
    BadSetting {
        /// Which setting.
        what: &'static str,
        /// What was given.
        value: f64,
        /// What is allowed.
        why: &'static str,
    },
    /// The target lies inside closed geometry: most rays from it leave through back faces.
    #[error(
        "the target (world {x:.3}, {y:.3}, {z:.3} m) lies inside solid geometry: {back} of {hits} rays cast from it \
         hit the inside (back face) of a surface first; move it onto or above the surface (e.g. raise H a little)"
    )]
    TargetInsideGeometry {
        /// World x, metres.
        x: f64,
        /// World y, metres.
        y: f64,
        /// World z, metres.
        z: f64,
        /// Rays that hit a back face first.
        back: u32,
        /// Rays that hit anything.
        hits: u32,
    },
    /// The plot could not be encoded.
    #[error("could not encode the plot as PNG: {0}")]
    Encode(String),
}
