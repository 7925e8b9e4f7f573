//! `VK_EXT_debug_utils`: the validation canary and object names.
//!
//! ## Canary
//! As in wgpu-hal, the messenger callback pushes every error-level message
//! (verbatim) and every warning-level message (prefixed `"warning: "`) into
//! a process-global `VALIDATION_CANARY`; tests drain it with
//! [`take_validation_messages`] and fail when it is not empty. The canary is
//! global because the callback has no safe place to find its `Context`; a
//! test binary whose tests run on parallel threads still sees every message
//! (some test drains it), but a deliberate error must live in its own test
//! binary so it cannot be blamed on a neighbour.
//!
//! Info and verbose messages are dropped. Messages whose ID is listed in
//! [`SILENCED_MESSAGE_IDS`] are dropped too; each entry says why.
//!
//! The messenger create info is also chained into `VkInstanceCreateInfo`, so
//! problems during `vkCreateInstance`/`vkDestroyInstance` are caught as well.

use std::ffi::{c_void, CStr, CString};
use std::sync::Mutex;

use ash::vk;

/// Messages received since the last [`take_validation_messages`].
static VALIDATION_CANARY: Mutex<Vec<String>> = Mutex::new(Vec::new());

/// Message-ID names that are never recorded, each with its reason.
/// Empty today: lavapipe + validation layer 1.3.239 report nothing for
/// this crate's usage.
const SILENCED_MESSAGE_IDS: &[&str] = &[];

/// Returns and clears the error-level (verbatim) and warning-level
/// (`"warning: "`-prefixed) messages the debug messenger of any
/// [`crate::Context`] in this process has received since the last call.
pub fn take_validation_messages() -> Vec<String> {
    let mut guard = VALIDATION_CANARY
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    std::mem::take(&mut *guard)
}

fn record(message: String) {
    VALIDATION_CANARY
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner())
        .push(message);
}

/// The create info used both for the messenger and chained into the
/// instance create info.
pub(crate) fn messenger_create_info() -> vk::DebugUtilsMessengerCreateInfoEXT<'static> {
    vk::DebugUtilsMessengerCreateInfoEXT::default()
        .message_severity(
            vk::DebugUtilsMessageSeverityFlagsEXT::ERROR | vk::DebugUtilsMessageSeverityFlagsEXT::WARNING,
        )
        .message_type(
            vk::DebugUtilsMessageTypeFlagsEXT::GENERAL
                | vk::DebugUtilsMessageTypeFlagsEXT::VALIDATION
                | vk::DebugUtilsMessageTypeFlagsEXT::PERFORMANCE,
        )
        .pfn_user_callback(Some(debug_callback))
}

/// Converts a possibly-null C string to an owned `String`.
///
/// # Safety
/// `ptr` is null or points to a NUL-terminated string valid for the call.
unsafe fn lossy(ptr: *const std::ffi::c_char) -> String {
    if ptr.is_null() {
        return String::new();
    }
    // SAFETY: non-null and NUL-terminated per this function's contract.
    let s = unsafe { CStr::from_ptr(ptr) };
    s.to_string_lossy().into_owned()
}

/// <https://registry.khronos.org/vulkan/specs/1.3-extensions/man/html/PFN_vkDebugUtilsMessengerCallbackEXT.html>
unsafe extern "system" fn debug_callback(
    severity: vk::DebugUtilsMessageSeverityFlagsEXT,
    _types: vk::DebugUtilsMessageTypeFlagsEXT,
    p_callback_data: *const vk::DebugUtilsMessengerCallbackDataEXT<'_>,
    _user_data: *mut c_void,
) -> vk::Bool32 {
    if p_callback_data.is_null() {
        return vk::FALSE;
    }
    // SAFETY: the implementation passes a valid callback-data struct that
    // lives for the duration of the callback.
    let data = unsafe { &*p_callback_data };
    // SAFETY: `p_message_id_name` is null or a valid C string (spec).
    let id = unsafe { lossy(data.p_message_id_name) };
    if SILENCED_MESSAGE_IDS.contains(&id.as_str()) {
        return vk::FALSE;
    }
    // SAFETY: `p_message` is a valid C string when non-null (spec).
    let message = unsafe { lossy(data.p_message) };
    if severity.contains(vk::DebugUtilsMessageSeverityFlagsEXT::ERROR) {
        record(message);
    } else if severity.contains(vk::DebugUtilsMessageSeverityFlagsEXT::WARNING) {
        record(format!("warning: {message}"));
    }
    // Returning FALSE is required: the call that triggered it proceeds.
    vk::FALSE
}

/// Names `handle` for validation messages and debuggers; a no-op when
/// `VK_EXT_debug_utils` is not enabled. Naming failures are ignored.
pub(crate) fn set_object_name<H: vk::Handle>(
    debug_utils: Option<&ash::ext::debug_utils::Device>,
    handle: H,
    name: &str,
) {
    let Some(du) = debug_utils else { return };
    let Ok(name) = CString::new(name.replace('\0', " ")) else {
        return;
    };
    let info = vk::DebugUtilsObjectNameInfoEXT::default()
        .object_handle(handle)
        .object_name(&name);
    // SAFETY: `handle` is a live object of the device `du` was loaded for,
    // and `info` (with `name`) outlives the call.
    let _ = unsafe { du.set_debug_utils_object_name(&info) };
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn record_then_take_drains() {
        // Other unit tests never record, so this is the only writer here.
        record("warning: hello".into());
        let got = take_validation_messages();
        assert!(got.iter().any(|m| m == "warning: hello"));
        assert!(!take_validation_messages().iter().any(|m| m == "warning: hello"));
    }
}
