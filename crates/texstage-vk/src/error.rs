//! The crate's one error type.
//!
//! Every fallible Vulkan call is mapped with [`vk_err`], which records the
//! name of the call beside the `VkResult` code, so a failure reads
//! `vkCreateImage failed: ERROR_OUT_OF_DEVICE_MEMORY` instead of a bare code.
//! Caller mistakes (sizes, lengths, bindings) are caught before any Vulkan
//! call and reported as [`VkError::InvalidInput`].

use ash::vk;

/// Everything that can go wrong in this crate.
#[derive(Debug, thiserror::Error)]
pub enum VkError {
    /// The Vulkan loader (`libvulkan.so.1`) could not be loaded or is too old.
    #[error("cannot load the Vulkan loader: {0} (install libvulkan1 mesa-vulkan-drivers)")]
    Loader(String),
    /// The instance exposes no physical device with a graphics queue.
    #[error(
        "no Vulkan device with a graphics queue was found (install mesa-vulkan-drivers for lavapipe, \
         and check that VK_ICD_FILENAMES / VK_DRIVER_FILES, if set, name its manifest)"
    )]
    NoDevice,
    /// `ContextDesc::device_index` is out of range.
    #[error("device index {index} is out of range; {count} device(s) available:\n{available}")]
    DeviceIndex {
        /// The index asked for.
        index: usize,
        /// How many devices there are.
        count: usize,
        /// One line per device: `index: name (type, driver)`.
        available: String,
    },
    /// `ValidationMode::Required` but `VK_LAYER_KHRONOS_validation` is absent.
    #[error(
        "VK_LAYER_KHRONOS_validation was required but is not installed (install vulkan-validationlayers)"
    )]
    ValidationLayerMissing,
    /// `ValidationMode::Required` but the environment hides the layer from
    /// the loader (`VK_LOADER_LAYERS_DISABLE`), installed or not.
    #[error(
        "VK_LAYER_KHRONOS_validation was required but the environment disables it ({variable}={value})\n  \
         help: unset {variable}, or run with --validation off"
    )]
    ValidationLayerDisabled {
        /// The variable.
        variable: &'static str,
        /// Its value.
        value: String,
    },
    /// The loader found no driver it could use: none installed, or
    /// the ICD manifests the environment selects are missing or not JSON.
    #[error(
        "{call} failed: {result}: no usable Vulkan driver{selected}\n  \
         help: install lavapipe, Mesa's CPU driver (apt-get install mesa-vulkan-drivers), and select it with \
         VK_ICD_FILENAMES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json (VK_DRIVER_FILES on newer loaders); \
         a file named there must be the driver's JSON manifest"
    )]
    NoDriver {
        /// The loader call that failed (`vkCreateInstance`, or a query before it).
        call: &'static str,
        /// The `VkResult`.
        result: String,
        /// What the environment selects, and what is wrong with it (or empty).
        selected: String,
    },
    /// A Vulkan call ran out of host or device memory.
    #[error(
        "{call} failed: {result}\n  \
         help: render at a smaller size (--size, or the scene's `size`), use smaller or fewer textures, or \
         free memory; lavapipe takes its device memory from system RAM (docs/limits.md lists what one \
         draw may use)"
    )]
    OutOfMemory {
        /// The Vulkan entry point.
        call: &'static str,
        /// `ERROR_OUT_OF_HOST_MEMORY` or `ERROR_OUT_OF_DEVICE_MEMORY` and
        /// what it means, or the budget that refused the allocation.
        result: String,
    },
    /// The device was lost: the driver crashed, was reset, or timed a draw out.
    #[error(
        "{call} failed: ERROR_DEVICE_LOST: the Vulkan device stopped working (a driver crash or reset, \
         or a draw the driver timed out); no output was written\n  \
         help: run again; if it repeats, try a smaller size or the built-in lavapipe driver (unset \
         TEXSTAGE_ANY_DEVICE), and report it with the output of `texstage info`"
    )]
    DeviceLost {
        /// The Vulkan entry point.
        call: &'static str,
    },
    /// A Vulkan call returned an error code.
    #[error("{call} failed: {result}")]
    Vulkan {
        /// The Vulkan entry point, e.g. `vkCreateImage`.
        call: &'static str,
        /// The `VkResult`, e.g. `ERROR_OUT_OF_DEVICE_MEMORY`.
        result: String,
    },
    /// The caller's input was rejected before any Vulkan call was made.
    #[error("invalid input: {0}")]
    InvalidInput(String),
    /// The device lacks a feature the request needs (e.g. a memory type).
    #[error("unsupported: {0}")]
    Unsupported(String),
}

/// Crate-wide result alias.
pub type Result<T, E = VkError> = std::result::Result<T, E>;

impl From<vk::Result> for VkError {
    fn from(result: vk::Result) -> Self {
        from_result("vulkan", result)
    }
}

/// The error for `call` returning `result`: out-of-memory and device-lost
/// codes get their own message with what to do, every other code its name.
fn from_result(call: &'static str, result: vk::Result) -> VkError {
    match result {
        vk::Result::ERROR_OUT_OF_HOST_MEMORY | vk::Result::ERROR_OUT_OF_DEVICE_MEMORY => {
            VkError::OutOfMemory {
                call,
                result: format!("{result:?}: the Vulkan driver ran out of memory"),
            }
        }
        vk::Result::ERROR_DEVICE_LOST => VkError::DeviceLost { call },
        _ => VkError::Vulkan {
            call,
            result: format!("{result:?}"),
        },
    }
}

/// Builds a `map_err` closure naming the failing Vulkan call.
pub(crate) fn vk_err(call: &'static str) -> impl Fn(vk::Result) -> VkError {
    move |result| from_result(call, result)
}

/// Shorthand for an [`VkError::InvalidInput`] error.
pub(crate) fn invalid<T>(message: impl Into<String>) -> Result<T> {
    Err(VkError::InvalidInput(message.into()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vk_err_names_the_call() {
        let e = vk_err("vkCreateImage")(vk::Result::ERROR_FORMAT_NOT_SUPPORTED);
        assert_eq!(e.to_string(), "vkCreateImage failed: ERROR_FORMAT_NOT_SUPPORTED");
    }

    #[test]
    fn out_of_memory_says_what_to_shrink() {
        for code in [
            vk::Result::ERROR_OUT_OF_DEVICE_MEMORY,
            vk::Result::ERROR_OUT_OF_HOST_MEMORY,
        ] {
            let e = vk_err("vkAllocateMemory")(code);
            assert!(matches!(e, VkError::OutOfMemory { .. }), "{e:?}");
            let text = e.to_string();
            assert!(
                text.starts_with(&format!("vkAllocateMemory failed: {code:?}")),
                "{text}"
            );
            assert!(text.contains("help: render at a smaller size"), "{text}");
        }
    }

    #[test]
    fn device_lost_says_nothing_was_written() {
        let e = vk_err("vkQueueSubmit")(vk::Result::ERROR_DEVICE_LOST);
        assert!(
            matches!(
                e,
                VkError::DeviceLost {
                    call: "vkQueueSubmit"
                }
            ),
            "{e:?}"
        );
        assert!(e.to_string().contains("no output was written"), "{e}");
    }

    #[test]
    fn loader_error_says_what_to_install() {
        let e = VkError::Loader("libvulkan.so.1: not found".into());
        assert!(e.to_string().contains("install libvulkan1 mesa-vulkan-drivers"));
    }
}
