//! Physical device selection, the logical device, its queue, the memory allocator and
//! one-shot command submission.

use super::instance::Instance;
use super::commands::CommandBuffer;
use crate::error::{Error, Result, VkResultExt};
use ash::vk;
use gpu_allocator::vulkan::{Allocation, AllocationCreateDesc, AllocationScheme, Allocator, AllocatorCreateDesc};
use gpu_allocator::MemoryLocation;
use serde::Serialize;
use std::mem::ManuallyDrop;
use std::sync::{Arc, Mutex};

/// What a report needs to know about the device that ran it.
#[derive(Clone, Debug, Serialize)]
pub struct DeviceInfo {
    pub index: usize,
    pub name: String,
    pub kind: String,
    pub api_version: String,
    pub driver_version: String,
    /// Nanoseconds per timestamp tick.
    pub timestamp_period_ns: f32,
    /// Valid bits of a timestamp on the chosen queue (0: no timestamps).
    pub timestamp_valid_bits: u32,
    pub max_image_dimension_2d: u32,
    /// A CPU implementation (lavapipe): shapes the compute workgroups (see `AoPasses`).
    pub is_cpu: bool,
    pub max_compute_workgroup_invocations: u32,
    pub max_compute_workgroup_size: [u32; 3],
}

pub struct Device {
    pub(crate) instance: Arc<Instance>,
    pub(crate) raw: ash::Device,
    pub(crate) queue: vk::Queue,
    pub(crate) queue_family: u32,
    pub(crate) physical: vk::PhysicalDevice,
    /// `VK_KHR_swapchain` is enabled: the device was opened to present to a surface.
    pub(crate) presents: bool,
    pub(crate) allocator: ManuallyDrop<Mutex<Allocator>>,
    pub(crate) debug_utils: Option<ash::ext::debug_utils::Device>,
    command_pool: Mutex<vk::CommandPool>,
    /// The fence every submission waits on, created once and reset per submission; the lock
    /// also serialises submissions to the queue.
    fence: Mutex<vk::Fence>,
    pub info: DeviceInfo,
}

fn device_kind(t: vk::PhysicalDeviceType) -> &'static str {
    match t {
        vk::PhysicalDeviceType::DISCRETE_GPU => "discrete GPU",
        vk::PhysicalDeviceType::INTEGRATED_GPU => "integrated GPU",
        vk::PhysicalDeviceType::VIRTUAL_GPU => "virtual GPU",
        vk::PhysicalDeviceType::CPU => "CPU",
        _ => "other",
    }
}

fn kind_rank(t: vk::PhysicalDeviceType) -> u32 {
    match t {
        vk::PhysicalDeviceType::DISCRETE_GPU => 0,
        vk::PhysicalDeviceType::INTEGRATED_GPU => 1,
        vk::PhysicalDeviceType::VIRTUAL_GPU => 2,
        vk::PhysicalDeviceType::CPU => 3,
        _ => 4,
    }
}

fn version_string(v: u32) -> String {
    format!("{}.{}.{}", vk::api_version_major(v), vk::api_version_minor(v), vk::api_version_patch(v))
}

/// The driver version as its vendor encodes it (NVIDIA: 10.8.8.6 bits; Mesa: Vulkan style).
fn driver_version_string(vendor: u32, v: u32) -> String {
    if vendor == 0x10de {
        format!("{}.{}.{}.{}", v >> 22, (v >> 14) & 0xff, (v >> 6) & 0xff, v & 0x3f)
    } else {
        version_string(v)
    }
}

struct Candidate {
    physical: vk::PhysicalDevice,
    info: DeviceInfo,
    queue_family: Option<u32>,
    rank: u32,
    /// Vulkan 1.3 with dynamic rendering, which the G-buffer and shadow passes use, and storage
    /// images of the extended formats (pass 1's `rg32f` sums).
    supported: bool,
}

fn candidates(instance: &Instance) -> Result<Vec<Candidate>> {
    // SAFETY: queries on a live instance.
    let physicals = match unsafe { instance.raw.enumerate_physical_devices() } {
        Ok(p) => p,
        Err(vk::Result::ERROR_INITIALIZATION_FAILED) => return Err(Error::NoDevice),
        Err(result) => return Err(Error::Vulkan { call: "vkEnumeratePhysicalDevices", result }),
    };
    let mut out = Vec::new();
    for (index, physical) in physicals.into_iter().enumerate() {
        // SAFETY: `physical` came from this instance.
        let props = unsafe { instance.raw.get_physical_device_properties(physical) };
        // SAFETY: as above.
        let families = unsafe { instance.raw.get_physical_device_queue_family_properties(physical) };
        let wanted = vk::QueueFlags::GRAPHICS | vk::QueueFlags::COMPUTE;
        let family = families.iter().position(|f| f.queue_flags.contains(wanted));
        let info = DeviceInfo {
            index,
            name: props.device_name_as_c_str().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default(),
            kind: device_kind(props.device_type).to_string(),
            api_version: version_string(props.api_version),
            driver_version: driver_version_string(props.vendor_id, props.driver_version),
            timestamp_period_ns: props.limits.timestamp_period,
            timestamp_valid_bits: family.map(|f| families[f].timestamp_valid_bits).unwrap_or(0),
            max_image_dimension_2d: props.limits.max_image_dimension2_d,
            is_cpu: props.device_type == vk::PhysicalDeviceType::CPU,
            max_compute_workgroup_invocations: props.limits.max_compute_work_group_invocations,
            max_compute_workgroup_size: props.limits.max_compute_work_group_size,
        };
        let mut features13 = vk::PhysicalDeviceVulkan13Features::default();
        let mut features = vk::PhysicalDeviceFeatures2::default().push_next(&mut features13);
        if props.api_version >= vk::API_VERSION_1_3 {
            // SAFETY: `physical` came from this instance, which asked for Vulkan 1.3.
            unsafe { instance.raw.get_physical_device_features2(physical, &mut features) };
        }
        let extended_formats = features.features.shader_storage_image_extended_formats == vk::TRUE;
        let supported = props.api_version >= vk::API_VERSION_1_3 && features13.dynamic_rendering == vk::TRUE && extended_formats;
        out.push(Candidate { physical, info, queue_family: family.map(|f| f as u32), rank: kind_rank(props.device_type), supported });
    }
    Ok(out)
}

/// Lists the devices this instance sees (for `sepao info`).
pub fn list_devices(instance: &Instance) -> Result<Vec<DeviceInfo>> {
    Ok(candidates(instance)?.into_iter().map(|c| c.info).collect())
}

impl Device {
    /// Picks a device: `wanted` is an index or a case-insensitive part of the name; without it,
    /// a real GPU first (discrete, then integrated), else a CPU driver such as lavapipe.
    pub fn new(instance: Arc<Instance>, wanted: Option<&str>) -> Result<Arc<Device>> {
        Device::open(instance, wanted, None)
    }

    /// [`Device::new`] for a device that presents to `surface` (its queue can, and
    /// `VK_KHR_swapchain` is enabled). When the device picked cannot present there but another
    /// can, that one is opened instead and the returned note says so.
    pub fn presenting(instance: Arc<Instance>, wanted: Option<&str>, surface: &super::Surface) -> Result<(Arc<Device>, Option<String>)> {
        let all = candidates(&instance)?;
        let can_present = |c: &Candidate| c.supported && c.queue_family.is_some_and(|f| surface.supported_by(c.physical, f));
        let first = Device::pick(&all, wanted)?;
        if can_present(first) {
            return Ok((Device::open(instance, wanted, Some(surface))?, None));
        }
        let Some(other) = all.iter().filter(|c| can_present(c)).min_by_key(|c| (c.rank, c.info.index)) else {
            return Err(Error::Presentation(format!(
                "no Vulkan device can present to this window's surface ({:?} cannot); render offline with `sepao render` instead",
                first.info.name
            )));
        };
        let note = format!("device {:?} cannot present to this window: using {:?} instead", first.info.name, other.info.name);
        Ok((Device::open(instance, Some(&other.info.index.to_string()), Some(surface))?, Some(note)))
    }

    /// The candidate `wanted` names, or the best one.
    fn pick<'a>(all: &'a [Candidate], wanted: Option<&str>) -> Result<&'a Candidate> {
        if all.is_empty() {
            return Err(Error::NoDevice);
        }
        Ok(match wanted {
            Some(w) => {
                let by_index = w.parse::<usize>().ok().and_then(|i| all.iter().position(|c| c.info.index == i));
                let by_name = || all.iter().position(|c| c.info.name.to_lowercase().contains(&w.to_lowercase()));
                let found = by_index.or_else(by_name).ok_or_else(|| Error::DeviceNotFound {
                    wanted: w.to_string(),
                    available: all.iter().map(|c| format!("  {}: {} ({})", c.info.index, c.info.name, c.info.kind)).collect::<Vec<_>>().join("\n"),
                })?;
                &all[found]
            }
            None => all
                .iter()
                .filter(|c| c.queue_family.is_some() && c.supported)
                .min_by_key(|c| (c.rank, c.info.index))
                .unwrap_or(&all[0]),
        })
    }

    fn open(instance: Arc<Instance>, wanted: Option<&str>, surface: Option<&super::Surface>) -> Result<Arc<Device>> {
        let all = candidates(&instance)?;
        let chosen = Device::pick(&all, wanted)?;
        if !chosen.supported {
            return Err(Error::Other(format!(
                "device {:?} (Vulkan {}) lacks Vulkan 1.3 with dynamic rendering and extended storage-image formats, which sepao needs; \
                 update its driver, or pick another with --device (see `sepao info`)",
                chosen.info.name, chosen.info.api_version
            )));
        }
        let queue_family = chosen.queue_family.ok_or_else(|| Error::NoSuitableQueue(chosen.info.name.clone()))?;
        let physical = chosen.physical;

        let priorities = [1.0f32];
        let queue_info = [vk::DeviceQueueCreateInfo::default().queue_family_index(queue_family).queue_priorities(&priorities)];
        let mut features13 = vk::PhysicalDeviceVulkan13Features::default().dynamic_rendering(true);
        let base_features = vk::PhysicalDeviceFeatures::default().shader_storage_image_extended_formats(true);
        let extensions = if surface.is_some() { vec![ash::khr::swapchain::NAME.as_ptr()] } else { vec![] };
        let create_info = vk::DeviceCreateInfo::default()
            .queue_create_infos(&queue_info)
            .enabled_extension_names(&extensions)
            .enabled_features(&base_features)
            .push_next(&mut features13);
        // SAFETY: physical belongs to instance; create_info points to locals alive across the call.
        let raw = unsafe { instance.raw.create_device(physical, &create_info, None) }.call("vkCreateDevice")?;
        // SAFETY: family and index 0 were requested above.
        let queue = unsafe { raw.get_device_queue(queue_family, 0) };

        let allocator = Allocator::new(&AllocatorCreateDesc {
            instance: instance.raw.clone(),
            device: raw.clone(),
            physical_device: physical,
            debug_settings: Default::default(),
            buffer_device_address: false,
            allocation_sizes: Default::default(),
        });
        let allocator = match allocator {
            Ok(a) => a,
            Err(source) => {
                // SAFETY: nothing was created from the device yet.
                unsafe { raw.destroy_device(None) };
                return Err(Error::Allocation { what: "the allocator".into(), source });
            }
        };
        let debug_utils = instance.debug_utils.as_ref().map(|_| ash::ext::debug_utils::Device::new(&instance.raw, &raw));
        let pool_info = vk::CommandPoolCreateInfo::default()
            .queue_family_index(queue_family)
            .flags(vk::CommandPoolCreateFlags::RESET_COMMAND_BUFFER);
        // SAFETY: a valid device and create info.
        let pool = unsafe { raw.create_command_pool(&pool_info, None) };
        let device = Device {
            instance,
            raw,
            queue,
            queue_family,
            physical,
            presents: surface.is_some(),
            allocator: ManuallyDrop::new(Mutex::new(allocator)),
            debug_utils,
            command_pool: Mutex::new(vk::CommandPool::null()),
            fence: Mutex::new(vk::Fence::null()),
            info: chosen.info.clone(),
        };
        // From here on, Device::drop cleans up if anything fails.
        let pool = pool.call("vkCreateCommandPool")?;
        *device.command_pool.lock().map_err(|_| Error::Other("poisoned lock".into()))? = pool;
        // SAFETY: a valid device.
        let fence = unsafe { device.raw.create_fence(&vk::FenceCreateInfo::default(), None) }.call("vkCreateFence")?;
        *device.fence.lock().map_err(|_| Error::Other("poisoned lock".into()))? = fence;
        let device = Arc::new(device);
        device.set_name(device.queue, "sepao queue");
        device.set_name(pool, "sepao command pool");
        Ok(device)
    }

    /// Gives a Vulkan object a debug name (shown by validation messages and debuggers).
    pub fn set_name<H: vk::Handle>(&self, handle: H, name: &str) {
        let Some(du) = &self.debug_utils else { return };
        let Ok(name) = std::ffi::CString::new(name) else { return };
        let info = vk::DebugUtilsObjectNameInfoEXT::default().object_handle(handle).object_name(&name);
        // SAFETY: the handle belongs to this device; naming failures are not errors.
        let _ = unsafe { du.set_debug_utils_object_name(&info) };
    }

    pub fn raw(&self) -> &ash::Device {
        &self.raw
    }

    pub fn validation_log(&self) -> super::ValidationLog {
        self.instance.validation_log()
    }

    /// Runs `f` with the command pool, holding its lock: allocating and freeing command buffers
    /// need the pool externally synchronised. (Recording is too; this crate records on one
    /// thread at a time, see `vk/mod.rs`.)
    pub(crate) fn with_command_pool<R>(&self, f: impl FnOnce(vk::CommandPool) -> R) -> Result<R> {
        let pool = self.command_pool.lock().map_err(|_| Error::Other("command pool lock poisoned".into()))?;
        Ok(f(*pool))
    }

    /// Memory for a buffer or an image, from the allocator: the one allocation path. `what`
    /// names the object in the error (its kind, name and size).
    pub(crate) fn allocate(&self, name: &str, requirements: vk::MemoryRequirements, location: MemoryLocation, linear: bool, what: impl FnOnce() -> String) -> Result<Allocation> {
        self.allocator
            .lock()
            .map_err(|_| Error::Other("allocator lock poisoned".into()))?
            .allocate(&AllocationCreateDesc { name, requirements, location, linear, allocation_scheme: AllocationScheme::GpuAllocatorManaged })
            .map_err(|source| Error::Allocation { what: what(), source })
    }

    /// Gives memory from [`Device::allocate`] back (its buffer or image destroyed first).
    pub(crate) fn free(&self, allocation: Allocation) {
        if let Ok(mut allocator) = self.allocator.lock() {
            let _ = allocator.free(allocation);
        }
    }

    /// Allocates a primary command buffer from the device's pool.
    pub fn command_buffer(self: &Arc<Self>, name: &str) -> Result<CommandBuffer> {
        CommandBuffer::new(self, name)
    }

    /// Submits recorded work and waits for it with a fence.
    pub fn submit_and_wait(&self, cmd: &CommandBuffer) -> Result<()> {
        self.submit_with_semaphores_and_wait(cmd, &[], &[])
    }

    /// Submits recorded work that first waits for `wait` (each at its stage) and signals
    /// `signal` when done, then waits for it with the fence: a presented frame's submission.
    pub(crate) fn submit_with_semaphores_and_wait(&self, cmd: &CommandBuffer, wait: &[(vk::Semaphore, vk::PipelineStageFlags)], signal: &[vk::Semaphore]) -> Result<()> {
        let fence = self.fence.lock().map_err(|_| Error::Other("poisoned lock".into()))?;
        let buffers = [cmd.raw];
        let (wait_semaphores, wait_stages): (Vec<_>, Vec<_>) = wait.iter().copied().unzip();
        let submit = [vk::SubmitInfo::default()
            .command_buffers(&buffers)
            .wait_semaphores(&wait_semaphores)
            .wait_dst_stage_mask(&wait_stages)
            .signal_semaphores(signal)];
        // SAFETY: the fence is unsignalled and unused between submissions (each one is waited
        // for under the lock held here); the command buffer is recorded and not pending.
        unsafe {
            self.raw.reset_fences(&[*fence]).call("vkResetFences")?;
            self.raw.queue_submit(self.queue, &submit, *fence).call("vkQueueSubmit")?;
            self.raw.wait_for_fences(&[*fence], true, u64::MAX).call("vkWaitForFences")
        }
    }

    /// Runs `f` with the queue while holding the submission lock: for the queue calls other
    /// than submissions (a present), which need the queue externally synchronised too.
    pub(crate) fn with_queue<R>(&self, f: impl FnOnce(vk::Queue) -> R) -> Result<R> {
        let _submissions = self.fence.lock().map_err(|_| Error::Other("poisoned lock".into()))?;
        Ok(f(self.queue))
    }

    /// The queue family the device's one queue is from.
    pub fn queue_family_index(&self) -> u32 {
        self.queue_family
    }
}

impl Drop for Device {
    fn drop(&mut self) {
        // SAFETY: every object made from this device holds an Arc<Device>, so all are gone;
        // the allocator's memory must be released before the device itself.
        unsafe {
            let _ = self.raw.device_wait_idle();
            if let Ok(fence) = self.fence.lock() {
                if *fence != vk::Fence::null() {
                    self.raw.destroy_fence(*fence, None);
                }
            }
            if let Ok(pool) = self.command_pool.lock() {
                if *pool != vk::CommandPool::null() {
                    self.raw.destroy_command_pool(*pool, None);
                }
            }
            ManuallyDrop::drop(&mut self.allocator);
            self.raw.destroy_device(None);
        }
    }
}
