//! Device enumeration and selection.

use texstage_vk::{enumerate_devices, Context, ContextDesc, ValidationMode, VkError};

use crate::common::{assert_no_validation_messages, exact_sampling, with_context};

#[test]
fn gpu_enumerate_devices_lists_lavapipe() {
    exact_sampling();
    let devices = enumerate_devices().expect("enumerate_devices");
    for d in &devices {
        eprintln!("{d:#?}");
    }
    let lvp = devices
        .iter()
        .find(|d| d.name.contains("llvmpipe"))
        .expect("lavapipe (llvmpipe) is listed");
    assert_eq!(lvp.device_type, "cpu");
    assert_eq!(lvp.vendor_id, 0x10005);
    assert!(lvp.api_version.starts_with("1."), "{}", lvp.api_version);
    assert_eq!(lvp.api_version.split('.').count(), 3);
    assert!(lvp.limits.max_image_dimension_2d >= 4096);
    assert!(lvp.limits.max_per_stage_descriptor_samplers >= 16);
    assert!(lvp.limits.max_vertex_input_attributes >= 16);
    for (i, d) in devices.iter().enumerate() {
        assert_eq!(d.index, i);
    }
}

#[test]
fn gpu_default_device_is_reported() {
    with_context(|ctx| {
        let info = ctx.device_info();
        assert!(!info.name.is_empty());
        exact_sampling();
        let listed = enumerate_devices().unwrap();
        assert_eq!(listed[info.index].name, info.name);
    });
}

#[test]
fn gpu_device_index_out_of_range_lists_devices() {
    exact_sampling();
    let err = Context::new(&ContextDesc {
        device_index: Some(99),
        validation: ValidationMode::Required,
        ..Default::default()
    })
    .expect_err("index 99 does not exist");
    match &err {
        VkError::DeviceIndex {
            index,
            count,
            available,
        } => {
            assert_eq!(*index, 99);
            assert!(*count >= 1);
            assert!(available.contains("llvmpipe"), "{available}");
        }
        other => panic!("expected DeviceIndex, got {other:?}"),
    }
    assert!(err.to_string().contains("llvmpipe"));
    assert_no_validation_messages();
}

#[test]
fn gpu_explicit_device_index_opens_that_device() {
    exact_sampling();
    let devices = enumerate_devices().unwrap();
    let idx = devices.iter().position(|d| d.name.contains("llvmpipe")).unwrap();
    let ctx = Context::new(&ContextDesc {
        device_index: Some(idx),
        validation: ValidationMode::Required,
        ..Default::default()
    })
    .unwrap();
    assert_eq!(ctx.device_info().index, idx);
    assert!(ctx.device_info().name.contains("llvmpipe"));
    drop(ctx);
    assert_no_validation_messages();
}
