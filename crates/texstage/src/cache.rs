//! The on-disk cache: SPIR-V per [`ShaderSource`] (a stage key or a
//! capture layout), and the Vulkan pipeline cache blob, in one directory.
//! [`crate::shader_cache::ShaderCache`] puts memory in front of it.
//!
//! ## Shader entries
//! File name: the 64-bit FNV-1a (hex) of the source's canonical text, the
//! generator version, the glslang version and a fingerprint of the
//! generated GLSL plus the helper libraries it includes (so a generator
//! change without a version bump still misses). Content, little endian:
//!
//! ```text
//! "TSSPV1\0\0" | u32 len, key text | u32 len, generator | u32 len, glslang
//! | u64 GLSL fingerprint | u32 vertex words | u32 fragment words
//! | u64 FNV-1a of every other byte of the file | vertex words, fragment words
//! ```
//!
//! Loading checks every identity field (a hash collision or a version
//! mix-up reads as stale, never as a hit), the exact length, the checksum
//! and both stages' SPIR-V magic; any failure is a [`CacheEvent::Rejected`]
//! (file deleted, caller recompiles). No content can make it panic or
//! allocate beyond the file's size (capped at [`MAX_ENTRY_BYTES`]).
//!
//! ## Pipeline cache
//! `pipeline-cache.bin`: `"TSPLC1\0\0" | u64 length | u64 FNV-1a | data`.
//! The frame only guards against torn or flipped bytes on disk; whether the
//! data fits the device is `texstage_vk`'s header check
//! (`Context::pipeline_cache_status`).
//!
//! Every write goes to a unique temporary file in the same directory
//! (`tempfile`) and is persisted over the entry by rename, so a crash
//! leaves the old entry or the new one, never a half entry; concurrent
//! writers of one key each rename whole files.

use std::io::{self, Read, Write};
use std::path::{Path, PathBuf};
use std::{fmt, fs};

use texstage_shadergen::spirv::{glslang_version, HELPER_LIBRARIES};
use texstage_shadergen::{GeneratedGlsl, ShaderSource, GENERATOR_VERSION};

const SHADER_MAGIC: &[u8; 8] = b"TSSPV1\0\0";
const PIPELINE_MAGIC: &[u8; 8] = b"TSPLC1\0\0";
const PIPELINE_FILE: &str = "pipeline-cache.bin";
const PIPELINE_KEY: &str = "vulkan pipeline cache";
const SPIRV_MAGIC: u32 = 0x0723_0203;
/// Larger files are rejected without being read (a shader pair is KiBs).
pub const MAX_ENTRY_BYTES: u64 = 64 << 20;

/// Why the cache could not be opened or written (a failed load is a
/// [`CacheEvent`] instead: the caller just recompiles).
#[derive(Debug, thiserror::Error)]
pub enum CacheError {
    /// A file-system call failed.
    #[error("shader cache: {path}: {source}")]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// The OS error.
        source: io::Error,
    },
}

/// What a cache lookup or store did, for logs and statistics. `key` is
/// the shader key's canonical text (or `"vulkan pipeline cache"`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum CacheEvent {
    /// A valid entry was found.
    Hit { key: String },
    /// No entry exists.
    Miss { key: String },
    /// An entry was written.
    Stored { key: String },
    /// A corrupt or stale entry at `path`: reported, deleted, never used.
    Rejected { path: PathBuf, reason: String },
}

impl fmt::Display for CacheEvent {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CacheEvent::Hit { key } => write!(f, "cache hit: {key}"),
            CacheEvent::Miss { key } => write!(f, "cache miss: {key}"),
            CacheEvent::Stored { key } => write!(f, "cache stored: {key}"),
            CacheEvent::Rejected { path, reason } => write!(f, "cache {} rejected: {reason}", path.display()),
        }
    }
}

/// Both stages of a cached shader.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CachedSpirv {
    /// Vertex SPIR-V words.
    pub vertex: Vec<u32>,
    /// Fragment SPIR-V words.
    pub fragment: Vec<u32>,
}

/// A cache directory. Cheap to share: it holds only paths and versions.
#[derive(Debug, Clone)]
pub struct DiskCache {
    dir: PathBuf,
    generator: String,
    glslang: String,
}

/// 64-bit FNV-1a.
struct Fnv(u64);

impl Fnv {
    fn new() -> Self {
        Fnv(0xcbf2_9ce4_8422_2325)
    }
    fn write(&mut self, bytes: &[u8]) -> &mut Self {
        for &b in bytes {
            self.0 = (self.0 ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3);
        }
        self
    }
    /// Length-prefixed, so `("ab", "c")` and `("a", "bc")` differ.
    fn field(&mut self, bytes: &[u8]) -> &mut Self {
        self.write(&(bytes.len() as u64).to_le_bytes()).write(bytes)
    }
}

/// Everything an entry must match to be used, and where it lives.
struct EntryId {
    key: String,
    generator: String,
    glslang: String,
    source: u64,
    path: PathBuf,
}

impl DiskCache {
    /// Opens (creating if needed) the cache directory `dir`.
    pub fn open(dir: &Path) -> Result<Self, CacheError> {
        Self::with_versions(dir, GENERATOR_VERSION, glslang_version())
    }

    /// [`DiskCache::open`] with explicit versions, so tests can simulate
    /// an upgrade; not for production use.
    #[doc(hidden)]
    pub fn with_versions(dir: &Path, generator: &str, glslang: &str) -> Result<Self, CacheError> {
        let io_err = |source| CacheError::Io {
            path: dir.to_owned(),
            source,
        };
        // create_dir_all on a file says only "File exists (os error 17)".
        if fs::metadata(dir).is_ok_and(|m| !m.is_dir()) {
            return Err(io_err(io::Error::new(
                io::ErrorKind::AlreadyExists,
                "is a file, not a folder\n  help: give --cache-dir (or TEXSTAGE_CACHE_DIR) a folder; it is created if missing",
            )));
        }
        fs::create_dir_all(dir).map_err(io_err)?;
        Ok(DiskCache {
            dir: dir.to_owned(),
            generator: generator.to_owned(),
            glslang: glslang.to_owned(),
        })
    }

    /// The directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    fn entry_id(&self, key: &ShaderSource, glsl: &GeneratedGlsl) -> EntryId {
        let mut source = Fnv::new();
        source
            .field(glsl.vertex.as_bytes())
            .field(glsl.fragment.as_bytes());
        for (name, text) in HELPER_LIBRARIES {
            source.field(name.as_bytes()).field(text.as_bytes());
        }
        let key = key.to_string();
        let mut name = Fnv::new();
        name.field(key.as_bytes())
            .field(self.generator.as_bytes())
            .field(self.glslang.as_bytes())
            .write(&source.0.to_le_bytes());
        EntryId {
            key,
            generator: self.generator.clone(),
            glslang: self.glslang.clone(),
            source: source.0,
            path: self.dir.join(format!("{:016x}.tsspv", name.0)),
        }
    }

    /// Looks `key` up. `glsl` is `key.generate()` (cheap, and needed anyway
    /// for the interface on a hit). The event is `Hit`, `Miss`, or
    /// `Rejected` (the entry was deleted; recompile).
    pub fn load_shader(&self, key: &ShaderSource, glsl: &GeneratedGlsl) -> (Option<CachedSpirv>, CacheEvent) {
        let id = self.entry_id(key, glsl);
        load(&id.path, &id.key, |bytes| decode_shader(bytes, &id))
    }

    /// Writes the entry for `key` atomically (replacing any old one).
    pub fn store_shader(
        &self,
        key: &ShaderSource,
        glsl: &GeneratedGlsl,
        vertex: &[u32],
        fragment: &[u32],
    ) -> Result<CacheEvent, CacheError> {
        let id = self.entry_id(key, glsl);
        write_atomic(&id.path, &encode_shader(&id, vertex, fragment))?;
        Ok(CacheEvent::Stored { key: id.key })
    }

    /// The stored pipeline cache blob, unless absent (`Miss`) or damaged
    /// (`Rejected`, deleted).
    pub fn load_pipeline_cache(&self) -> (Option<Vec<u8>>, CacheEvent) {
        load(&self.dir.join(PIPELINE_FILE), PIPELINE_KEY, decode_pipeline)
    }

    /// Replaces the pipeline cache blob atomically.
    pub fn store_pipeline_cache(&self, data: &[u8]) -> Result<CacheEvent, CacheError> {
        let mut out = PIPELINE_MAGIC.to_vec();
        out.extend_from_slice(&(data.len() as u64).to_le_bytes());
        out.extend_from_slice(&Fnv::new().write(data).0.to_le_bytes());
        out.extend_from_slice(data);
        write_atomic(&self.dir.join(PIPELINE_FILE), &out)?;
        Ok(CacheEvent::Stored {
            key: PIPELINE_KEY.to_owned(),
        })
    }
}

/// Reads and decodes `path`; a file that fails is deleted (best effort: one
/// that cannot be deleted is replaced by the next store).
fn load<T>(
    path: &Path,
    key: &str,
    decode: impl FnOnce(&[u8]) -> Result<T, String>,
) -> (Option<T>, CacheEvent) {
    let key = key.to_owned();
    match read_limited(path).and_then(|bytes| bytes.map(|b| decode(&b)).transpose()) {
        Ok(None) => (None, CacheEvent::Miss { key }),
        Ok(Some(value)) => (Some(value), CacheEvent::Hit { key }),
        Err(reason) => {
            let _ = fs::remove_file(path);
            let path = path.to_owned();
            (None, CacheEvent::Rejected { path, reason })
        }
    }
}

/// `Ok(None)` when the file does not exist; `Err(reason)` when it cannot be
/// read or exceeds [`MAX_ENTRY_BYTES`].
fn read_limited(path: &Path) -> Result<Option<Vec<u8>>, String> {
    let file = match fs::File::open(path) {
        Ok(f) => f,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(format!("cannot open: {e}")),
    };
    let mut bytes = Vec::new();
    file.take(MAX_ENTRY_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| format!("cannot read: {e}"))?;
    if bytes.len() as u64 > MAX_ENTRY_BYTES {
        return Err(format!("larger than {MAX_ENTRY_BYTES} bytes"));
    }
    Ok(Some(bytes))
}

/// Writes `bytes` to a fresh temporary file beside `path` and renames it
/// over `path` (`tempfile::NamedTempFile::persist`); the temporary file is
/// removed on any failure.
fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), CacheError> {
    let io_err = |source| CacheError::Io {
        path: path.to_owned(),
        source,
    };
    let dir = path.parent().unwrap_or(Path::new("."));
    let mut file = tempfile::Builder::new()
        .prefix(".tmp-")
        .tempfile_in(dir)
        .map_err(io_err)?;
    file.write_all(bytes).map_err(io_err)?;
    file.as_file().sync_all().map_err(io_err)?;
    file.persist(path).map_err(|e| io_err(e.error))?;
    Ok(())
}

fn encode_shader(id: &EntryId, vertex: &[u32], fragment: &[u32]) -> Vec<u8> {
    let mut out = SHADER_MAGIC.to_vec();
    for text in [&id.key, &id.generator, &id.glslang] {
        out.extend_from_slice(&(text.len() as u32).to_le_bytes());
        out.extend_from_slice(text.as_bytes());
    }
    out.extend_from_slice(&id.source.to_le_bytes());
    out.extend_from_slice(&(vertex.len() as u32).to_le_bytes());
    out.extend_from_slice(&(fragment.len() as u32).to_le_bytes());
    let checksum_at = out.len();
    out.extend_from_slice(&[0; 8]);
    for w in vertex.iter().chain(fragment) {
        out.extend_from_slice(&w.to_le_bytes());
    }
    let sum = Fnv::new()
        .write(&out[..checksum_at])
        .write(&out[checksum_at + 8..])
        .0;
    out[checksum_at..checksum_at + 8].copy_from_slice(&sum.to_le_bytes());
    out
}

/// A bounds-checked cursor: every read is a `Result`, never a panic.
struct Reader<'a> {
    bytes: &'a [u8],
    pos: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], String> {
        let rest = self.bytes.len() - self.pos;
        if n > rest {
            return Err(format!("truncated: {what} needs {n} bytes, {rest} left"));
        }
        self.pos += n;
        Ok(&self.bytes[self.pos - n..self.pos])
    }
    fn u32(&mut self, what: &str) -> Result<u32, String> {
        let b = self.take(4, what)?;
        Ok(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    }
    fn u64(&mut self, what: &str) -> Result<u64, String> {
        let (lo, hi) = (self.u32(what)?, self.u32(what)?);
        Ok(u64::from(lo) | (u64::from(hi) << 32))
    }
    fn text(&mut self, what: &str) -> Result<&'a [u8], String> {
        let len = self.u32(what)? as usize;
        self.take(len, what)
    }
}

fn expect_field(got: &[u8], want: &str, what: &str) -> Result<(), String> {
    if got == want.as_bytes() {
        return Ok(());
    }
    let got = String::from_utf8_lossy(&got[..got.len().min(200)]);
    Err(format!("stale: {what} is {got:?}, expected {want:?}"))
}

fn words(bytes: &[u8], stage: &str) -> Result<Vec<u32>, String> {
    let words: Vec<u32> = bytes
        .chunks_exact(4)
        .map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect();
    match words.first() {
        _ if words.len() < 5 => Err(format!("{stage} SPIR-V: {} words, under a header", words.len())),
        Some(&m) if m != SPIRV_MAGIC => Err(format!("{stage} SPIR-V magic is {m:#010x}, not 0x07230203")),
        _ => Ok(words),
    }
}

fn decode_shader(bytes: &[u8], id: &EntryId) -> Result<CachedSpirv, String> {
    let mut r = Reader { bytes, pos: 0 };
    if r.take(8, "magic")? != SHADER_MAGIC {
        return Err("not a texstage shader cache entry (bad magic)".into());
    }
    let key = r.text("key text")?;
    if key != id.key.as_bytes() {
        return Err("key text differs (hash collision or corrupt entry)".into());
    }
    expect_field(r.text("generator version")?, &id.generator, "generator version")?;
    expect_field(r.text("glslang version")?, &id.glslang, "glslang version")?;
    if r.u64("GLSL fingerprint")? != id.source {
        return Err("stale: the generated GLSL or helper library changed".into());
    }
    let (nv, nf) = (u64::from(r.u32("word count")?), u64::from(r.u32("word count")?));
    let checksum_at = r.pos;
    let checksum = r.u64("checksum")?;
    let payload = (bytes.len() - r.pos) as u64;
    let need = (nv + nf) * 4;
    if payload != need {
        return Err(format!(
            "payload is {payload} bytes, {nv} + {nf} words need {need}"
        ));
    }
    if Fnv::new().write(&bytes[..checksum_at]).write(&bytes[r.pos..]).0 != checksum {
        return Err("checksum mismatch (corrupt entry)".into());
    }
    let vertex = words(r.take(nv as usize * 4, "vertex words")?, "vertex")?;
    let fragment = words(r.take(nf as usize * 4, "fragment words")?, "fragment")?;
    Ok(CachedSpirv { vertex, fragment })
}

fn decode_pipeline(bytes: &[u8]) -> Result<Vec<u8>, String> {
    let mut r = Reader { bytes, pos: 0 };
    if r.take(8, "magic")? != PIPELINE_MAGIC {
        return Err("not a texstage pipeline cache file (bad magic)".into());
    }
    let len = r.u64("length")?;
    let checksum = r.u64("checksum")?;
    let data = &bytes[r.pos..];
    if data.len() as u64 != len {
        return Err(format!("data is {} bytes, header says {len}", data.len()));
    }
    if Fnv::new().write(data).0 != checksum {
        return Err("checksum mismatch (corrupt file)".into());
    }
    Ok(data.to_vec())
}
