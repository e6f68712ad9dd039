//! The interleaved sampling pattern [KH01]: per-pixel randomised local frames.
//!
//! The screen is tiled by an m × m pattern; cell c = (x mod m) + m (y mod m) gets a rotation
//! angle from the Bayer ordering of the cell, so neighbouring pixels get well-spread angles and
//! the blur over the m × m support averages all m² of them. The table is built here once and
//! read by both the GPU kernels (a storage buffer) and the CPU reference, so both use the very
//! same quantised directions.

use crate::technique::{AoParams, Variant};
use std::f64::consts::PI;

/// Directions are stored in units of 1/4096 (`DIR_ONE_SHIFT` in ao_common.glsl).
pub const DIR_ONE: f64 = 4096.0;

/// The rank of each cell of an m × m Bayer matrix (m a power of two), row-major.
pub fn bayer_ranks(m: u32) -> Vec<u32> {
    let mut ranks = vec![0u32];
    let mut side = 1u32;
    while side < m {
        let next = side * 2;
        let mut grown = vec![0u32; (next * next) as usize];
        for y in 0..next {
            for x in 0..next {
                let base = 4 * ranks[((y % side) * side + (x % side)) as usize];
                let quadrant = match (x / side, y / side) {
                    (0, 0) => 0,
                    (1, 0) => 2,
                    (0, 1) => 3,
                    _ => 1,
                };
                grown[(y * next + x) as usize] = base + quadrant;
            }
        }
        ranks = grown;
        side = next;
    }
    ranks
}

/// The frame table for these parameters: `dir_count` directions per pattern cell, each a unit
/// screen vector in 1/4096 units; index `cell * dir_count + j`.
#[derive(Clone, Debug, PartialEq)]
pub struct FrameTable {
    pub pattern: u32,
    pub dir_count: u32,
    pub dirs: Vec<[i32; 2]>,
}

impl FrameTable {
    /// * Grid layouts and line pairs are symmetric under a quarter turn, so cell angles spread
    ///   over [0, π/2): θ_c = (π/2)(rank_c + 1/2)/m².
    /// * The full form of a star technique (HBAO) uses k lines θ_c + jπ/k, and a star is
    ///   symmetric under π/k, so its cell angles spread over [0, π/k).
    /// * `separable-global` uses θ = 0 everywhere: the screen's own x and y axes.
    pub fn new(params: &AoParams) -> FrameTable {
        let m = params.pattern;
        let cells = m * m;
        let star = params.variant == Variant::Full && params.technique.full_is_star();
        let dir_count = if star { params.size } else { 1 };
        let period = if star { PI / params.size as f64 } else { PI / 2.0 };
        let ranks = bayer_ranks(m);
        let mut dirs = Vec::with_capacity((cells * dir_count) as usize);
        for cell in 0..cells as usize {
            let base = if params.variant.global_frame() {
                0.0
            } else {
                period * (ranks[cell] as f64 + 0.5) / cells as f64
            };
            for j in 0..dir_count {
                let theta = base + j as f64 * PI / dir_count as f64;
                dirs.push([(theta.cos() * DIR_ONE).round() as i32, (theta.sin() * DIR_ONE).round() as i32]);
            }
        }
        FrameTable { pattern: m, dir_count, dirs }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bayer_ranks_are_a_permutation() {
        for m in [1, 2, 4, 8] {
            let mut r = bayer_ranks(m);
            r.sort();
            assert_eq!(r, (0..m * m).collect::<Vec<_>>(), "m = {m}");
        }
        assert_eq!(bayer_ranks(2), vec![0, 2, 3, 1]);
    }

    #[test]
    fn directions_are_unit_length_in_fixed_point() {
        let params = AoParams { variant: Variant::Full, technique: crate::Technique::Hbao, size: 7, ..Default::default() };
        let table = FrameTable::new(&params);
        assert_eq!(table.dir_count, 7);
        assert_eq!(table.dirs.len(), 16 * 7);
        for d in &table.dirs {
            let len = ((d[0] as f64).powi(2) + (d[1] as f64).powi(2)).sqrt();
            assert!((len - DIR_ONE).abs() < 1.5, "{d:?}");
        }
    }

    #[test]
    fn global_frame_is_the_screen_axes() {
        let params = AoParams { variant: Variant::SeparableGlobal, ..Default::default() };
        let table = FrameTable::new(&params);
        assert!(table.dirs.iter().all(|d| *d == [4096, 0]));
    }
}
