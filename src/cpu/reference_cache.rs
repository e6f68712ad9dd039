//! Reference images on disk: the ray-traced truths and the dense references take minutes at
//! the trade-off's sizes, and depend on nothing the AO parameters change, so each is computed
//! once per scene, G-buffer and parameters and read back after that.

use crate::ao::GBuffer;
use crate::cpu::truth::TruthImage;
use crate::error::{Error, Result};
use crate::output;
use crate::scene::Scene;
use std::path::Path;

/// Changed whenever a reference's algorithm changes, so that a cache never serves an image the
/// current code would not compute.
const REFERENCES_VERSION: u32 = 2;

/// FNV-1a, 64 bits: a stable key for the cache (std's hasher may change between releases).
fn fnv1a(bytes: &[u8], mut hash: u64) -> u64 {
    for &b in bytes {
        hash ^= b as u64;
        hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
    }
    hash
}

/// Everything a reference depends on: the mesh (for the mesh truth), the G-buffer (points and
/// normals: a mesh whose normals change alone gets a new reference), the camera, the
/// resolution and the reference's own parameters.
fn reference_key(scene: &Scene, gbuffer: &GBuffer, what: &str) -> u64 {
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    h = fnv1a(&REFERENCES_VERSION.to_le_bytes(), h);
    h = fnv1a(scene.name.as_bytes(), h);
    for t in &gbuffer.texels {
        for c in t {
            h = fnv1a(&c.to_le_bytes(), h);
        }
    }
    for p in &scene.mesh.positions {
        for c in p.to_array() {
            h = fnv1a(&c.to_le_bytes(), h);
        }
    }
    for i in &scene.mesh.indices {
        h = fnv1a(&i.to_le_bytes(), h);
    }
    fnv1a(format!("{:?}{}x{}{what}", scene.camera, gbuffer.width, gbuffer.height).as_bytes(), h)
}

/// The references of one scene and G-buffer, cached in a folder.
pub struct ReferenceCache<'a> {
    dir: &'a Path,
    scene: &'a Scene,
    gbuffer: &'a GBuffer,
}

impl<'a> ReferenceCache<'a> {
    pub fn new(dir: &'a Path, scene: &'a Scene, gbuffer: &'a GBuffer) -> ReferenceCache<'a> {
        ReferenceCache { dir, scene, gbuffer }
    }

    /// The reference of `kind` (a file-name prefix) with parameters `what` (everything else it
    /// depends on, as text), from the cache, or computed by `compute` and cached.
    pub fn get_or_compute(&self, kind: &str, what: &str, compute: impl FnOnce() -> TruthImage) -> Result<TruthImage> {
        let key = reference_key(self.scene, self.gbuffer, what);
        cached(self.dir, kind, key, (self.gbuffer.width, self.gbuffer.height), compute)
    }
}

/// A reference image from the cache, or computed and cached. A file holds the AO, the standard
/// errors and the bent normal (x, y, z) as little-endian f32, 5 a pixel; one of another length (a
/// reference without its bent normal, cached before it had one) is computed again.
fn cached(cache: &Path, kind: &str, key: u64, (width, height): (u32, u32), compute: impl FnOnce() -> TruthImage) -> Result<TruthImage> {
    let path = cache.join(format!("{kind}-{key:016x}.bin"));
    let n = width as usize * height as usize;
    if let Ok(bytes) = std::fs::read(&path) {
        if bytes.len() == n * 20 {
            let floats: Vec<f32> = bytes.chunks_exact(4).map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]])).collect();
            let (ao, rest) = floats.split_at(n);
            let (std_error, bent) = rest.split_at(n);
            let bent = bent.chunks_exact(3).map(|b| glam::Vec3::new(b[0], b[1], b[2])).collect();
            return Ok(TruthImage { width, height, ao: ao.to_vec(), std_error: std_error.to_vec(), bent });
        }
    }
    let mut image = compute();
    // a reference without a bent normal (the dense one) stores zeros in its place
    image.bent.resize(n, glam::Vec3::ZERO);
    output::create_dir(cache)?;
    let bent = image.bent.iter().flat_map(|b| b.to_array());
    let bytes: Vec<u8> = image.ao.iter().copied().chain(image.std_error.iter().copied()).chain(bent).flat_map(|f| f.to_le_bytes()).collect();
    std::fs::write(&path, bytes).map_err(|source| Error::Io { path: path.clone(), source })?;
    Ok(image)
}
