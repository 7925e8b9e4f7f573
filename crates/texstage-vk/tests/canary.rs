//! Proves the validation canary can fail: a deliberate invalid call must be
//! recorded. Its own test binary (process), so the error cannot be picked
//! up by an unrelated test's canary check.

mod common;

use texstage_vk::take_validation_messages;

#[test]
fn gpu_validation_canary_catches_deliberate_error() {
    let ctx = common::context();
    common::assert_no_validation_messages();
    assert!(ctx.debug_trigger_validation_error(), "validation is enabled");
    let messages = take_validation_messages();
    assert!(
        messages
            .iter()
            .any(|m| m.contains("VUID-VkSamplerCreateInfo-maxLod-01973")),
        "expected the maxLod VUID, got {messages:#?}"
    );
    // Drained: the next check is clean again.
    drop(ctx);
    common::assert_no_validation_messages();
}
