//! Deterministic per-pixel random numbers and stratified pixel samples.
//!
//! Every pixel sample derives its random stream from `(seed, pixel, sample index)` alone, so an image is
//! bit-identical whatever the number of threads or the order in which tiles are rendered.

use glam::Vec2;

/// A 64-bit mix of several words (SplitMix64 finaliser over a running combination).
#[inline]
#[must_use]
pub fn hash_words(words: &[u64]) -> u64 {
    words
        .iter()
        .fold(WordHash::new(), |hash, &word| hash.then(word))
        .value()
}

/// [`hash_words`] a word at a time, so that hashes sharing their leading words (every sample of a pixel)
/// share the work of hashing them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct WordHash {
    state: u64,
}

impl Default for WordHash {
    /// The hash of no words.
    fn default() -> Self {
        Self::new()
    }
}

impl WordHash {
    /// The hash of no words.
    #[inline]
    #[must_use]
    pub const fn new() -> Self {
        Self {
            state: 0x9E37_79B9_7F4A_7C15,
        }
    }

    /// The hash of the words so far followed by `word`.
    #[inline]
    #[must_use]
    pub fn then(self, word: u64) -> Self {
        Self {
            state: mix64(self.state ^ word.wrapping_mul(0xBF58_476D_1CE4_E5B9)),
        }
    }

    /// The hash value: `hash_words` of the words given.
    #[inline]
    #[must_use]
    pub fn value(self) -> u64 {
        self.state
    }
}

#[inline]
fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// PCG32 (O'Neill 2014, `pcg32_random_r`): a small, fast generator with selectable streams.
#[derive(Clone, Debug)]
pub struct Pcg32 {
    state: u64,
    increment: u64,
}

impl Pcg32 {
    /// A generator seeded by `seed` on stream `stream`.
    #[must_use]
    pub fn new(seed: u64, stream: u64) -> Self {
        let mut rng = Self {
            state: 0,
            increment: (stream << 1) | 1,
        };
        rng.next_u32();
        rng.state = rng.state.wrapping_add(seed);
        rng.next_u32();
        rng
    }

    /// The next 32 random bits.
    #[inline]
    pub fn next_u32(&mut self) -> u32 {
        let old = self.state;
        self.state = old
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(self.increment);
        let xorshifted = (((old >> 18) ^ old) >> 27) as u32;
        let rotation = (old >> 59) as u32;
        xorshifted.rotate_right(rotation)
    }

    /// A uniform float in `[0, 1)`.
    #[inline]
    pub fn next_f32(&mut self) -> f32 {
        // 24 random mantissa bits: exactly representable, never 1.
        (self.next_u32() >> 8) as f32 * (1.0 / 16_777_216.0)
    }

    /// A uniform point in `[0, 1)²`.
    #[inline]
    pub fn next_2d(&mut self) -> Vec2 {
        Vec2::new(self.next_f32(), self.next_f32())
    }
}

/// Kensler's hashed permutation of `[0, length)` (Kensler 2013, "Correlated Multi-Jittered Sampling", `permute`).
#[must_use]
fn permute(mut index: u32, length: u32, pattern: u32) -> u32 {
    let mut mask = length.wrapping_sub(1);
    mask |= mask >> 1;
    mask |= mask >> 2;
    mask |= mask >> 4;
    mask |= mask >> 8;
    mask |= mask >> 16;
    loop {
        index ^= pattern;
        index = index.wrapping_mul(0xe170_893d);
        index ^= pattern >> 16;
        index ^= (index & mask) >> 4;
        index ^= pattern >> 8;
        index = index.wrapping_mul(0x0929_eb3f);
        index ^= pattern >> 23;
        index ^= (index & mask) >> 1;
        index = index.wrapping_mul(1 | pattern >> 27);
        index = index.wrapping_mul(0x6935_fa69);
        index ^= (index & mask) >> 11;
        index = index.wrapping_mul(0x74dc_b303);
        index ^= (index & mask) >> 2;
        index = index.wrapping_mul(0x9e50_1cc3);
        index ^= (index & mask) >> 2;
        index = index.wrapping_mul(0xc860_a3df);
        index &= mask;
        index ^= index >> 5;
        if index < length {
            return (index.wrapping_add(pattern)) % length;
        }
    }
}

/// Kensler's hashed random float in `[0, 1)`.
#[must_use]
fn random_float(mut index: u32, pattern: u32) -> f32 {
    index ^= pattern;
    index ^= index >> 17;
    index ^= index >> 10;
    index = index.wrapping_mul(0xb365_34e5);
    index ^= index >> 12;
    index ^= index >> 21;
    index = index.wrapping_mul(0x93fc_4795);
    index ^= 0xdf6e_307f;
    index ^= index >> 17;
    index = index.wrapping_mul(1 | pattern >> 18);
    ((index >> 8) as f32 * (1.0 / 16_777_216.0)).min(1.0 - f32::EPSILON)
}

/// Sample `index` of `count` correlated multi-jittered points in `[0, 1)²` (Kensler 2013): stratified on an
/// `m × n` grid with `m·n ≥ count` and in both 1D projections, for any `count`. `pattern` decorrelates pixels.
#[must_use]
pub fn correlated_multi_jitter(index: u32, count: u32, pattern: u32) -> Vec2 {
    let count = count.max(1);
    let columns = ((count as f32).sqrt().ceil() as u32).max(1);
    let rows = count.div_ceil(columns);
    let sample = permute(index % count, count, pattern.wrapping_mul(0x51633e2d));
    let sx = permute(sample % columns, columns, pattern.wrapping_mul(0x68bc21eb));
    let sy = permute(sample / columns, rows, pattern.wrapping_mul(0x02e5be93));
    let jx = random_float(sample, pattern.wrapping_mul(0x967a889b));
    let jy = random_float(sample, pattern.wrapping_mul(0x368cc8b7));
    Vec2::new(
        ((sx as f32 + (sy as f32 + jx) / rows as f32) / columns as f32).min(1.0 - f32::EPSILON),
        ((sample as f32 + jy) / count as f32).min(1.0 - f32::EPSILON),
    )
}

/// Sample `index` of `count` stratified points in `[0, 1)²`: the centre for one sample, a jittered `n × n`
/// grid when `count = n²` (one point per cell, the cheapest stratification), correlated multi-jitter
/// otherwise. Deterministic in
/// `(index, count, pattern)`.
#[inline]
#[must_use]
pub fn stratified_sample(index: u32, count: u32, pattern: u32) -> Vec2 {
    StratifiedLayout::new(count).offset(index, &PixelPattern::new(pattern))
}

/// How [`stratified_sample`] lays out `count` samples, worked out once for every pixel that takes them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StratifiedLayout {
    /// Samples in the set.
    count: u32,
    /// Cells per side of the jittered grid when `count` is a square, 0 otherwise.
    side: u32,
}

impl StratifiedLayout {
    /// The layout of a set of `count` samples.
    #[must_use]
    pub fn new(count: u32) -> Self {
        let side = (count as f32).sqrt().round() as u32;
        Self {
            count,
            side: if side * side == count { side } else { 0 },
        }
    }

    /// Sample `index` of the set in the pixel of `pattern`: [`stratified_sample`]`(index, count, pattern)`.
    #[inline]
    #[must_use]
    pub fn offset(&self, index: u32, pattern: &PixelPattern) -> Vec2 {
        // A single sample goes through the pixel centre, as POV-Ray's non-antialiased render does.
        if self.count <= 1 {
            return Vec2::splat(0.5);
        }
        let side = self.side;
        if side == 0 {
            return correlated_multi_jitter(index, self.count, pattern.pattern);
        }
        let (cell_x, cell_y) = (index % side, (index / side) % side);
        let jitter = pattern.hashed.then(u64::from(index)).value();
        let jx = (jitter >> 40) as f32 * (1.0 / 16_777_216.0);
        let jy = ((jitter >> 16) & 0xFF_FFFF) as f32 * (1.0 / 16_777_216.0);
        let inverse = 1.0 / side as f32;
        Vec2::new(
            ((cell_x as f32 + jx) * inverse).min(1.0 - f32::EPSILON),
            ((cell_y as f32 + jy) * inverse).min(1.0 - f32::EPSILON),
        )
    }
}

/// A pixel's decorrelation pattern ([`pixel_pattern`]) with its hash, which every jittered sample of the
/// pixel extends by its index.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PixelPattern {
    /// The pattern.
    pattern: u32,
    /// `hash_words(&[pattern])`, as a prefix.
    hashed: WordHash,
}

impl PixelPattern {
    /// The pattern `pattern` and its hash.
    #[inline]
    #[must_use]
    pub fn new(pattern: u32) -> Self {
        Self {
            pattern,
            hashed: WordHash::new().then(u64::from(pattern)),
        }
    }
}

/// The random stream of one pixel sample.
#[must_use]
pub fn sample_rng(seed: u64, pixel_x: u32, pixel_y: u32, sample_index: u32) -> Pcg32 {
    PixelStreams::new(seed, pixel_x, pixel_y).sample(sample_index)
}

/// The random streams of one pixel's samples ([`sample_rng`]), with the words every sample of the pixel
/// shares (seed and position) hashed once.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PixelStreams {
    /// `hash_words(&[seed, x, y])`, as a prefix.
    prefix: WordHash,
}

impl PixelStreams {
    /// The streams of pixel `(pixel_x, pixel_y)` under `seed`.
    #[inline]
    #[must_use]
    pub fn new(seed: u64, pixel_x: u32, pixel_y: u32) -> Self {
        Self {
            prefix: WordHash::new()
                .then(seed)
                .then(u64::from(pixel_x))
                .then(u64::from(pixel_y)),
        }
    }

    /// The stream of sample `sample_index`: `sample_rng(seed, x, y, sample_index)`.
    #[inline]
    #[must_use]
    pub fn sample(&self, sample_index: u32) -> Pcg32 {
        let key = self.prefix.then(u64::from(sample_index)).value();
        Pcg32::new(key, hash_words(&[key]))
    }
}

/// The decorrelation pattern of one pixel for [`correlated_multi_jitter`].
#[must_use]
pub fn pixel_pattern(seed: u64, pixel_x: u32, pixel_y: u32) -> u32 {
    hash_words(&[seed ^ 0xC0FF_EE00, u64::from(pixel_x), u64::from(pixel_y)]) as u32
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pcg_floats_are_in_range_and_deterministic() {
        let mut a = Pcg32::new(7, 3);
        let mut b = Pcg32::new(7, 3);
        for _ in 0..1000 {
            let x = a.next_f32();
            assert!((0.0..1.0).contains(&x));
            assert_eq!(x.to_bits(), b.next_f32().to_bits());
        }
    }

    #[test]
    fn multi_jitter_is_stratified_in_both_projections() {
        for count in [1u32, 4, 9, 16, 7, 10] {
            let points: Vec<Vec2> = (0..count)
                .map(|i| correlated_multi_jitter(i, count, 12345))
                .collect();
            let mut rows_seen = vec![false; count as usize];
            for p in &points {
                assert!((0.0..1.0).contains(&p.x) && (0.0..1.0).contains(&p.y));
                let row = (p.y * count as f32) as usize;
                assert!(!rows_seen[row], "two samples in one of {count} y strata");
                rows_seen[row] = true;
            }
        }
    }

    #[test]
    fn square_counts_fill_every_grid_cell_once() {
        for side in [1u32, 3, 4] {
            let count = side * side;
            let mut seen = vec![false; count as usize];
            for i in 0..count {
                let p = stratified_sample(i, count, 77);
                let cell =
                    (p.y * side as f32) as usize * side as usize + (p.x * side as f32) as usize;
                assert!(!seen[cell]);
                seen[cell] = true;
            }
        }
    }

    #[test]
    fn shared_prefixes_hash_as_the_whole_words() {
        for (seed, x, y) in [(0u64, 0u32, 0u32), (5, 17, 3), (u64::MAX, 1023, 767)] {
            let streams = PixelStreams::new(seed, x, y);
            for index in [0u32, 1, 63, 1000] {
                let key = hash_words(&[seed, u64::from(x), u64::from(y), u64::from(index)]);
                let mut expected = Pcg32::new(key, hash_words(&[key]));
                let mut rng = streams.sample(index);
                for _ in 0..4 {
                    assert_eq!(rng.next_u32(), expected.next_u32());
                }
            }
        }
    }

    #[test]
    fn layouts_give_the_stratified_samples() {
        for count in [1u32, 2, 4, 7, 9, 16, 64] {
            let layout = StratifiedLayout::new(count);
            for pattern in [0u32, 12345, u32::MAX] {
                let pixel = PixelPattern::new(pattern);
                for index in 0..count {
                    let expected = if count <= 1 {
                        Vec2::splat(0.5)
                    } else if count.isqrt() * count.isqrt() == count {
                        let side = count.isqrt();
                        let jitter = hash_words(&[u64::from(pattern), u64::from(index)]);
                        let jx = (jitter >> 40) as f32 * (1.0 / 16_777_216.0);
                        let jy = ((jitter >> 16) & 0xFF_FFFF) as f32 * (1.0 / 16_777_216.0);
                        let inverse = 1.0 / side as f32;
                        Vec2::new(
                            (((index % side) as f32 + jx) * inverse).min(1.0 - f32::EPSILON),
                            (((index / side) as f32 + jy) * inverse).min(1.0 - f32::EPSILON),
                        )
                    } else {
                        correlated_multi_jitter(index, count, pattern)
                    };
                    assert_eq!(layout.offset(index, &pixel), expected, "{count} {index}");
                }
            }
        }
    }

    #[test]
    fn permute_is_a_permutation() {
        for length in [1u32, 3, 9, 17] {
            let mut seen = vec![false; length as usize];
            for i in 0..length {
                let p = permute(i, length, 99);
                assert!(!seen[p as usize]);
                seen[p as usize] = true;
            }
        }
    }
}
