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
        VkError::Vulkan {
            call: "vulkan",
            result: format!("{result:?}"),
        }
    }
}

/// Builds a `map_err` closure naming the failing Vulkan call.
pub(crate) fn vk_err(call: &'static str) -> impl Fn(vk::Result) -> VkError {
    move |result| VkError::Vulkan {
        call,
        result: format!("{result:?}"),
    }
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
        let e = vk_err("vkCreateImage")(vk::Result::ERROR_OUT_OF_DEVICE_MEMORY);
        assert_eq!(e.to_string(), "vkCreateImage failed: ERROR_OUT_OF_DEVICE_MEMORY");
    }

    #[test]
    fn loader_error_says_what_to_install() {
        let e = VkError::Loader("libvulkan.so.1: not found".into());
        assert!(e.to_string().contains("install libvulkan1 mesa-vulkan-drivers"));
    }
}
