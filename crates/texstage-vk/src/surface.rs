//! Window-system presentation: the instance extensions a window needs
//! ([`Presentation`], from `ash-window`) and the `VkSurfaceKHR` of one
//! window ([`Surface`]).
//!
//! A [`crate::Context`] is headless unless its [`crate::ContextDesc`]
//! carries a [`Presentation`]: only then does the instance enable
//! `VK_KHR_surface` and the platform's surface extension
//! (`ash_window::enumerate_required_extensions`, e.g.
//! `VK_KHR_xlib_surface` on X11) and the device `VK_KHR_swapchain`.
//!
//! The surface keeps an `Arc` of the window it was made from, released
//! only after `vkDestroySurfaceKHR`, so the native window outlives the
//! surface whatever the caller drops first (Vulkan specification,
//! "WSI Surface": the native window must stay valid for the surface's
//! lifetime).

use std::ffi::CStr;
use std::sync::Arc;

use ash::vk;
use raw_window_handle::{HasDisplayHandle, HasWindowHandle};

use crate::device::DeviceShared;
use crate::error::{vk_err, Result, VkError};

/// A window texstage may present to: its display and window handles,
/// shareable across threads (winit's `Window` is one).
pub trait WindowHandles: HasWindowHandle + HasDisplayHandle + Send + Sync {}

impl<T: HasWindowHandle + HasDisplayHandle + Send + Sync> WindowHandles for T {}

/// The instance extensions presenting to one display needs.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Presentation {
    pub(crate) extensions: Vec<&'static CStr>,
}

impl Presentation {
    /// What presenting to windows of `display`'s window system needs
    /// (`VK_KHR_surface` and its platform extension).
    pub fn for_display(display: &impl HasDisplayHandle) -> Result<Presentation> {
        let handle = display
            .display_handle()
            .map_err(|e| VkError::Unsupported(format!("the window system gives no display handle: {e}")))?;
        let names = ash_window::enumerate_required_extensions(handle.as_raw())
            .map_err(vk_err("ash_window::enumerate_required_extensions"))?;
        let extensions = names
            .iter()
            .map(|&p| {
                // SAFETY: ash-window returns pointers to its own 'static,
                // NUL-terminated extension-name constants.
                unsafe { CStr::from_ptr(p) }
            })
            .collect();
        Ok(Presentation { extensions })
    }

    /// The extensions' names, e.g. `["VK_KHR_surface", "VK_KHR_xlib_surface"]`.
    pub fn extension_names(&self) -> Vec<String> {
        self.extensions
            .iter()
            .map(|n| n.to_string_lossy().into_owned())
            .collect()
    }
}

/// One window's `VkSurfaceKHR`, destroyed before the window is released.
pub(crate) struct Surface {
    shared: Arc<DeviceShared>,
    pub(crate) loader: ash::khr::surface::Instance,
    pub(crate) raw: vk::SurfaceKHR,
    /// Released after `raw` is destroyed (`Drop` runs before the fields drop).
    _window: Arc<dyn WindowHandles>,
}

impl Surface {
    /// The surface of `window`, checked presentable from the device's queue.
    pub(crate) fn new(shared: &Arc<DeviceShared>, window: Arc<dyn WindowHandles>) -> Result<Surface> {
        if !shared.swapchain_enabled {
            return Err(VkError::InvalidInput(
                "the context was created without ContextDesc::presentation: it cannot present".into(),
            ));
        }
        let no_handle = |e: raw_window_handle::HandleError| {
            VkError::Unsupported(format!("the window gives no native handle: {e}"))
        };
        let display = window.display_handle().map_err(no_handle)?.as_raw();
        let native = window.window_handle().map_err(no_handle)?.as_raw();
        let instance = &shared.instance;
        // SAFETY: the instance was created with the extensions
        // `Presentation::for_display` named for this window system
        // (`swapchain_enabled` says so); the window is kept alive by
        // `_window` until the surface is destroyed.
        let raw =
            unsafe { ash_window::create_surface(&instance.entry, &instance.raw, display, native, None) }
                .map_err(vk_err("vkCreate*SurfaceKHR"))?;
        let surface = Surface {
            shared: Arc::clone(shared),
            loader: ash::khr::surface::Instance::new(&instance.entry, &instance.raw),
            raw,
            _window: window,
        };
        // SAFETY: the physical device, queue family and surface belong to this instance.
        let supported = unsafe {
            surface.loader.get_physical_device_surface_support(
                shared.physical,
                shared.queue_family,
                surface.raw,
            )
        }
        .map_err(vk_err("vkGetPhysicalDeviceSurfaceSupportKHR"))?;
        if !supported {
            return Err(VkError::Unsupported(format!(
                "queue family {} of the device cannot present to this window",
                shared.queue_family
            )));
        }
        Ok(surface)
    }

    /// `vkGetPhysicalDeviceSurfaceCapabilitiesKHR`.
    pub(crate) fn capabilities(&self) -> Result<vk::SurfaceCapabilitiesKHR> {
        // SAFETY: surface and physical device belong to this instance.
        unsafe {
            self.loader
                .get_physical_device_surface_capabilities(self.shared.physical, self.raw)
        }
        .map_err(vk_err("vkGetPhysicalDeviceSurfaceCapabilitiesKHR"))
    }

    /// `vkGetPhysicalDeviceSurfaceFormatsKHR`.
    pub(crate) fn formats(&self) -> Result<Vec<vk::SurfaceFormatKHR>> {
        // SAFETY: surface and physical device belong to this instance.
        unsafe {
            self.loader
                .get_physical_device_surface_formats(self.shared.physical, self.raw)
        }
        .map_err(vk_err("vkGetPhysicalDeviceSurfaceFormatsKHR"))
    }
}

impl Drop for Surface {
    fn drop(&mut self) {
        // SAFETY: the swapchain made from it is destroyed first (the
        // `WindowTarget` holding this surface destroys it in its own
        // `Drop`, VUID-vkDestroySurfaceKHR-surface-01266); the instance is
        // alive (`shared` holds it).
        unsafe { self.loader.destroy_surface(self.raw, None) };
    }
}
