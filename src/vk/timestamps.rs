//! GPU timestamps: a query pool written between passes, read after the fence.

use super::{CommandBuffer, Device};
use crate::error::{Result, VkResultExt};
use ash::vk;
use std::sync::Arc;

pub struct TimestampPool {
    device: Arc<Device>,
    raw: vk::QueryPool,
    capacity: u32,
}

impl TimestampPool {
    /// `None` when the device's queue has no timestamps (`timestampValidBits` = 0).
    pub fn new(device: &Arc<Device>, name: &str, capacity: u32) -> Result<Option<TimestampPool>> {
        if device.info.timestamp_valid_bits == 0 {
            return Ok(None);
        }
        let info = vk::QueryPoolCreateInfo::default().query_type(vk::QueryType::TIMESTAMP).query_count(capacity);
        // SAFETY: valid device and create info.
        let raw = unsafe { device.raw.create_query_pool(&info, None) }.call("vkCreateQueryPool")?;
        device.set_name(raw, name);
        Ok(Some(TimestampPool { device: device.clone(), raw, capacity }))
    }

    /// Records the reset of the first `count` queries (inside the command buffer, so every
    /// submission of it starts clean).
    pub fn reset(&self, cmd: &CommandBuffer, count: u32) {
        // SAFETY: recording, outside a render pass.
        unsafe { self.device.raw.cmd_reset_query_pool(cmd.raw, self.raw, 0, count.min(self.capacity)) };
    }

    /// Records a timestamp once all earlier commands have completed.
    pub fn write(&self, cmd: &CommandBuffer, index: u32) {
        // SAFETY: recording; index < capacity is the caller's promise (StampWriter::stamp
        // checks it against MAX_PASSES, the pool's capacity less the start stamp).
        debug_assert!(index < self.capacity);
        unsafe { self.device.raw.cmd_write_timestamp(cmd.raw, vk::PipelineStageFlags::BOTTOM_OF_PIPE, self.raw, index) };
    }

    /// Reads `count` timestamps after the submission's fence, in nanoseconds, each masked to
    /// the queue's `timestampValidBits` and scaled by `timestampPeriod`.
    pub fn read_ns(&self, count: u32) -> Result<Vec<f64>> {
        let mut ticks = vec![0u64; count as usize];
        // SAFETY: the queries were written by a submission that has been waited for.
        unsafe {
            self.device.raw.get_query_pool_results(self.raw, 0, &mut ticks, vk::QueryResultFlags::TYPE_64 | vk::QueryResultFlags::WAIT)
        }
        .call("vkGetQueryPoolResults")?;
        let bits = self.device.info.timestamp_valid_bits;
        let mask = if bits >= 64 { u64::MAX } else { (1u64 << bits) - 1 };
        let period = self.device.info.timestamp_period_ns as f64;
        Ok(ticks.into_iter().map(|t| (t & mask) as f64 * period).collect())
    }

    /// Elapsed time between consecutive stamps, in ms, handling wrap-around of the valid bits.
    pub fn intervals_ms(&self, stamps_ns: &[f64]) -> Vec<f64> {
        let bits = self.device.info.timestamp_valid_bits;
        let wrap = if bits >= 64 { f64::INFINITY } else { (1u64 << bits) as f64 * self.device.info.timestamp_period_ns as f64 };
        stamps_ns
            .windows(2)
            .map(|w| {
                let d = w[1] - w[0];
                (if d < 0.0 { d + wrap } else { d }) / 1e6
            })
            .collect()
    }
}

impl Drop for TimestampPool {
    fn drop(&mut self) {
        // SAFETY: no pending submission uses it.
        unsafe { self.device.raw.destroy_query_pool(self.raw, None) };
    }
}
