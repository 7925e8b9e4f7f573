//! Vulkan set up wrong by the environment, as a user meets it: no driver
//! file, a driver file that is not JSON, and the validation layer disabled
//! by `VK_LOADER_LAYERS_DISABLE`. Each error says what is missing and how
//! to install or select lavapipe. Its own test binary because it changes
//! the process environment before each Vulkan call.

use texstage_vk::{Context, ContextDesc, ValidationMode, VkError};

fn context(validation: ValidationMode) -> Result<Context, VkError> {
    Context::new(&ContextDesc {
        device_index: None,
        validation,
        ..Default::default()
    })
}

#[test]
fn gpu_a_missing_or_broken_driver_and_a_disabled_layer_are_explained() {
    // The only test in this process: no other thread reads the environment.
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("no_driver");
    std::fs::create_dir_all(&dir).unwrap();
    let saved: Vec<_> = ["VK_DRIVER_FILES", "VK_ICD_FILENAMES"]
        .map(|v| (v, std::env::var_os(v)))
        .into();
    // Before: "vkCreateInstance failed: ERROR_INCOMPATIBLE_DRIVER".
    let missing = dir.join("missing_icd.json");
    let garbage = dir.join("garbage_icd.json");
    std::fs::write(&garbage, "this is not json").unwrap();
    for (icd, why) in [(&missing, "No such file"), (&garbage, "is not a JSON manifest")] {
        for (v, _) in &saved {
            std::env::set_var(v, icd);
        }
        let e = context(ValidationMode::Off).expect_err("no driver").to_string();
        assert!(e.contains("no usable Vulkan driver"), "{e}");
        assert!(
            e.contains(&format!("VK_ICD_FILENAMES={}", icd.display())) && e.contains(why),
            "{e}"
        );
        assert!(
            e.contains("apt-get install mesa-vulkan-drivers") && e.contains("lvp_icd"),
            "{e}"
        );
    }
    for (v, value) in &saved {
        match value {
            Some(value) => std::env::set_var(v, value),
            None => std::env::remove_var(v),
        }
    }
    // Before: "required but is not installed (install vulkan-validationlayers)".
    std::env::set_var("VK_LOADER_LAYERS_DISABLE", "~all~");
    match context(ValidationMode::Required) {
        Err(e @ VkError::ValidationLayerDisabled { .. }) => {
            let text = e.to_string();
            assert!(
                text.contains("the environment disables it (VK_LOADER_LAYERS_DISABLE=~all~)"),
                "{text}"
            );
        }
        // A loader older than 1.3.234 ignores the variable: the layer loads.
        Ok(ctx) => assert!(ctx.validation_enabled()),
        Err(e) => panic!("{e}"),
    }
}
