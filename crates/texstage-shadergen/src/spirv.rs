//! GLSL → SPIR-V with the `glslang` crate, serving `#include`s from the
//! helper library in `shaders/` (embedded at build time, so the binary does
//! not depend on the checkout).

use glslang::include::{IncludeHandler, IncludeResult, IncludeType};
use glslang::{
    Compiler, CompilerOptions, Program, Shader, ShaderInput, ShaderSource, ShaderStage, SourceLanguage,
    SpirvVersion, Target, VulkanVersion,
};

use crate::GenError;

/// The helper libraries generated shaders may include, by file name.
pub const HELPER_LIBRARIES: &[(&str, &str)] = &[
    (
        "texstage_fast.glsl",
        include_str!("../../../shaders/texstage_fast.glsl"),
    ),
    (
        "texstage_quantized.glsl",
        include_str!("../../../shaders/texstage_quantized.glsl"),
    ),
    (
        "texstage_exact.glsl",
        include_str!("../../../shaders/texstage_exact.glsl"),
    ),
];

/// Which pipeline stage a source is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// Vertex shader.
    Vertex,
    /// Fragment shader.
    Fragment,
}

struct HelperIncludes;

impl IncludeHandler for HelperIncludes {
    fn include(
        &mut self,
        _ty: IncludeType,
        header: &str,
        _includer: &str,
        _depth: usize,
    ) -> Option<IncludeResult> {
        HELPER_LIBRARIES
            .iter()
            .find(|(name, _)| *name == header)
            .map(|(name, data)| IncludeResult {
                name: (*name).to_string(),
                data: (*data).to_string(),
            })
    }
}

/// The glslang version string the crate links (part of disk-cache keys).
pub fn glslang_version() -> &'static str {
    "glslang-rs 0.9.1"
}

/// Compiles one GLSL source to SPIR-V words for Vulkan 1.1 / SPIR-V 1.3.
pub fn compile_glsl(stage: Stage, source: &str) -> Result<Vec<u32>, GenError> {
    let compiler = Compiler::acquire().ok_or(GenError::CompilerUnavailable)?;
    let glslang_stage = match stage {
        Stage::Vertex => ShaderStage::Vertex,
        Stage::Fragment => ShaderStage::Fragment,
    };
    if source.contains('\0') {
        return Err(GenError::Glslang {
            stage,
            log: "source contains a NUL byte".into(),
        });
    }
    let source_text = source;
    // glslang-rs's From<String> unwraps CString::new, so NUL is ruled out above.
    let source = ShaderSource::from(source.to_string());
    let options = CompilerOptions {
        source_language: SourceLanguage::GLSL,
        target: Target::Vulkan {
            version: VulkanVersion::Vulkan1_1,
            spirv_version: SpirvVersion::SPIRV1_3,
        },
        version_profile: None,
        ..CompilerOptions::default()
    };
    let mut includes = HelperIncludes;
    let input = ShaderInput::new(
        &source,
        glslang_stage,
        &options,
        None::<&[(&str, Option<&str>)]>,
        Some(&mut includes),
    )
    .map_err(|e| GenError::Glslang {
        stage,
        log: e.to_string(),
    })?;
    let shader = Shader::new(compiler, input)
        .parse()
        .map_err(|e| GenError::Glslang {
            stage,
            log: with_generated_lines(&e.to_string(), source_text),
        })?;
    let mut program = Program::new(compiler);
    program.add_shader(&shader);
    program.compile(glslang_stage).map_err(|e| GenError::Glslang {
        stage,
        log: with_generated_lines(&e.to_string(), source_text),
    })
}

/// `log` with each error's generated line quoted under it: glslang names
/// lines of the main source as `ERROR: 0:LINE:`, and the generated text
/// is not on disk for the reader to look up.
fn with_generated_lines(log: &str, source: &str) -> String {
    let lines: Vec<&str> = source.lines().collect();
    let mut out = String::new();
    for entry in log.lines() {
        out.push_str(entry);
        out.push('\n');
        let line_no = entry
            .trim_start()
            .strip_prefix("ERROR: 0:")
            .and_then(|rest| rest.split(':').next())
            .and_then(|n| n.trim().parse::<usize>().ok());
        if let Some(text) = line_no.and_then(|n| lines.get(n.checked_sub(1)?)) {
            out.push_str(&format!(
                "  generated GLSL line {}: {}\n",
                line_no.unwrap_or(0),
                text.trim()
            ));
        }
    }
    out.trim_end().to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_rejected_shader_names_the_generated_line() {
        let source =
            "#version 450\nlayout(location = 0) out vec4 o;\nvoid main() {\n    o = undefined_thing;\n}\n";
        let e = compile_glsl(Stage::Fragment, source).unwrap_err().to_string();
        assert!(e.contains("a texstage bug"), "{e}");
        assert!(e.contains("generated GLSL line 4: o = undefined_thing;"), "{e}");
    }
}
