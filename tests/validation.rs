//! The validation harness itself: it must see a real error (so a green suite means something),
//! and a clean render must leave it silent, with nothing alive at teardown.

mod common;

use ash::vk;
use common::*;
use sepao::gpu::Frame;
use sepao::AoParams;

#[test]
fn the_validation_log_catches_an_invalid_call() {
    let device = Gpu::new();
    // A buffer with no usage flags is invalid (VUID-VkBufferCreateInfo-usage-requiredbitmask).
    let info = vk::BufferCreateInfo::default().size(16).usage(vk::BufferUsageFlags::empty());
    // SAFETY: deliberately invalid but harmless; the buffer (if any) is destroyed at once.
    unsafe {
        if let Ok(buffer) = device.raw().create_buffer(&info, None) {
            device.raw().destroy_buffer(buffer, None);
        }
    }
    // Taken out of the log, so that the fixture's own check at the end sees only what follows.
    let messages = device.log.take();
    assert!(messages.iter().any(|m| m.contains("usage")), "the validation layer said nothing: {messages:?}");
}

#[test]
fn a_render_and_its_teardown_raise_no_validation_message() {
    let device = Gpu::new();
    let scene = default_scene();
    let mut frame = Frame::ao_only(&device, &scene, 48, 32).unwrap();
    for variant in sepao::Variant::ALL {
        frame.record_ao(&AoParams { variant, ..AoParams::default() }).unwrap();
        frame.run().unwrap();
        frame.run().unwrap(); // the same command buffer twice: cross-frame hazards
        frame.read_ao().unwrap();
    }
}

/// The fixture itself fails a test that leaves a validation message behind: its check runs when
/// it drops, at the end of the test.
#[test]
#[should_panic(expected = "validation layer reported")]
fn the_fixture_fails_a_test_that_leaves_a_validation_message() {
    let device = Gpu::new();
    let info = vk::BufferCreateInfo::default().size(16).usage(vk::BufferUsageFlags::empty());
    // SAFETY: deliberately invalid but harmless; the buffer (if any) is destroyed at once.
    unsafe {
        if let Ok(buffer) = device.raw().create_buffer(&info, None) {
            device.raw().destroy_buffer(buffer, None);
        }
    }
}
