//! Loader, `VkInstance` and the debug messenger.
//!
//! `libvulkan.so.1` is loaded at run time (`ash::Entry::load`), so a machine
//! without Vulkan gets [`VkError::Loader`] rather than a link failure. The
//! instance asks for the loader's version capped at 1.3 (at least 1.1,
//! which `vkGetPhysicalDeviceProperties2` needs). `VK_EXT_debug_utils` is
//! enabled whenever the loader or the validation layer offers it; the
//! surface extensions only when a [`Presentation`] asks for them.
//!
//! [`InstanceShared`] destroys the messenger and then the instance in its
//! `Drop`; it lives inside `DeviceShared`, which destroys the device first.

use std::ffi::CStr;

use ash::vk;

use crate::debug;
use crate::error::{vk_err, Result, VkError};
use crate::surface::Presentation;
use crate::types::ValidationMode;

const VALIDATION_LAYER: &CStr = c"VK_LAYER_KHRONOS_validation";

/// The loader, the instance and (optionally) the debug messenger.
pub(crate) struct InstanceShared {
    pub(crate) raw: ash::Instance,
    /// `VK_EXT_debug_utils` loader and messenger, when enabled.
    debug: Option<(ash::ext::debug_utils::Instance, vk::DebugUtilsMessengerEXT)>,
    /// The `apiVersion` the instance was created with.
    pub(crate) api_version: u32,
    /// Whether `VK_LAYER_KHRONOS_validation` is enabled.
    pub(crate) validation: bool,
    /// Whether the surface extensions of a [`Presentation`] are enabled.
    pub(crate) presentation: bool,
    /// Kept last: the loader library must outlive every function pointer.
    pub(crate) entry: ash::Entry,
}

impl InstanceShared {
    /// Loads Vulkan and creates an instance.
    ///
    /// `with_debug`: enable `VK_EXT_debug_utils` and create the messenger
    /// (when available). `enumerate_devices` passes `false`.
    /// `presentation`: also enable the window system's surface extensions
    /// (a viewer); `None` keeps the instance headless.
    pub(crate) fn new(
        validation: ValidationMode,
        with_debug: bool,
        presentation: Option<&Presentation>,
    ) -> Result<Self> {
        // SAFETY: loading the system Vulkan loader runs its library
        // initialisers; it is the documented way to use the `loaded` feature.
        let entry = unsafe { ash::Entry::load() }.map_err(|e| VkError::Loader(e.to_string()))?;

        // SAFETY: plain global query; no handles involved.
        let loader_version = unsafe { entry.try_enumerate_instance_version() }
            .map_err(driver_error("vkEnumerateInstanceVersion"))?
            .unwrap_or(vk::API_VERSION_1_0);
        if loader_version < vk::API_VERSION_1_1 {
            return Err(VkError::Loader(format!(
                "the Vulkan loader is version {}, 1.1 or newer is needed",
                crate::conv::version_string(loader_version)
            )));
        }
        let api_version = loader_version.min(vk::API_VERSION_1_3);

        let enable_layer = match validation {
            ValidationMode::Off => false,
            ValidationMode::IfPresent | ValidationMode::Required => {
                let present = layer_present(&entry)?;
                if !present && validation == ValidationMode::Required {
                    return Err(match layers_disabled_by_environment() {
                        Some((variable, value)) => VkError::ValidationLayerDisabled { variable, value },
                        None => VkError::ValidationLayerMissing,
                    });
                }
                present
            }
        };

        let enable_debug_utils = with_debug && debug_utils_available(&entry, enable_layer)?;

        let layers: Vec<*const std::ffi::c_char> = if enable_layer {
            vec![VALIDATION_LAYER.as_ptr()]
        } else {
            Vec::new()
        };
        let mut extensions: Vec<*const std::ffi::c_char> = if enable_debug_utils {
            vec![ash::ext::debug_utils::NAME.as_ptr()]
        } else {
            Vec::new()
        };
        if let Some(p) = presentation {
            extensions.extend(p.extensions.iter().map(|n| n.as_ptr()));
        }

        let app_info = vk::ApplicationInfo::default()
            .application_name(c"texstage")
            .application_version(1)
            .engine_name(c"texstage-vk")
            .engine_version(1)
            .api_version(api_version);
        let mut chained_messenger = debug::messenger_create_info();
        let mut create_info = vk::InstanceCreateInfo::default()
            .application_info(&app_info)
            .enabled_layer_names(&layers)
            .enabled_extension_names(&extensions);
        if enable_debug_utils {
            create_info = create_info.push_next(&mut chained_messenger);
        }
        // SAFETY: `create_info` and everything it points to (app info,
        // layer/extension name arrays of 'static C strings, the chained
        // messenger info) outlive the call.
        let raw =
            unsafe { entry.create_instance(&create_info, None) }.map_err(driver_error("vkCreateInstance"))?;

        let mut shared = InstanceShared {
            raw,
            debug: None,
            api_version,
            validation: enable_layer,
            presentation: presentation.is_some(),
            entry,
        };
        if enable_debug_utils {
            let loader = ash::ext::debug_utils::Instance::new(&shared.entry, &shared.raw);
            let info = debug::messenger_create_info();
            // SAFETY: the extension is enabled on this live instance, and
            // `info` outlives the call.
            let messenger = unsafe { loader.create_debug_utils_messenger(&info, None) }
                .map_err(vk_err("vkCreateDebugUtilsMessengerEXT"))?;
            shared.debug = Some((loader, messenger));
        }
        Ok(shared)
    }

    /// Whether `VK_EXT_debug_utils` is enabled on this instance.
    pub(crate) fn debug_utils_enabled(&self) -> bool {
        self.debug.is_some()
    }
}

impl Drop for InstanceShared {
    fn drop(&mut self) {
        if let Some((loader, messenger)) = self.debug.take() {
            // SAFETY: the messenger was created from this instance and is
            // destroyed exactly once; all devices are already destroyed.
            unsafe { loader.destroy_debug_utils_messenger(messenger, None) };
        }
        // SAFETY: every child object (device, messenger) is destroyed; the
        // instance is not used afterwards.
        unsafe { self.raw.destroy_instance(None) };
    }
}

/// A loader call's failure (`vkCreateInstance`, or a global query). The loader answers
/// `ERROR_INCOMPATIBLE_DRIVER` when it finds no driver, and has been seen
/// to answer `ERROR_OUT_OF_HOST_MEMORY` for an ICD manifest that is not
/// JSON: both say which driver files the environment selects.
/// The same for the global queries made before it.
fn driver_error(call: &'static str) -> impl Fn(vk::Result) -> VkError {
    move |result| match result {
        vk::Result::ERROR_INCOMPATIBLE_DRIVER
        | vk::Result::ERROR_INITIALIZATION_FAILED
        | vk::Result::ERROR_OUT_OF_HOST_MEMORY => VkError::NoDriver {
            call,
            result: format!("{result:?}"),
            selected: selected_drivers(),
        },
        other => vk_err(call)(other),
    }
}

/// What `VK_DRIVER_FILES` / `VK_ICD_FILENAMES` select (the Vulkan
/// loader's documentation, "Driver Discovery"), with each named file that
/// is missing or does not start as a JSON object; empty when neither is set.
fn selected_drivers() -> String {
    let mut out = String::new();
    for variable in ["VK_DRIVER_FILES", "VK_ICD_FILENAMES"] {
        let Some(value) = std::env::var_os(variable) else {
            continue;
        };
        let value = value.to_string_lossy().into_owned();
        let problems: Vec<String> = std::env::split_paths(&value)
            .filter(|p| !p.as_os_str().is_empty())
            .filter_map(|p| match std::fs::read(&p) {
                Err(e) => Some(format!("{}: {e}", p.display())),
                Ok(bytes) if bytes.trim_ascii_start().first() != Some(&b'{') => {
                    Some(format!("{} is not a JSON manifest", p.display()))
                }
                Ok(_) => None,
            })
            .collect();
        out.push_str(&format!("; {variable}={value}"));
        if !problems.is_empty() {
            out.push_str(&format!(" ({})", problems.join("; ")));
        }
    }
    out
}

/// The variable that keeps the loader from offering the validation layer,
/// when one does: `VK_LOADER_LAYERS_DISABLE` (loader 1.3.234 and later;
/// its documentation, "Layer Filtering") naming `~all~`, `~explicit~` or
/// a filter that matches the layer's name.
fn layers_disabled_by_environment() -> Option<(&'static str, String)> {
    let variable = "VK_LOADER_LAYERS_DISABLE";
    let value = std::env::var(variable).ok()?;
    let name = "vk_layer_khronos_validation";
    let disables = value.split(',').map(str::trim).any(|f| {
        let f = f.to_ascii_lowercase();
        match f.as_str() {
            "~all~" | "~explicit~" => true,
            _ => {
                let core = f.trim_matches('*');
                !core.is_empty()
                    && match (f.starts_with('*'), f.ends_with('*')) {
                        (true, true) => name.contains(core),
                        (true, false) => name.ends_with(core),
                        (false, true) => name.starts_with(core),
                        (false, false) => name == core,
                    }
            }
        }
    });
    disables.then_some((variable, value))
}

fn layer_present(entry: &ash::Entry) -> Result<bool> {
    // SAFETY: plain global query.
    let layers = unsafe { entry.enumerate_instance_layer_properties() }
        .map_err(driver_error("vkEnumerateInstanceLayerProperties"))?;
    Ok(layers
        .iter()
        .any(|l| l.layer_name_as_c_str() == Ok(VALIDATION_LAYER)))
}

fn debug_utils_available(entry: &ash::Entry, with_layer: bool) -> Result<bool> {
    let has = |layer: Option<&CStr>| -> Result<bool> {
        // SAFETY: plain global query; `layer` is a valid C string.
        let exts = unsafe { entry.enumerate_instance_extension_properties(layer) }
            .map_err(driver_error("vkEnumerateInstanceExtensionProperties"))?;
        Ok(exts
            .iter()
            .any(|e| e.extension_name_as_c_str() == Ok(ash::ext::debug_utils::NAME)))
    };
    Ok(has(None)? || (with_layer && has(Some(VALIDATION_LAYER))?))
}
