//! Minimal SPIR-V reflection, so that a shader/layout mismatch is an
//! `InvalidInput` instead of undefined behaviour in the driver.
//!
//! Only what `create_pipeline` and `draw` check is read: the entry points,
//! the descriptor-bound variables (set, binding, kind, and for a combined
//! image sampler the image's dimensionality, arrayness and component
//! type), and the `Location` of `Input`/`Output` variables (with an
//! output's component type). Every resource *declared* must be in the
//! layout (stricter than Vulkan, which only cares about static use; glslang
//! keeps declared-but-unused resources). This is not a SPIR-V validator:
//! a malformed module is caught by `VK_LAYER_KHRONOS_validation`'s built-in
//! spirv-val, not here.

use std::collections::HashMap;

const MAGIC: u32 = 0x0723_0203;

const OP_ENTRY_POINT: u16 = 15;
const OP_TYPE_INT: u16 = 21;
const OP_TYPE_FLOAT: u16 = 22;
const OP_TYPE_VECTOR: u16 = 23;
const OP_TYPE_IMAGE: u16 = 25;
const OP_TYPE_SAMPLER: u16 = 26;
const OP_TYPE_SAMPLED_IMAGE: u16 = 27;
const OP_TYPE_ARRAY: u16 = 28;
const OP_TYPE_RUNTIME_ARRAY: u16 = 29;
const OP_TYPE_STRUCT: u16 = 30;
const OP_TYPE_POINTER: u16 = 32;
const OP_VARIABLE: u16 = 59;
const OP_DECORATE: u16 = 71;

const DECORATION_BUFFER_BLOCK: u32 = 3;
const DECORATION_LOCATION: u32 = 30;
const DECORATION_BINDING: u32 = 33;
const DECORATION_DESCRIPTOR_SET: u32 = 34;

const SC_UNIFORM_CONSTANT: u32 = 0;
const SC_INPUT: u32 = 1;
const SC_UNIFORM: u32 = 2;
const SC_OUTPUT: u32 = 3;
const SC_PUSH_CONSTANT: u32 = 9;
const SC_STORAGE_BUFFER: u32 = 12;

/// `Dim` values used here (SPIR-V specification, "Dim").
pub(crate) const DIM_2D: u32 = 1;
pub(crate) const DIM_CUBE: u32 = 3;

/// The component type of an image or an interface variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum ComponentType {
    Float,
    Int,
    Uint,
    Other,
}

/// The image type a combined image sampler reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct ImageShape {
    /// `Dim` ([`DIM_2D`], [`DIM_CUBE`], ...).
    pub(crate) dim: u32,
    /// `Arrayed` (a `sampler2DArray`).
    pub(crate) arrayed: bool,
    /// The sampled type (`sampler*` float, `isampler*` int, `usampler*` uint).
    pub(crate) sampled: ComponentType,
}

impl ImageShape {
    /// `sampler2D`.
    pub(crate) const FLAT: ImageShape = ImageShape {
        dim: DIM_2D,
        arrayed: false,
        sampled: ComponentType::Float,
    };
    /// `samplerCube`.
    pub(crate) const CUBE: ImageShape = ImageShape {
        dim: DIM_CUBE,
        arrayed: false,
        sampled: ComponentType::Float,
    };
    /// `sampler2DArray`.
    pub(crate) const LAYERS: ImageShape = ImageShape {
        dim: DIM_2D,
        arrayed: true,
        sampled: ComponentType::Float,
    };
    /// `usampler2D`.
    pub(crate) const UINT_FLAT: ImageShape = ImageShape {
        dim: DIM_2D,
        arrayed: false,
        sampled: ComponentType::Uint,
    };

    /// The GLSL type name, for errors.
    pub(crate) fn glsl(&self) -> String {
        let prefix = match self.sampled {
            ComponentType::Float => "",
            ComponentType::Int => "i",
            ComponentType::Uint => "u",
            ComponentType::Other => "?",
        };
        let dim = match self.dim {
            DIM_2D => "2D",
            DIM_CUBE => "Cube",
            _ => "(other dim)",
        };
        let array = if self.arrayed { "Array" } else { "" };
        format!("{prefix}sampler{dim}{array}")
    }
}

/// `ExecutionModel` values used here.
pub(crate) const EXEC_VERTEX: u32 = 0;
pub(crate) const EXEC_FRAGMENT: u32 = 4;

/// What a descriptor-bound variable is.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) enum ResourceKind {
    UniformBuffer,
    /// A `buffer` block (`StorageBuffer`, or `Uniform` with `BufferBlock`).
    StorageBuffer,
    CombinedImageSampler,
    /// Anything this crate's layouts never declare (named for the error).
    Other(&'static str),
}

#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Resource {
    pub(crate) set: u32,
    pub(crate) binding: u32,
    pub(crate) kind: ResourceKind,
    /// For a combined image sampler, the image it reads.
    pub(crate) image: Option<ImageShape>,
}

#[derive(Debug, Default, Clone, PartialEq, Eq)]
pub(crate) struct Reflection {
    /// (execution model, name).
    pub(crate) entry_points: Vec<(u32, String)>,
    pub(crate) resources: Vec<Resource>,
    /// Push-constant blocks are not supported by the pipeline layout.
    pub(crate) has_push_constants: bool,
    pub(crate) input_locations: Vec<u32>,
    pub(crate) output_locations: Vec<u32>,
    /// (location, component type) of each output variable.
    pub(crate) output_types: Vec<(u32, ComponentType)>,
}

impl Reflection {
    pub(crate) fn has_entry_point(&self, model: u32, name: &str) -> bool {
        self.entry_points.iter().any(|(m, n)| *m == model && n == name)
    }
}

/// Reads a literal string starting at `words[0]` (NUL-terminated UTF-8).
fn literal_string(words: &[u32]) -> String {
    let mut bytes = Vec::new();
    'outer: for w in words {
        for b in w.to_le_bytes() {
            if b == 0 {
                break 'outer;
            }
            bytes.push(b);
        }
    }
    String::from_utf8_lossy(&bytes).into_owned()
}

/// Parses `words`; `Err` names the structural problem.
pub(crate) fn reflect(words: &[u32]) -> Result<Reflection, String> {
    if words.len() < 5 {
        return Err(format!("{} words is too short for a SPIR-V header", words.len()));
    }
    if words[0] != MAGIC {
        return Err(if words[0].swap_bytes() == MAGIC {
            "SPIR-V words are byte-swapped (use ash::util::read_spv)".into()
        } else {
            format!("bad SPIR-V magic {:#010x}", words[0])
        });
    }

    let mut out = Reflection::default();
    // id -> (storage class, pointee type id)
    let mut pointers: HashMap<u32, (u32, u32)> = HashMap::new();
    // id -> opcode of the type
    let mut types: HashMap<u32, u16> = HashMap::new();
    // scalar or vector type id -> its component type
    let mut components: HashMap<u32, ComponentType> = HashMap::new();
    // image type id -> (sampled type id, dim, arrayed)
    let mut images: HashMap<u32, (u32, u32, bool)> = HashMap::new();
    // sampled image type id -> image type id
    let mut sampled_images: HashMap<u32, u32> = HashMap::new();
    let mut buffer_blocks: Vec<u32> = Vec::new();
    // (result type, id, storage class)
    let mut variables: Vec<(u32, u32, u32)> = Vec::new();
    let mut decorations: HashMap<(u32, u32), u32> = HashMap::new();

    let mut i = 5;
    while i < words.len() {
        let count = (words[i] >> 16) as usize;
        let opcode = (words[i] & 0xffff) as u16;
        if count == 0 || i + count > words.len() {
            return Err(format!("truncated or zero-length instruction at word {i}"));
        }
        let ops = &words[i + 1..i + count];
        match opcode {
            OP_ENTRY_POINT if ops.len() >= 3 => {
                out.entry_points.push((ops[0], literal_string(&ops[2..])));
            }
            OP_TYPE_FLOAT if !ops.is_empty() => {
                components.insert(ops[0], ComponentType::Float);
            }
            OP_TYPE_INT if ops.len() >= 3 => {
                let signed = if ops[2] == 0 {
                    ComponentType::Uint
                } else {
                    ComponentType::Int
                };
                components.insert(ops[0], signed);
            }
            OP_TYPE_VECTOR if ops.len() >= 2 => {
                let c = components.get(&ops[1]).copied().unwrap_or(ComponentType::Other);
                components.insert(ops[0], c);
            }
            OP_TYPE_IMAGE
            | OP_TYPE_SAMPLER
            | OP_TYPE_SAMPLED_IMAGE
            | OP_TYPE_ARRAY
            | OP_TYPE_RUNTIME_ARRAY
            | OP_TYPE_STRUCT
                if !ops.is_empty() =>
            {
                types.insert(ops[0], opcode);
                if opcode == OP_TYPE_IMAGE && ops.len() >= 5 {
                    images.insert(ops[0], (ops[1], ops[2], ops[4] != 0));
                }
                if opcode == OP_TYPE_SAMPLED_IMAGE && ops.len() >= 2 {
                    sampled_images.insert(ops[0], ops[1]);
                }
            }
            OP_TYPE_POINTER if ops.len() >= 3 => {
                pointers.insert(ops[0], (ops[1], ops[2]));
            }
            OP_VARIABLE if ops.len() >= 3 => variables.push((ops[0], ops[1], ops[2])),
            OP_DECORATE if ops.len() >= 2 => {
                if ops[1] == DECORATION_BUFFER_BLOCK {
                    buffer_blocks.push(ops[0]);
                } else if ops.len() >= 3 {
                    decorations.insert((ops[0], ops[1]), ops[2]);
                }
            }
            _ => {}
        }
        i += count;
    }

    for (ty, id, class) in variables {
        let pointee = pointers.get(&ty).map(|&(_, t)| t);
        let pointee_op = pointee.and_then(|t| types.get(&t).copied());
        match class {
            SC_INPUT | SC_OUTPUT => {
                if let Some(&loc) = decorations.get(&(id, DECORATION_LOCATION)) {
                    if class == SC_INPUT {
                        out.input_locations.push(loc);
                    } else {
                        out.output_locations.push(loc);
                        let c = pointee
                            .and_then(|t| components.get(&t).copied())
                            .unwrap_or(ComponentType::Other);
                        out.output_types.push((loc, c));
                    }
                }
            }
            SC_PUSH_CONSTANT => out.has_push_constants = true,
            SC_UNIFORM_CONSTANT | SC_UNIFORM | SC_STORAGE_BUFFER => {
                let kind = match (class, pointee_op) {
                    (SC_UNIFORM, Some(OP_TYPE_STRUCT))
                        if !pointee.is_some_and(|t| buffer_blocks.contains(&t)) =>
                    {
                        ResourceKind::UniformBuffer
                    }
                    (SC_UNIFORM | SC_STORAGE_BUFFER, Some(OP_TYPE_STRUCT)) => ResourceKind::StorageBuffer,
                    (SC_UNIFORM | SC_STORAGE_BUFFER, _) => ResourceKind::Other("buffer array"),
                    (_, Some(OP_TYPE_SAMPLED_IMAGE)) => ResourceKind::CombinedImageSampler,
                    (_, Some(OP_TYPE_IMAGE)) => ResourceKind::Other("separate image"),
                    (_, Some(OP_TYPE_SAMPLER)) => ResourceKind::Other("separate sampler"),
                    (_, Some(OP_TYPE_ARRAY | OP_TYPE_RUNTIME_ARRAY)) => {
                        ResourceKind::Other("descriptor array")
                    }
                    _ => ResourceKind::Other("unknown resource"),
                };
                let image = (kind == ResourceKind::CombinedImageSampler)
                    .then(|| pointee.and_then(|t| sampled_images.get(&t)))
                    .flatten()
                    .and_then(|image| images.get(image))
                    .map(|&(sampled, dim, arrayed)| ImageShape {
                        dim,
                        arrayed,
                        sampled: components.get(&sampled).copied().unwrap_or(ComponentType::Other),
                    });
                out.resources.push(Resource {
                    set: decorations
                        .get(&(id, DECORATION_DESCRIPTOR_SET))
                        .copied()
                        .unwrap_or(0),
                    binding: decorations.get(&(id, DECORATION_BINDING)).copied().unwrap_or(0),
                    kind,
                    image,
                });
            }
            _ => {}
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glslang::{
        Compiler, CompilerOptions, ShaderInput, ShaderSource, ShaderStage, SpirvVersion, Target,
        VulkanVersion,
    };

    fn compile(src: &str, stage: ShaderStage) -> Vec<u32> {
        let compiler = Compiler::acquire().expect("glslang");
        let source = ShaderSource::from(src);
        let options = CompilerOptions {
            target: Target::Vulkan {
                version: VulkanVersion::Vulkan1_1,
                spirv_version: SpirvVersion::SPIRV1_3,
            },
            ..Default::default()
        };
        let input =
            ShaderInput::new(&source, stage, &options, None::<&[(&str, Option<&str>)]>, None).expect("input");
        let shader = glslang::Shader::new(compiler, input).parse().expect("parse");
        shader.compile().expect("compile")
    }

    #[test]
    fn finds_bindings_and_locations() {
        let words = compile(
            "#version 450\n\
             layout(set = 0, binding = 0) uniform U { vec4 c; } u;\n\
             layout(set = 0, binding = 2) uniform sampler2D t2;\n\
             layout(set = 1, binding = 5) buffer S { vec4 x[]; } s;\n\
             layout(location = 3) in vec2 uv;\n\
             layout(location = 0) out vec4 o;\n\
             void main() { o = u.c * texture(t2, uv) + s.x[0]; }\n",
            ShaderStage::Fragment,
        );
        let r = reflect(&words).unwrap();
        assert!(r.has_entry_point(EXEC_FRAGMENT, "main"));
        assert!(!r.has_entry_point(EXEC_VERTEX, "main"));
        assert_eq!(r.input_locations, vec![3]);
        assert_eq!(r.output_locations, vec![0]);
        let find = |b| r.resources.iter().find(|x| x.binding == b).cloned().unwrap();
        assert_eq!(find(0).kind, ResourceKind::UniformBuffer);
        assert_eq!(find(2).kind, ResourceKind::CombinedImageSampler);
        assert_eq!(find(5).set, 1);
        assert_eq!(find(5).kind, ResourceKind::StorageBuffer);
        assert_eq!(find(2).image, Some(ImageShape::FLAT));
        assert_eq!(find(0).image, None);
        assert_eq!(r.output_types, vec![(0, ComponentType::Float)]);
        assert!(!r.has_push_constants);
    }

    #[test]
    fn finds_image_shapes_and_integer_outputs() {
        let words = compile(
            "#version 450\n\
             layout(set = 0, binding = 1) uniform samplerCube c;\n\
             layout(set = 0, binding = 2) uniform sampler2DArray l;\n\
             layout(set = 0, binding = 9) uniform usampler2D p;\n\
             layout(location = 0) out uvec4 o;\n\
             void main() {\n\
                 o = texelFetch(p, ivec2(0), 0) + uvec4(texelFetch(l, ivec3(0), 0) + texture(c, vec3(1.0)));\n\
             }\n",
            ShaderStage::Fragment,
        );
        let r = reflect(&words).unwrap();
        let find = |b| r.resources.iter().find(|x| x.binding == b).cloned().unwrap();
        assert_eq!(find(1).image, Some(ImageShape::CUBE));
        assert_eq!(find(2).image, Some(ImageShape::LAYERS));
        assert_eq!(find(9).image, Some(ImageShape::UINT_FLAT));
        assert_eq!(ImageShape::UINT_FLAT.glsl(), "usampler2D");
        assert_eq!(r.output_types, vec![(0, ComponentType::Uint)]);
    }

    #[test]
    fn push_constants_are_flagged() {
        let words = compile(
            "#version 450\n\
             layout(push_constant) uniform P { vec4 c; } p;\n\
             void main() { gl_Position = p.c; }\n",
            ShaderStage::Vertex,
        );
        let r = reflect(&words).unwrap();
        assert!(r.has_push_constants);
        assert!(r.has_entry_point(EXEC_VERTEX, "main"));
    }

    #[test]
    fn rejects_garbage() {
        assert!(reflect(&[1, 2, 3]).is_err());
        assert!(reflect(&[0xdead_beef, 0, 0, 0, 0]).is_err());
        assert!(reflect(&[MAGIC.swap_bytes(), 0, 0, 0, 0])
            .unwrap_err()
            .contains("byte-swapped"));
        // An instruction claiming more words than remain.
        assert!(reflect(&[MAGIC, 0x0001_0300, 0, 1, 0, (9 << 16) | 17]).is_err());
    }
}
