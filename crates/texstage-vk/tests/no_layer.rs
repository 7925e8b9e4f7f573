//! Behaviour without `VK_LAYER_KHRONOS_validation`, simulated by pointing
//! the loader's explicit-layer search path at nothing. Its own test binary
//! because it changes the process environment before any Vulkan call.

use texstage_vk::{Context, ContextDesc, ValidationMode, VkError};

#[test]
fn gpu_missing_validation_layer_is_reported_or_skipped() {
    // The only test in this process, and it runs before the loader is
    // loaded, so no other thread reads the environment concurrently.
    std::env::set_var("VK_LAYER_PATH", "/nonexistent-texstage-layer-dir");

    let err = Context::new(&ContextDesc {
        device_index: None,
        validation: ValidationMode::Required,
        ..Default::default()
    })
    .expect_err("no layer on the search path");
    assert!(matches!(err, VkError::ValidationLayerMissing), "{err:?}");
    assert!(err.to_string().contains("vulkan-validationlayers"));

    for mode in [ValidationMode::IfPresent, ValidationMode::Off] {
        let ctx = Context::new(&ContextDesc {
            device_index: None,
            validation: mode,
            ..Default::default()
        })
        .expect("works without the layer");
        assert!(!ctx.validation_enabled());
        // Nothing to intercept the call, so it is not made.
        assert!(!ctx.debug_trigger_validation_error());
    }
    let messages = texstage_vk::take_validation_messages();
    assert!(messages.is_empty(), "{messages:#?}");
}
