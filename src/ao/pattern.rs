//! The interleaved sampling pattern \[KH01\]: per-pixel randomised local frames.
//!
//! The screen is tiled by an m × m pattern; cell c = (x mod m) + m (y mod m) gets a rotation
//! angle from the Bayer ordering of the cell, so neighbouring pixels get well-spread angles and
//! the blur over the m × m support averages all m² of them. The table is built here once and
//! read by both the GPU kernels (a uniform texel buffer) and the CPU reference, so both use the
//! very same quantised directions.
//!
//! How the m² angles are spread depends on what the variant's taps are laid out as: a layout
//! that a rotation by α maps onto itself needs its angles over [0, α) only, and one that only a
//! half turn maps onto itself needs them over [0, π), or one diagonal family is never probed and
//! a scene's AO differs from its mirror image's ([`FrameLayout`]).

use super::technique::{AoParams, Variant};
use super::temporal::frame_rotation;
use std::f64::consts::PI;

/// Directions are stored in units of 2^-DIR_ONE_SHIFT = 1/4096 (build.rs's `TAPS` table, which
/// the GLSL's tap arithmetic reads too).
pub const DIR_ONE: f64 = (1u32 << super::layout::DIR_ONE_SHIFT) as f64;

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

/// What a variant's taps are laid out as, and so which angles its frames need.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FrameLayout {
    /// The k×k grid of the full form, or the cross of two lines (the naive and polar forms): a
    /// quarter turn maps either onto itself, so θ_c = (π/2)(rank_c + ½)/m².
    QuarterTurn,
    /// One line (single-axis): a half turn maps it onto itself, so θ_c = π (rank_c + ½)/m².
    HalfTurn,
    /// The cross of p, plus its neighbours' x lines (the transports): the crosses spread over
    /// [0, π/2) as for [`FrameLayout::QuarterTurn`], all m² of them distinct, and the x arm of a
    /// cell of odd rank is the cross's other arm, θ_c + π/2, so that the neighbours' x lines
    /// cover [0, π) (two per π/8 sector for m = 4).
    CrossWithLines,
    /// The full form of a star technique: k lines θ_c + jπ/k; a star is symmetric under π/k,
    /// so θ_c = (π/k)(rank_c + ½)/m².
    Star { lines: u32 },
    /// `separable-global`: θ = 0 everywhere, the screen's own x and y axes.
    Global,
}

impl FrameLayout {
    pub fn of(params: &AoParams) -> FrameLayout {
        match params.variant {
            Variant::Full if params.technique.full_is_star() => FrameLayout::Star { lines: params.size },
            Variant::Full | Variant::SeparableNaive | Variant::SeparablePolar => FrameLayout::QuarterTurn,
            Variant::Separable | Variant::SeparableWholeLines => FrameLayout::CrossWithLines,
            Variant::SeparableGlobal => FrameLayout::Global,
            Variant::SingleAxis | Variant::SingleAxis2k => FrameLayout::HalfTurn,
        }
    }

    /// Directions per pattern cell.
    pub fn dir_count(self) -> u32 {
        match self {
            FrameLayout::Star { lines } => lines,
            _ => 1,
        }
    }

    /// The smallest rotation that maps the layout's set of frames onto itself: what a frame of
    /// a sequence rotates within ([`FrameTable::new`]). The cross with lines spreads its crosses
    /// over a quarter turn and its x lines over a half turn, and a rotation of all of them by the
    /// same angle keeps both. The global frame is the screen's own axes by definition (what
    /// Fig. 2 shows), so it does not turn: 0.
    pub fn symmetry_period(self) -> f64 {
        match self {
            FrameLayout::QuarterTurn | FrameLayout::CrossWithLines => 0.5 * PI,
            FrameLayout::HalfTurn => PI,
            FrameLayout::Star { lines } => PI / lines as f64,
            FrameLayout::Global => 0.0,
        }
    }

    /// The x axis of a cell of Bayer rank `rank` out of `cells`, in radians.
    pub fn cell_angle(self, rank: u32, cells: u32) -> f64 {
        let spread = (rank as f64 + 0.5) / cells as f64;
        match self {
            FrameLayout::QuarterTurn => 0.5 * PI * spread,
            FrameLayout::HalfTurn => PI * spread,
            FrameLayout::CrossWithLines => 0.5 * PI * (spread + (rank % 2) as f64),
            FrameLayout::Star { lines } => PI / lines as f64 * spread,
            FrameLayout::Global => 0.0,
        }
    }
}

/// The frame table for these parameters: `dir_count` directions per pattern cell, each a unit
/// screen vector in 1/4096 units; index `cell * dir_count + j`. Direction j of a star is
/// θ_c + jπ/k. Frame n of a sequence (`frame_index`) rotates every direction by
/// u_n · period, u_n the golden-ratio sequence of [`frame_rotation`] and period the layout's
/// [`FrameLayout::symmetry_period`]: the table of each frame is the table of frame 0 turned
/// rigidly, so every property of its spread holds at every index, and over frames each pixel's
/// directions fill the period evenly.
#[derive(Clone, Debug, PartialEq)]
pub struct FrameTable {
    pub pattern: u32,
    pub dir_count: u32,
    pub dirs: Vec<[i32; 2]>,
}

impl FrameTable {
    pub fn new(params: &AoParams) -> FrameTable {
        let layout = FrameLayout::of(params);
        let m = params.pattern;
        let cells = m * m;
        let dir_count = layout.dir_count();
        let ranks = bayer_ranks(m);
        let rotation = frame_rotation(params.frame_index) * layout.symmetry_period();
        let mut dirs = Vec::with_capacity((cells * dir_count) as usize);
        for cell in 0..cells as usize {
            let base = layout.cell_angle(ranks[cell], cells) + rotation;
            for j in 0..dir_count {
                let theta = base + j as f64 * PI / dir_count as f64;
                dirs.push([(theta.cos() * DIR_ONE).round() as i32, (theta.sin() * DIR_ONE).round() as i32]);
            }
        }
        FrameTable { pattern: m, dir_count, dirs }
    }

    /// The orientations (mod π, in [0, π)) of every line a pixel of cell `cell` walks itself:
    /// the star's lines, the single axis, or both arms of the cross; the first is its x axis.
    pub fn own_line_orientations(&self, variant: Variant, cell: usize) -> Vec<f64> {
        let dirs = &self.dirs[cell * self.dir_count as usize..(cell + 1) * self.dir_count as usize];
        let angle = |d: &[i32; 2]| (d[1] as f64).atan2(d[0] as f64).rem_euclid(PI);
        let mut out: Vec<f64> = dirs.iter().map(angle).collect();
        let cross = !matches!(variant, Variant::SingleAxis | Variant::SingleAxis2k) && self.dir_count == 1;
        if cross {
            out.push((angle(&dirs[0]) + 0.5 * PI).rem_euclid(PI));
        }
        out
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

    /// How many of `angles` fall in each of the eight π/8 sectors of the half turn.
    fn sector_counts(angles: &[f64]) -> Vec<usize> {
        let sector = PI / 8.0;
        (0..8).map(|s| angles.iter().filter(|&&a| ((a / sector).floor() as usize).min(7) == s).count()).collect()
    }

    /// Frame indices the per-frame tests run at: the first frames, a few later ones, the last.
    const INDICES: [u32; 9] = [0, 1, 2, 3, 5, 8, 13, 63, crate::ao::temporal::FRAME_SEQUENCE_PERIOD - 1];

    /// The sectors are counted from the frame's rotation: a table turned rigidly covers the half
    /// turn as evenly as it did, measured from where the turn put it.
    #[test]
    fn every_variants_lines_cover_the_half_turn_evenly_at_every_frame_index() {
        for technique in crate::Technique::ALL {
            for variant in Variant::all_for(technique).filter(|v| !v.global_frame()) {
                for size in [5, 11, 21] {
                    for frame_index in INDICES {
                        let params = AoParams { technique, variant, size, pattern: 4, frame_index, ..Default::default() };
                        let table = FrameTable::new(&params);
                        let rotation = frame_rotation(frame_index) * FrameLayout::of(&params).symmetry_period();
                        let unturned = |a: f64| (a - rotation).rem_euclid(PI);
                        let own: Vec<f64> = (0..16).flat_map(|c| table.own_line_orientations(variant, c)).map(unturned).collect();
                        let counts = sector_counts(&own);
                        let (lo, hi) = (*counts.iter().min().unwrap(), *counts.iter().max().unwrap());
                        assert!(lo > 0 && hi - lo <= 1, "{technique} {variant} k={size} frame {frame_index}: own lines per π/8 sector {counts:?}");
                        // The transports also read their neighbours' x lines: those must cover the
                        // half turn too, not only the crosses they belong to.
                        if FrameLayout::of(&params) == FrameLayout::CrossWithLines {
                            let x: Vec<f64> = (0..16).map(|c| unturned(table.own_line_orientations(variant, c)[0])).collect();
                            assert_eq!(sector_counts(&x), vec![2; 8], "{technique} {variant} frame {frame_index}: x lines per π/8 sector");
                        }
                    }
                }
            }
        }
    }

    /// Frame n's table is frame 0's turned by u_n times the layout's period, direction for
    /// direction (within the 1/4096 quantisation), and frame 0 is not turned at all.
    #[test]
    fn a_frame_of_a_sequence_is_the_first_frame_turned() {
        assert_eq!(frame_rotation(0), 0.0);
        for (technique, variant) in [(crate::Technique::Crytek, Variant::SeparablePolar), (crate::Technique::Hbao, Variant::Full), (crate::Technique::Vo, Variant::Separable), (crate::Technique::Gtao, Variant::SingleAxis), (crate::Technique::Crytek, Variant::SeparableGlobal)] {
            let first = FrameTable::new(&AoParams { technique, variant, ..Default::default() });
            for frame_index in INDICES {
                let params = AoParams { technique, variant, frame_index, ..Default::default() };
                let table = FrameTable::new(&params);
                let turn = frame_rotation(frame_index) * FrameLayout::of(&params).symmetry_period();
                for (a, b) in first.dirs.iter().zip(&table.dirs) {
                    let (x, y) = (a[0] as f64, a[1] as f64);
                    let turned = [x * turn.cos() - y * turn.sin(), x * turn.sin() + y * turn.cos()];
                    assert!((turned[0] - b[0] as f64).abs() <= 1.5 && (turned[1] - b[1] as f64).abs() <= 1.5, "{technique} {variant} frame {frame_index}: {a:?} turned is {turned:?}, the table has {b:?}");
                }
            }
        }
    }

    /// The rotations are the golden-ratio sequence made periodic: all distinct over the period,
    /// and the first N spread over [0, 1) with no gap wider than φ²/N (the three-gap theorem's
    /// bound for the golden ratio; measured 1.87/N at most for N = 2 … 128).
    #[test]
    fn the_rotations_are_distinct_and_evenly_spread() {
        use crate::ao::temporal::FRAME_SEQUENCE_PERIOD;
        let mut all: Vec<u64> = (0..FRAME_SEQUENCE_PERIOD).map(|n| (frame_rotation(n) * FRAME_SEQUENCE_PERIOD as f64).round() as u64).collect();
        all.sort();
        all.dedup();
        assert_eq!(all.len(), FRAME_SEQUENCE_PERIOD as usize);
        let phi2 = 1.5 + 0.5 * 5f64.sqrt();
        for n in 2..=128u32 {
            let mut u: Vec<f64> = (0..n).map(frame_rotation).collect();
            u.sort_by(f64::total_cmp);
            let widest = u.windows(2).map(|w| w[1] - w[0]).chain(std::iter::once(1.0 + u[0] - u[n as usize - 1])).fold(0.0, f64::max);
            assert!(widest * n as f64 <= phi2, "N = {n}: widest gap {widest} = {:.2}/N", widest * n as f64);
        }
    }

    #[test]
    fn the_sixteen_crosses_are_distinct() {
        for variant in [Variant::Separable, Variant::SeparableNaive, Variant::SeparablePolar, Variant::SeparableWholeLines] {
            let table = FrameTable::new(&AoParams { variant, ..Default::default() });
            let mut crosses: Vec<i64> = (0..16).map(|c| (table.own_line_orientations(variant, c)[0].rem_euclid(0.5 * PI) * 1e6) as i64).collect();
            crosses.sort();
            crosses.dedup();
            assert_eq!(crosses.len(), 16, "{variant}: the 16 cells' crosses must differ");
        }
    }

    #[test]
    fn global_frame_is_the_screen_axes_at_every_frame_index() {
        for frame_index in INDICES {
            let params = AoParams { variant: Variant::SeparableGlobal, frame_index, ..Default::default() };
            let table = FrameTable::new(&params);
            assert!(table.dirs.iter().all(|d| *d == [4096, 0]), "frame {frame_index}");
        }
    }
}
