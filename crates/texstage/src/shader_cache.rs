//! The one shader cache: memory, then the disk ([`DiskCache`], when there
//! is one), then glslang, behind one [`ShaderCache::get`] keyed by
//! [`ShaderSource`]. The renderer, the interpolant capture, `texstage
//! keys` and `texstage explain` all compile through it, so a shader is
//! compiled once per process and, with a disk cache, once per machine.

use std::collections::HashMap;
use std::sync::Arc;

use texstage_shadergen::{GenError, GeneratedGlsl, ShaderSource};

use crate::cache::{CacheEvent, DiskCache};

/// A compiled shader pair with its GLSL and interface.
#[derive(Debug, Clone)]
pub struct CachedShader {
    /// The GLSL sources and interface.
    pub glsl: GeneratedGlsl,
    /// Vertex SPIR-V.
    pub vertex_spirv: Vec<u32>,
    /// Fragment SPIR-V.
    pub fragment_spirv: Vec<u32>,
    /// Milliseconds glslang spent when this pair was compiled (0 when it
    /// came from the disk cache).
    pub compile_ms: f64,
}

/// Where [`ShaderCache::get`] found a shader.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ShaderOrigin {
    /// Already in memory: compiled or loaded earlier in this process.
    Memory,
    /// Loaded from the disk cache.
    Disk,
    /// Compiled by glslang now.
    Compiled,
}

/// What [`ShaderCache::get`] returns.
#[derive(Debug, Clone)]
pub struct FetchedShader {
    /// The shader.
    pub shader: Arc<CachedShader>,
    /// Where it came from.
    pub origin: ShaderOrigin,
}

impl FetchedShader {
    /// glslang milliseconds this fetch cost: 0 unless compiled now.
    pub fn compile_ms(&self) -> f64 {
        match self.origin {
            ShaderOrigin::Compiled => self.shader.compile_ms,
            ShaderOrigin::Memory | ShaderOrigin::Disk => 0.0,
        }
    }
}

/// Shaders by [`ShaderSource`]: in memory, backed by an optional disk cache.
#[derive(Debug, Default)]
pub struct ShaderCache {
    memory: HashMap<ShaderSource, Arc<CachedShader>>,
    disk: Option<DiskCache>,
    events: Vec<CacheEvent>,
    warnings: Vec<String>,
}

impl ShaderCache {
    /// A cache in memory, backed by `disk` when given.
    pub fn new(disk: Option<DiskCache>) -> Self {
        Self {
            disk,
            ..Self::default()
        }
    }

    /// The disk cache behind this one.
    pub fn disk(&self) -> Option<&DiskCache> {
        self.disk.as_ref()
    }

    /// The shader for `source`: from memory; else from the disk cache when
    /// it holds a valid entry; else compiled (and stored on disk). Disk
    /// hits, misses, stores and rejections are recorded
    /// ([`ShaderCache::take_events`]); a failed store is a warning.
    pub fn get(&mut self, source: &ShaderSource) -> Result<FetchedShader, GenError> {
        if let Some(shader) = self.memory.get(source) {
            return Ok(FetchedShader {
                shader: Arc::clone(shader),
                origin: ShaderOrigin::Memory,
            });
        }
        // Cheap (no glslang), and the interface is needed on a hit too.
        let glsl = source.generate()?;
        let hit = self.disk.as_ref().and_then(|disk| {
            let (hit, event) = disk.load_shader(source, &glsl);
            self.events.push(event);
            hit
        });
        let (shader, origin) = match hit {
            Some(spirv) => {
                let shader = CachedShader {
                    glsl,
                    vertex_spirv: spirv.vertex,
                    fragment_spirv: spirv.fragment,
                    compile_ms: 0.0,
                };
                (shader, ShaderOrigin::Disk)
            }
            None => {
                let (vertex_spirv, fragment_spirv, compile_ms) =
                    texstage_shadergen::compile_glsl_pair(&glsl)?;
                if let Some(disk) = &self.disk {
                    match disk.store_shader(source, &glsl, &vertex_spirv, &fragment_spirv) {
                        Ok(event) => self.events.push(event),
                        Err(e) => self.warnings.push(e.to_string()),
                    }
                }
                let shader = CachedShader {
                    glsl,
                    vertex_spirv,
                    fragment_spirv,
                    compile_ms,
                };
                (shader, ShaderOrigin::Compiled)
            }
        };
        let shader = Arc::new(shader);
        self.memory.insert(source.clone(), Arc::clone(&shader));
        Ok(FetchedShader { shader, origin })
    }

    /// How many shaders are in memory.
    pub fn len(&self) -> usize {
        self.memory.len()
    }

    /// True when no shader is in memory.
    pub fn is_empty(&self) -> bool {
        self.memory.is_empty()
    }

    /// Disk-cache events since the last call.
    pub fn take_events(&mut self) -> Vec<CacheEvent> {
        std::mem::take(&mut self.events)
    }

    /// Disk-cache problems that did not fail a fetch since the last call.
    pub fn take_warnings(&mut self) -> Vec<String> {
        std::mem::take(&mut self.warnings)
    }
}

#[cfg(test)]
mod tests {
    use texstage_model::StageSetup;
    use texstage_shadergen::capture::CaptureLayout;
    use texstage_shadergen::{ShaderKey, Tier};

    use super::*;

    fn stages() -> ShaderSource {
        ShaderKey::new(&StageSetup::default(), &[None; 8], Tier::Fast).into()
    }

    #[test]
    fn memory_then_disk_then_glslang() {
        let dir = tempfile::tempdir().unwrap();
        let disk = DiskCache::open(dir.path()).unwrap();
        let mut first = ShaderCache::new(Some(disk.clone()));
        let a = first.get(&stages()).unwrap();
        assert_eq!(a.origin, ShaderOrigin::Compiled);
        assert!(a.compile_ms() > 0.0);
        let events = first.take_events();
        assert!(
            matches!(events[..], [CacheEvent::Miss { .. }, CacheEvent::Stored { .. }]),
            "{events:?}"
        );
        let again = first.get(&stages()).unwrap();
        assert_eq!((again.origin, again.compile_ms()), (ShaderOrigin::Memory, 0.0));
        assert!(
            first.take_events().is_empty(),
            "a memory hit does not touch the disk"
        );
        let mut second = ShaderCache::new(Some(disk));
        let b = second.get(&stages()).unwrap();
        assert_eq!(b.origin, ShaderOrigin::Disk);
        assert_eq!(b.shader.fragment_spirv, a.shader.fragment_spirv);
        assert_eq!(b.shader.glsl, a.shader.glsl);
    }

    #[test]
    fn capture_shaders_are_cached_apart_from_stage_shaders() {
        let mut cache = ShaderCache::new(None);
        let capture = ShaderSource::Capture(CaptureLayout::new([0, 2]));
        assert_eq!(cache.get(&capture).unwrap().origin, ShaderOrigin::Compiled);
        assert_eq!(cache.get(&stages()).unwrap().origin, ShaderOrigin::Compiled);
        assert_eq!(cache.get(&capture).unwrap().origin, ShaderOrigin::Memory);
        assert_eq!(cache.len(), 2);
    }
}
