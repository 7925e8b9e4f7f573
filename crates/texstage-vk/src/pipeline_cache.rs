//! The context's one `VkPipelineCache`, and the check of caller-supplied
//! initial data against the device before Vulkan ever sees it.
//!
//! Vulkan drivers must tolerate incompatible cache data, but a stale file
//! from another driver or device is better reported than silently ignored,
//! so [`check_header`] validates the "Pipeline cache header"
//! (`VkPipelineCacheHeaderVersionOne`, least significant byte first):
//!
//! | offset | field                 |
//! |--------|-----------------------|
//! | 0      | `headerSize` (u32, >= 32, <= data length) |
//! | 4      | `headerVersion` (u32, `VK_PIPELINE_CACHE_HEADER_VERSION_ONE`) |
//! | 8      | `vendorID` (u32)      |
//! | 12     | `deviceID` (u32)      |
//! | 16     | `pipelineCacheUUID` (16 bytes) |
//!
//! Rejected data is not passed to `vkCreatePipelineCache`; the cache starts
//! empty and [`PipelineCacheStatus::Rejected`] says why. The cache is
//! created without `EXTERNALLY_SYNCHRONIZED`, so the driver synchronises
//! concurrent `vkCreateGraphicsPipelines` and `vkGetPipelineCacheData`
//! internally. It lives in `DeviceShared` and is destroyed just before the
//! device.

use ash::vk;

use crate::adapter::DeviceInfo;
use crate::error::{vk_err, Result};

/// Size of `VkPipelineCacheHeaderVersionOne`.
pub(crate) const HEADER_SIZE: usize = 32;

/// What became of [`crate::ContextDesc::pipeline_cache`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum PipelineCacheStatus {
    /// No initial data was given; the cache started empty.
    Empty,
    /// The initial data matched this device and was handed to Vulkan.
    Loaded {
        /// Length of the initial data.
        bytes: usize,
    },
    /// The initial data was stale or corrupt and was not used; the cache
    /// started empty.
    Rejected {
        /// Why, e.g. `pipelineCacheUUID ... does not match the device's ...`.
        reason: String,
    },
}

fn u32_at(data: &[u8], offset: usize) -> u32 {
    let mut b = [0u8; 4];
    b.copy_from_slice(&data[offset..offset + 4]);
    u32::from_le_bytes(b)
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// Checks `data`'s header against `device`; `Err` carries the reason.
pub(crate) fn check_header(data: &[u8], device: &DeviceInfo) -> std::result::Result<(), String> {
    if data.len() < HEADER_SIZE {
        return Err(format!(
            "{} bytes is shorter than the {HEADER_SIZE}-byte pipeline cache header",
            data.len()
        ));
    }
    let header_size = u32_at(data, 0);
    if (header_size as usize) < HEADER_SIZE || header_size as usize > data.len() {
        return Err(format!(
            "headerSize {header_size} is outside {HEADER_SIZE}..={}",
            data.len()
        ));
    }
    let version = u32_at(data, 4);
    if version != vk::PipelineCacheHeaderVersion::ONE.as_raw() as u32 {
        return Err(format!(
            "headerVersion {version} is not VK_PIPELINE_CACHE_HEADER_VERSION_ONE"
        ));
    }
    let (vendor, device_id) = (u32_at(data, 8), u32_at(data, 12));
    if vendor != device.vendor_id {
        return Err(format!(
            "vendorID {vendor:#x} does not match the device's {:#x}",
            device.vendor_id
        ));
    }
    if device_id != device.device_id {
        return Err(format!(
            "deviceID {device_id:#x} does not match the device's {:#x}",
            device.device_id
        ));
    }
    let uuid = &data[16..32];
    if uuid != device.pipeline_cache_uuid {
        return Err(format!(
            "pipelineCacheUUID {} does not match the device's {} (another driver version?)",
            hex(uuid),
            hex(&device.pipeline_cache_uuid)
        ));
    }
    Ok(())
}

/// Creates the cache, with `initial` when it passes [`check_header`].
pub(crate) fn create(
    dev: &ash::Device,
    device: &DeviceInfo,
    initial: Option<&[u8]>,
) -> Result<(vk::PipelineCache, PipelineCacheStatus)> {
    let (data, mut status) = match initial {
        None => (None, PipelineCacheStatus::Empty),
        Some(data) => match check_header(data, device) {
            Ok(()) => (Some(data), PipelineCacheStatus::Loaded { bytes: data.len() }),
            Err(reason) => (None, PipelineCacheStatus::Rejected { reason }),
        },
    };
    if let Some(data) = data {
        let info = vk::PipelineCacheCreateInfo::default().initial_data(data);
        // SAFETY: `data` outlives the call and its header was checked
        // against this device; the driver validates the rest.
        match unsafe { dev.create_pipeline_cache(&info, None) } {
            Ok(cache) => return Ok((cache, status)),
            Err(e) => {
                status = PipelineCacheStatus::Rejected {
                    reason: format!("vkCreatePipelineCache refused the data: {e:?}"),
                };
            }
        }
    }
    let info = vk::PipelineCacheCreateInfo::default();
    // SAFETY: an empty cache; no pointers besides the create info.
    let cache = unsafe { dev.create_pipeline_cache(&info, None) }.map_err(vk_err("vkCreatePipelineCache"))?;
    Ok((cache, status))
}

/// The cache's current contents (`vkGetPipelineCacheData`; ash runs the
/// size query, then the fill, retrying while it returns `VK_INCOMPLETE`).
pub(crate) fn data(dev: &ash::Device, cache: vk::PipelineCache) -> Result<Vec<u8>> {
    // SAFETY: `cache` is a live cache of `dev`, internally synchronised.
    unsafe { dev.get_pipeline_cache_data(cache) }.map_err(vk_err("vkGetPipelineCacheData"))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn device() -> DeviceInfo {
        DeviceInfo {
            index: 0,
            name: "test".into(),
            device_type: "cpu".into(),
            driver_name: String::new(),
            driver_info: String::new(),
            api_version: "1.3.0".into(),
            driver_version: 1,
            vendor_id: 0x10005,
            device_id: 0,
            pipeline_cache_uuid: *b"0123456789abcdef",
            limits: Default::default(),
        }
    }

    fn header(d: &DeviceInfo) -> Vec<u8> {
        let mut h = Vec::new();
        for v in [32u32, 1, d.vendor_id, d.device_id] {
            h.extend_from_slice(&v.to_le_bytes());
        }
        h.extend_from_slice(&d.pipeline_cache_uuid);
        h.extend_from_slice(&[0; 4]);
        h
    }

    #[test]
    fn matching_header_is_accepted() {
        let d = device();
        assert_eq!(check_header(&header(&d), &d), Ok(()));
        assert_eq!(check_header(&header(&d)[..32], &d), Ok(()));
    }

    #[test]
    fn every_mismatch_has_a_reason() {
        let d = device();
        let cases: [(usize, u8, &str); 6] = [
            (0, 31, "headerSize 31"),
            (0, 200, "headerSize 200"),
            (4, 2, "headerVersion 2"),
            (8, 0x06, "vendorID 0x10006"),
            (12, 7, "deviceID 0x7"),
            (31, b'X', "pipelineCacheUUID"),
        ];
        for (offset, byte, expected) in cases {
            let mut h = header(&d);
            h[offset] = byte;
            let reason = check_header(&h, &d).expect_err(expected);
            assert!(reason.contains(expected), "{reason}");
        }
    }

    #[test]
    fn short_or_garbage_data_never_panics() {
        let d = device();
        for len in 0..HEADER_SIZE {
            let reason = check_header(&header(&d)[..len], &d).unwrap_err();
            assert!(reason.contains("shorter"), "{reason}");
        }
        let mut x = 0x9e37_79b9_7f4a_7c15u64;
        for len in 0..300 {
            let bytes: Vec<u8> = (0..len)
                .map(|_| {
                    x ^= x << 13;
                    x ^= x >> 7;
                    x ^= x << 17;
                    x as u8
                })
                .collect();
            assert!(check_header(&bytes, &d).is_err());
        }
    }

    #[test]
    fn context_desc_debug_shows_the_cache_length_only() {
        let desc = crate::ContextDesc {
            pipeline_cache: Some(vec![7; 100_000]),
            ..Default::default()
        };
        let text = format!("{desc:?}");
        assert!(text.contains("100000 bytes"), "{text}");
        assert!(text.len() < 200, "{text}");
    }
}
