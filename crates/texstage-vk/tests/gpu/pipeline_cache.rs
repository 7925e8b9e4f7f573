//! `VkPipelineCache`: read back, reloaded on a new context, and stale or
//! corrupt initial data rejected with a reason while the context still
//! works.

use texstage_vk::{ClearColor, Context, ContextDesc, DrawInputs, PipelineCacheStatus, ValidationMode};

use crate::common::{assert_no_validation_messages, exact_sampling, fs, quad, quad_desc, vs, PASSTHROUGH_VS};

const COLOR_FS: &str = "#version 450
layout(location = 0) in vec4 v_color;
layout(location = 1) in vec2 v_uv;
layout(location = 0) out vec4 o_color;
void main() { o_color = v_color; }
";

fn context_with(data: Option<Vec<u8>>) -> Context {
    exact_sampling();
    let ctx = Context::new(&ContextDesc {
        validation: ValidationMode::Required,
        pipeline_cache: data,
        ..Default::default()
    })
    .expect("Context::new with ValidationMode::Required");
    assert!(ctx.validation_enabled());
    ctx
}

/// Builds the pass-through pipeline and checks one draw's pixels.
fn draw_works(ctx: &Context) {
    let (v, f) = (vs(PASSTHROUGH_VS), fs(COLOR_FS));
    let pipeline = ctx
        .create_pipeline(&quad_desc("cached", &v, &f, None, &[]))
        .expect("create_pipeline");
    let verts = quad([0.2, 0.4, 0.6, 1.0]);
    let out = ctx
        .draw(
            &pipeline,
            &DrawInputs {
                width: 4,
                height: 4,
                vertex_data: &verts,
                vertex_count: 6,
                uniform_data: None,
                textures: &[],
                clear_color: ClearColor::Unit([1.0, 0.0, 1.0, 1.0]),
                frames: 1,
                viewport_offset: [0.0, 0.0],
                initial_rgba8: None,
            },
        )
        .expect("draw");
    for (i, px) in out.rgba8.chunks_exact(4).enumerate() {
        assert_eq!(px, [51, 102, 153, 255], "pixel {i}");
    }
}

/// Valid data for this device: a context that built one pipeline.
fn valid_data() -> Vec<u8> {
    let ctx = context_with(None);
    assert_eq!(ctx.pipeline_cache_status(), &PipelineCacheStatus::Empty);
    draw_works(&ctx);
    let data = ctx.pipeline_cache_data().expect("vkGetPipelineCacheData");
    assert!(data.len() >= 32, "at least the header: {} bytes", data.len());
    eprintln!("pipeline cache data: {} bytes", data.len());
    let info = ctx.device_info();
    assert_eq!(
        u32::from_le_bytes(data[8..12].try_into().unwrap()),
        info.vendor_id
    );
    assert_eq!(
        u32::from_le_bytes(data[12..16].try_into().unwrap()),
        info.device_id
    );
    assert_eq!(data[16..32], info.pipeline_cache_uuid);
    data
}

fn rejected_reason(ctx: &Context) -> String {
    match ctx.pipeline_cache_status() {
        PipelineCacheStatus::Rejected { reason } => reason.clone(),
        other => panic!("expected Rejected, got {other:?}"),
    }
}

#[test]
fn gpu_pipeline_cache_round_trip_is_loaded() {
    let data = valid_data();
    let ctx = context_with(Some(data.clone()));
    assert_eq!(
        ctx.pipeline_cache_status(),
        &PipelineCacheStatus::Loaded { bytes: data.len() }
    );
    draw_works(&ctx);
    let again = ctx.pipeline_cache_data().expect("read back the reloaded cache");
    assert_eq!(again[..32], data[..32], "same device, same header");
    drop(ctx);
    assert_no_validation_messages();
}

#[test]
fn gpu_pipeline_cache_garbage_is_rejected_and_the_context_works() {
    let garbage: Vec<u8> = (0..4096u32)
        .map(|i| (i.wrapping_mul(2_654_435_761) >> 13) as u8)
        .collect();
    let ctx = context_with(Some(garbage));
    let reason = rejected_reason(&ctx);
    assert!(!reason.is_empty());
    draw_works(&ctx);
    // A rejected start is an empty cache that still fills and reads back.
    let data = ctx.pipeline_cache_data().expect("read back");
    assert!(data.len() >= 32);
    drop(ctx);
    assert_no_validation_messages();
}

#[test]
fn gpu_pipeline_cache_with_another_uuid_is_rejected() {
    let mut data = valid_data();
    data[20] ^= 0xff;
    let ctx = context_with(Some(data));
    let reason = rejected_reason(&ctx);
    assert!(reason.contains("pipelineCacheUUID"), "{reason}");
    draw_works(&ctx);
    drop(ctx);
    assert_no_validation_messages();
}

#[test]
fn gpu_pipeline_cache_with_another_vendor_is_rejected() {
    let mut data = valid_data();
    data[8] ^= 0x01;
    let ctx = context_with(Some(data));
    let reason = rejected_reason(&ctx);
    assert!(reason.contains("vendorID"), "{reason}");
    drop(ctx);
    assert_no_validation_messages();
}

#[test]
fn gpu_pipeline_cache_truncated_header_is_rejected() {
    let data = valid_data();
    for len in [0, 4, 16, 31] {
        let ctx = context_with(Some(data[..len].to_vec()));
        let reason = rejected_reason(&ctx);
        assert!(reason.contains("shorter"), "{len} bytes: {reason}");
        drop(ctx);
    }
    // A header claiming more bytes than there are.
    let mut lying = data[..32].to_vec();
    lying[0..4].copy_from_slice(&64u32.to_le_bytes());
    let ctx = context_with(Some(lying));
    assert!(rejected_reason(&ctx).contains("headerSize"));
    draw_works(&ctx);
    drop(ctx);
    assert_no_validation_messages();
}
