//! Every error path of a draw gives back what it created: a draw that
//! fails part-way (here: at each device-memory allocation in turn, by a
//! memory budget) leaves the memory in use as it found it, and the
//! validation layer, which reports every object still alive when the
//! device is destroyed (VUID-vkDestroyDevice-device-05137), stays silent.

use std::path::Path;

use texstage::render::render_scene_file;
use texstage::RenderError;
use texstage_vk::VkError;

use crate::harness::{with_gpu, with_gpu_messages};

/// A scene of two passes with textures, so a draw allocates textures,
/// staging and vertex buffers, a target, its readback and the previous
/// pass's target.
const SCENE: &str = "../../scenes/dot3_two_pass.toml";

#[test]
fn the_leak_canary_fires() {
    // Without it the silence asserted below could mean the layer never
    // looks: an object left alive must be reported at device destruction.
    let (leaked, messages) = with_gpu_messages(|gpu| {
        let renderer = gpu.renderer(None);
        renderer.debug_leak_buffer()
    });
    assert!(leaked, "the validation layer is not active");
    assert!(
        messages
            .iter()
            .any(|m| m.contains("has not been destroyed") || m.contains("05137")),
        "no leak report at device destruction: {messages:?}"
    );
}

#[test]
fn a_draw_failing_at_any_allocation_releases_everything() {
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join(SCENE);
    let mut failures = Vec::new();
    let mut budget = 0u64;
    loop {
        let outcome = with_gpu(|gpu| {
            let mut renderer = gpu.renderer_with_budget(budget);
            let before = renderer.memory_in_use();
            let result = render_scene_file(&mut renderer, &scene, 1);
            let after = renderer.memory_in_use();
            (result.map(|_| ()), before, after)
        });
        match outcome {
            (Ok(()), ..) => break,
            (Err(RenderError::Vulkan(VkError::OutOfMemory { result, .. })), before, after) => {
                assert_eq!(
                    after,
                    before,
                    "budget {budget}: the failed draw kept {} bytes",
                    after - before
                );
                failures.push(result);
            }
            (Err(e), ..) => panic!("budget {budget}: expected out of memory, got {e}"),
        }
        assert!(failures.len() < 200, "the draw never fitted: {failures:?}");
        // Each failure names how much was in use: the next budget lets
        // that allocation through and fails at a later one.
        budget = next_budget(failures.last().map(String::as_str), budget);
    }
    eprintln!(
        "the draw failed cleanly at {} allocations: {failures:#?}",
        failures.len()
    );
    // The draw failed at several different points, each released cleanly.
    assert!(failures.len() >= 4, "{failures:?}");
}

/// The budget that lets the allocation refused with `refusal` through.
fn next_budget(refusal: Option<&str>, budget: u64) -> u64 {
    let numbers: Vec<u64> = refusal
        .unwrap_or_default()
        .split(|c: char| !c.is_ascii_digit())
        .filter_map(|n| n.parse().ok())
        .collect();
    match numbers.as_slice() {
        // "{size} more bytes would pass the memory budget of {budget} bytes ({before} in use)"
        [size, _, before] => before + size,
        _ => budget + (1 << 20),
    }
}
