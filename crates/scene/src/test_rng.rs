//! A reproducible pseudo-random source for the crate's unit tests: Marsaglia's xorshift64
//! ("Xorshift RNGs", J. Stat. Software 8(14), 2003; shifts 13, 7, 17).

/// A generator of the xorshift64 sequence from `seed` (non-zero): each call steps the state
/// and returns it.
pub(crate) fn xorshift64(seed: u64) -> impl FnMut() -> u64 {
    let mut x = seed;
    move || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        x
    }
}
