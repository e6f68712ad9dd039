//! Presenting to a window: the surface, the swapchain (made again whenever the window's size
//! or the surface changes), and the semaphores that order acquiring, rendering and presenting.
//!
//! The swapchain's format, present mode and usage are chosen from what the surface offers,
//! never assumed, and every choice that departs from what was asked for comes back as a note
//! for the caller to print once.

use super::barrier::{image_barrier, ImageUse};
use super::{Buffer, CommandBuffer, Device, Image, Instance};
use crate::error::{Error, Result, VkResultExt};
use ash::vk;
use raw_window_handle::{RawDisplayHandle, RawWindowHandle};
use std::sync::Arc;

/// A window's Vulkan surface.
pub struct Surface {
    /// The surface is destroyed before the instance it was made from.
    _instance: Arc<Instance>,
    loader: ash::khr::surface::Instance,
    pub(crate) raw: vk::SurfaceKHR,
}

impl Surface {
    /// The surface of the window behind `window` on `display`. The instance must have been
    /// made with `InstanceOptions::presentation` set to `display`.
    ///
    /// # Safety
    /// The window must outlive the surface.
    pub unsafe fn new(instance: &Arc<Instance>, display: RawDisplayHandle, window: RawWindowHandle) -> Result<Surface> {
        // SAFETY: the caller keeps the window alive; the instance enabled the extensions.
        let raw = unsafe { ash_window::create_surface(&instance.entry, &instance.raw, display, window, None) }.call("vkCreate*SurfaceKHR")?;
        let loader = ash::khr::surface::Instance::new(&instance.entry, &instance.raw);
        Ok(Surface { _instance: instance.clone(), loader, raw })
    }

    /// Whether queue family `family` of `physical` can present to this surface.
    pub(crate) fn supported_by(&self, physical: vk::PhysicalDevice, family: u32) -> bool {
        // SAFETY: `physical` came from the instance the surface was made with.
        unsafe { self.loader.get_physical_device_surface_support(physical, family, self.raw) }.unwrap_or(false)
    }
}

impl Drop for Surface {
    fn drop(&mut self) {
        // SAFETY: every swapchain of the surface holds an Arc to it, so all are gone.
        unsafe { self.loader.destroy_surface(self.raw, None) };
    }
}

/// A binary semaphore.
pub struct Semaphore {
    device: Arc<Device>,
    pub(crate) raw: vk::Semaphore,
}

impl Semaphore {
    pub fn new(device: &Arc<Device>, name: &str) -> Result<Semaphore> {
        // SAFETY: a valid device.
        let raw = unsafe { device.raw.create_semaphore(&vk::SemaphoreCreateInfo::default(), None) }.call("vkCreateSemaphore")?;
        device.set_name(raw, name);
        Ok(Semaphore { device: device.clone(), raw })
    }
}

impl Drop for Semaphore {
    fn drop(&mut self) {
        // SAFETY: owners wait for the device to go idle before dropping what a submission or a
        // present waits on.
        unsafe { self.device.raw.destroy_semaphore(self.raw, None) };
    }
}

/// What the swapchain should be.
#[derive(Clone, Copy, Debug)]
pub struct SwapchainRequest {
    pub width: u32,
    pub height: u32,
    /// FIFO (wait for the vertical blank) when true; MAILBOX, else IMMEDIATE, when false.
    pub vsync: bool,
}

/// What acquiring an image found.
pub enum Acquired {
    /// The image to draw into, and whether the swapchain no longer matches the surface
    /// exactly (still presentable; make it again after this frame).
    Image { index: u32, suboptimal: bool },
    /// The swapchain no longer fits the surface: make it again before drawing.
    OutOfDate,
    /// No image within the timeout (the window is hidden): try again on the next frame.
    NotYet,
}

/// The longest [`Swapchain::acquire`] waits.
pub const ACQUIRE_TIMEOUT: std::time::Duration = std::time::Duration::from_millis(100);

pub struct Swapchain {
    device: Arc<Device>,
    _surface: Arc<Surface>,
    loader: ash::khr::swapchain::Device,
    raw: vk::SwapchainKHR,
    images: Vec<vk::Image>,
    views: Vec<vk::ImageView>,
    /// Signalled by the frame that draws image i, waited for by its present: one per image,
    /// because a present's wait is known to be over only once its image is acquired again.
    rendered: Vec<Semaphore>,
    pub format: vk::SurfaceFormatKHR,
    /// The format stores sRGB-encoded values and encodes what is written to it (an `_SRGB`
    /// format): what is blitted or drawn must then be linear.
    pub encodes_srgb: bool,
    pub extent: vk::Extent2D,
    pub present_mode: vk::PresentModeKHR,
    /// The images can be copied from (`TRANSFER_SRC`): a screenshot reads what is presented.
    pub can_read_back: bool,
}

/// The formats the presented picture is written in, best first: 8-bit UNORM (the picture's
/// values are already display-encoded) before the `_SRGB` twins.
const PREFERRED_FORMATS: &[vk::Format] = &[
    vk::Format::B8G8R8A8_UNORM,
    vk::Format::R8G8B8A8_UNORM,
    vk::Format::A8B8G8R8_UNORM_PACK32,
    vk::Format::B8G8R8A8_SRGB,
    vk::Format::R8G8B8A8_SRGB,
    vk::Format::A8B8G8R8_SRGB_PACK32,
];

fn is_srgb(format: vk::Format) -> bool {
    matches!(format, vk::Format::B8G8R8A8_SRGB | vk::Format::R8G8B8A8_SRGB | vk::Format::A8B8G8R8_SRGB_PACK32)
}

impl Swapchain {
    /// A swapchain for `surface` as `request` asks, replacing `old` (whose images must no
    /// longer be in use). Returns notes on every choice that departs from the request.
    pub fn new(device: &Arc<Device>, surface: &Arc<Surface>, request: SwapchainRequest, old: Option<Swapchain>) -> Result<(Swapchain, Vec<String>)> {
        if !device.presents {
            return Err(Error::Presentation("the device was opened without presentation (use Device::presenting)".into()));
        }
        let mut notes = Vec::new();
        let physical = device.physical;
        // SAFETY: queries of a live surface on the device's physical device.
        let (caps, formats, modes) = unsafe {
            (
                surface.loader.get_physical_device_surface_capabilities(physical, surface.raw).call("vkGetPhysicalDeviceSurfaceCapabilitiesKHR")?,
                surface.loader.get_physical_device_surface_formats(physical, surface.raw).call("vkGetPhysicalDeviceSurfaceFormatsKHR")?,
                surface.loader.get_physical_device_surface_present_modes(physical, surface.raw).call("vkGetPhysicalDeviceSurfacePresentModesKHR")?,
            )
        };
        let format = PREFERRED_FORMATS
            .iter()
            .find_map(|&f| formats.iter().find(|s| s.format == f && s.color_space == vk::ColorSpaceKHR::SRGB_NONLINEAR).copied())
            .or_else(|| formats.iter().find(|s| s.color_space == vk::ColorSpaceKHR::SRGB_NONLINEAR).copied())
            .or_else(|| formats.first().copied())
            .ok_or_else(|| Error::Presentation("the surface offers no format".into()))?;
        // SAFETY: a query of the device's physical device.
        let features = unsafe { device.instance.raw.get_physical_device_format_properties(physical, format.format) }.optimal_tiling_features;
        if !features.contains(vk::FormatFeatureFlags::BLIT_DST) {
            return Err(Error::Presentation(format!("the surface's format {:?} cannot be blitted to", format.format)));
        }
        if !PREFERRED_FORMATS[..3].contains(&format.format) {
            notes.push(format!("the surface offers no 8-bit UNORM format: presenting in {:?} ({:?})", format.format, format.color_space));
        }
        let wanted_modes: &[vk::PresentModeKHR] =
            if request.vsync { &[vk::PresentModeKHR::FIFO] } else { &[vk::PresentModeKHR::MAILBOX, vk::PresentModeKHR::IMMEDIATE] };
        // FIFO is the one mode every surface must offer.
        let present_mode = wanted_modes.iter().copied().find(|m| modes.contains(m)).unwrap_or(vk::PresentModeKHR::FIFO);
        if !wanted_modes.contains(&present_mode) {
            notes.push(format!("the surface offers neither MAILBOX nor IMMEDIATE (it offers {modes:?}): presenting with FIFO (vsync)"));
        }
        let extent = if caps.current_extent.width != u32::MAX {
            caps.current_extent
        } else {
            vk::Extent2D {
                width: request.width.clamp(caps.min_image_extent.width, caps.max_image_extent.width),
                height: request.height.clamp(caps.min_image_extent.height, caps.max_image_extent.height),
            }
        };
        if extent.width == 0 || extent.height == 0 {
            return Err(Error::Presentation("the window has no area (minimised): nothing to present to".into()));
        }
        let needed = vk::ImageUsageFlags::TRANSFER_DST | vk::ImageUsageFlags::COLOR_ATTACHMENT;
        if !caps.supported_usage_flags.contains(needed) {
            return Err(Error::Presentation(format!(
                "the surface's images cannot be blitted to and drawn into (they support {:?})",
                caps.supported_usage_flags
            )));
        }
        // A screenshot converts 4-byte RGBA or BGRA texels: other formats read the picture instead.
        let can_read_back = caps.supported_usage_flags.contains(vk::ImageUsageFlags::TRANSFER_SRC) && PREFERRED_FORMATS.contains(&format.format);
        if !can_read_back {
            notes.push("the surface's images cannot be copied from as 8-bit RGBA: a screenshot reads the composed picture, before the panel is drawn".into());
        }
        let usage = if can_read_back { needed | vk::ImageUsageFlags::TRANSFER_SRC } else { needed };
        let image_count = if caps.max_image_count > 0 { (caps.min_image_count + 1).min(caps.max_image_count) } else { caps.min_image_count + 1 };
        let composite = [vk::CompositeAlphaFlagsKHR::OPAQUE, vk::CompositeAlphaFlagsKHR::INHERIT, vk::CompositeAlphaFlagsKHR::PRE_MULTIPLIED, vk::CompositeAlphaFlagsKHR::POST_MULTIPLIED]
            .into_iter()
            .find(|&c| caps.supported_composite_alpha.contains(c))
            .unwrap_or(vk::CompositeAlphaFlagsKHR::OPAQUE);
        let loader = ash::khr::swapchain::Device::new(&device.instance.raw, &device.raw);
        let info = vk::SwapchainCreateInfoKHR::default()
            .surface(surface.raw)
            .min_image_count(image_count)
            .image_format(format.format)
            .image_color_space(format.color_space)
            .image_extent(extent)
            .image_array_layers(1)
            .image_usage(usage)
            .image_sharing_mode(vk::SharingMode::EXCLUSIVE)
            .pre_transform(caps.current_transform)
            .composite_alpha(composite)
            .present_mode(present_mode)
            .clipped(true)
            .old_swapchain(old.as_ref().map_or(vk::SwapchainKHR::null(), |o| o.raw));
        // SAFETY: valid create info; the old swapchain (if any) is retired by this call.
        let raw = unsafe { loader.create_swapchain(&info, None) }.call("vkCreateSwapchainKHR")?;
        // The old swapchain's images are idle once the device is (every frame is waited for).
        drop(old);
        let mut swapchain = Swapchain {
            device: device.clone(),
            _surface: surface.clone(),
            loader,
            raw,
            images: Vec::new(),
            views: Vec::new(),
            rendered: Vec::new(),
            format,
            encodes_srgb: is_srgb(format.format),
            extent,
            present_mode,
            can_read_back,
        };
        // SAFETY: a live swapchain.
        swapchain.images = unsafe { swapchain.loader.get_swapchain_images(raw) }.call("vkGetSwapchainImagesKHR")?;
        for (i, &image) in swapchain.images.clone().iter().enumerate() {
            let range = colour_range();
            let view_info = vk::ImageViewCreateInfo::default().image(image).view_type(vk::ImageViewType::TYPE_2D).format(format.format).subresource_range(range);
            // SAFETY: the image belongs to the swapchain.
            let view = unsafe { device.raw.create_image_view(&view_info, None) }.call("vkCreateImageView")?;
            swapchain.views.push(view);
            swapchain.rendered.push(Semaphore::new(device, &format!("swapchain image {i} rendered"))?);
        }
        Ok((swapchain, notes))
    }

    pub fn image_count(&self) -> usize {
        self.images.len()
    }

    /// The view of image `index`, for drawing into it.
    pub fn view(&self, index: u32) -> vk::ImageView {
        self.views[index as usize]
    }

    /// The semaphore the frame that draws image `index` signals and its present waits for.
    pub fn rendered(&self, index: u32) -> &Semaphore {
        &self.rendered[index as usize]
    }

    /// Acquires the next image, `signal` signalled when it may be written; waits at most
    /// [`ACQUIRE_TIMEOUT`] (a hidden window may give no image for a long while, and the event
    /// loop must go on).
    pub fn acquire(&self, signal: &Semaphore) -> Result<Acquired> {
        // SAFETY: a live swapchain; `signal` is unsignalled (each acquire's is waited for by
        // the frame's submission, which is waited for before the next acquire, and a timed-out
        // acquire signals nothing).
        match unsafe { self.loader.acquire_next_image(self.raw, ACQUIRE_TIMEOUT.as_nanos() as u64, signal.raw, vk::Fence::null()) } {
            Ok((index, suboptimal)) => Ok(Acquired::Image { index, suboptimal }),
            Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => Ok(Acquired::OutOfDate),
            Err(vk::Result::TIMEOUT | vk::Result::NOT_READY) => Ok(Acquired::NotYet),
            Err(result) => Err(Error::Vulkan { call: "vkAcquireNextImageKHR", result }),
        }
    }

    /// Presents image `index` once its [`Swapchain::rendered`] semaphore is signalled.
    /// Returns false when the swapchain should be made again (out of date or suboptimal).
    pub fn present(&self, index: u32) -> Result<bool> {
        let swapchains = [self.raw];
        let indices = [index];
        let waits = [self.rendered[index as usize].raw];
        let info = vk::PresentInfoKHR::default().wait_semaphores(&waits).swapchains(&swapchains).image_indices(&indices);
        // SAFETY: the image was acquired and drawn by a submission that signals `waits`.
        match self.device.with_queue(|queue| unsafe { self.loader.queue_present(queue, &info) })? {
            Ok(suboptimal) => Ok(!suboptimal),
            Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => Ok(false),
            Err(result) => Err(Error::Vulkan { call: "vkQueuePresentKHR", result }),
        }
    }

    /// Records the barrier of image `index` from one use to the next (from
    /// [`ImageUse::Acquired`], its contents are discarded).
    pub fn transition(&self, cmd: &CommandBuffer, index: u32, before: ImageUse, after: ImageUse) {
        let barrier = [image_barrier(self.images[index as usize], colour_range(), before, after, before == ImageUse::Acquired)];
        // SAFETY: recording; the image belongs to the swapchain, which outlives the submission.
        unsafe { self.device.raw.cmd_pipeline_barrier(cmd.raw, before.stages(), after.stages(), vk::DependencyFlags::empty(), &[], &[], &barrier) };
    }

    /// Records a blit of the whole of `source` (in TRANSFER_SRC_OPTIMAL) onto the whole of image
    /// `index` (in TRANSFER_DST_OPTIMAL), converting the format; nearest filtering, as the
    /// sizes match.
    pub fn blit_from(&self, cmd: &CommandBuffer, source: &Image, index: u32) {
        let layers = vk::ImageSubresourceLayers { aspect_mask: vk::ImageAspectFlags::COLOR, mip_level: 0, base_array_layer: 0, layer_count: 1 };
        let corner = |w: u32, h: u32| [vk::Offset3D::default(), vk::Offset3D { x: w as i32, y: h as i32, z: 1 }];
        let region = [vk::ImageBlit::default()
            .src_subresource(layers)
            .src_offsets(corner(source.width, source.height))
            .dst_subresource(layers)
            .dst_offsets(corner(self.extent.width, self.extent.height))];
        // SAFETY: recording; both images are alive and in the layouts named.
        unsafe {
            self.device.raw.cmd_blit_image(
                cmd.raw,
                source.raw,
                vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                self.images[index as usize],
                vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                &region,
                vk::Filter::NEAREST,
            )
        };
    }

    /// Records a copy of image `index` (in TRANSFER_SRC_OPTIMAL) into `buffer`, tightly packed,
    /// 4 bytes a pixel in the swapchain's format. Only when [`Swapchain::can_read_back`].
    pub fn copy_to_buffer(&self, cmd: &CommandBuffer, index: u32, buffer: &Buffer) {
        let region = [vk::BufferImageCopy::default()
            .image_subresource(vk::ImageSubresourceLayers { aspect_mask: vk::ImageAspectFlags::COLOR, mip_level: 0, base_array_layer: 0, layer_count: 1 })
            .image_extent(vk::Extent3D { width: self.extent.width, height: self.extent.height, depth: 1 })];
        // SAFETY: recording; the buffer holds width × height × 4 bytes (the caller sizes it).
        unsafe {
            self.device.raw.cmd_copy_image_to_buffer(cmd.raw, self.images[index as usize], vk::ImageLayout::TRANSFER_SRC_OPTIMAL, buffer.raw, &region)
        };
    }

    /// RGBA8 pixels from 4-byte texels of this swapchain's format (as [`Swapchain::copy_to_buffer`] wrote them).
    pub fn to_rgba8(&self, texels: &mut [u8]) {
        if matches!(self.format.format, vk::Format::B8G8R8A8_UNORM | vk::Format::B8G8R8A8_SRGB) {
            for px in texels.chunks_exact_mut(4) {
                px.swap(0, 2);
            }
        }
    }
}

fn colour_range() -> vk::ImageSubresourceRange {
    vk::ImageSubresourceRange { aspect_mask: vk::ImageAspectFlags::COLOR, base_mip_level: 0, level_count: 1, base_array_layer: 0, layer_count: 1 }
}

impl Drop for Swapchain {
    fn drop(&mut self) {
        // SAFETY: waits until no submission or present uses the images or semaphores (under
        // the queue's lock: vkDeviceWaitIdle needs every queue externally synchronised).
        let _ = self.device.with_queue(|_| unsafe { self.device.raw.device_wait_idle() });
        // SAFETY: the device is idle; the views and the swapchain are this value's own.
        unsafe {
            for &view in &self.views {
                self.device.raw.destroy_image_view(view, None);
            }
            self.loader.destroy_swapchain(self.raw, None);
        }
    }
}
