//! The window's side of a frame: the swapchain (made again on a resize, a minimise ending, or
//! an out-of-date or suboptimal present), the composed picture blitted onto the acquired
//! image, the panel drawn over it by egui, the present, and a screenshot of what was presented.

use super::compose::{picture_format, ComposePass, Sources};
use super::settings::Settings;
use crate::error::{Error, Result};
use crate::vk::{Acquired, Buffer, CommandBuffer, Device, Image, ImageUse, Semaphore, Surface, Swapchain, SwapchainRequest};
use ash::vk;
use egui_ash_renderer::allocator::DefaultAllocator;
use egui_ash_renderer::{DynamicRendering, Options, RenderMode, Renderer};
use gpu_allocator::MemoryLocation;
use std::sync::Arc;

/// The panel, tessellated, for one frame.
pub struct Overlay<'a> {
    pub primitives: &'a [egui::ClippedPrimitive],
    pub textures: &'a egui::TexturesDelta,
    pub pixels_per_point: f32,
}

/// What presenting a frame did.
pub enum Presented {
    /// Presented at this size; with the screenshot's RGBA8 pixels when one was asked for.
    Shown { width: u32, height: u32, screenshot: Option<Vec<u8>> },
    /// Nothing to present to (the window has no area), or the swapchain was out of date and is
    /// made again on the next frame.
    Skipped,
}

/// A command pool of the panel renderer's own (it allocates and submits its texture uploads).
struct UploadPool {
    device: Arc<Device>,
    raw: vk::CommandPool,
}

impl Drop for UploadPool {
    fn drop(&mut self) {
        // SAFETY: the renderer's uploads are waited for (queue idle) before it returns.
        unsafe { self.device.raw().destroy_command_pool(self.raw, None) };
    }
}

pub struct Screen {
    // Field order is drop order: the renderer's objects before its pool, the swapchain before
    // the surface, everything before the device.
    panel: Option<Renderer<DefaultAllocator>>,
    upload_pool: UploadPool,
    picture: Option<Image>,
    readback: Option<Buffer>,
    cmd: CommandBuffer,
    acquired: Semaphore,
    swapchain: Option<Swapchain>,
    surface: Arc<Surface>,
    compose: ComposePass,
    device: Arc<Device>,
    vsync: bool,
    /// The window's size, as last told.
    size: (u32, u32),
    /// The swapchain must be made again before the next frame.
    stale: bool,
    /// Notes on what the surface could not give (printed once each by the caller).
    pub notes: Vec<String>,
}

impl Screen {
    pub fn new(device: &Arc<Device>, surface: Arc<Surface>, size: (u32, u32), vsync: bool) -> Result<Screen> {
        let info = vk::CommandPoolCreateInfo::default().queue_family_index(device.queue_family_index()).flags(vk::CommandPoolCreateFlags::RESET_COMMAND_BUFFER);
        // SAFETY: a valid device and create info.
        let raw = unsafe { device.raw().create_command_pool(&info, None) }.map_err(|result| Error::Vulkan { call: "vkCreateCommandPool", result })?;
        Ok(Screen {
            panel: None,
            upload_pool: UploadPool { device: device.clone(), raw },
            picture: None,
            readback: None,
            cmd: device.command_buffer("present")?,
            acquired: Semaphore::new(device, "image acquired")?,
            swapchain: None,
            surface,
            compose: ComposePass::new(device)?,
            device: device.clone(),
            vsync,
            size,
            stale: true,
            notes: Vec::new(),
        })
    }

    /// The window's new size: the swapchain is made again before the next frame.
    pub fn resize(&mut self, width: u32, height: u32) {
        self.size = (width, height);
        self.stale = true;
    }

    /// The size frames are presented at now (the swapchain's extent), if there is a swapchain.
    pub fn extent(&self) -> Option<(u32, u32)> {
        self.swapchain.as_ref().map(|s| (s.extent.width, s.extent.height))
    }

    /// The present mode in use.
    pub fn present_mode(&self) -> Option<vk::PresentModeKHR> {
        self.swapchain.as_ref().map(|s| s.present_mode)
    }

    /// Makes the swapchain, the picture and the readback for the window's size; false when the
    /// window has no area.
    fn remake(&mut self) -> Result<bool> {
        let (width, height) = self.size;
        if width == 0 || height == 0 {
            return Ok(false);
        }
        let old = self.swapchain.take();
        let old_format = old.as_ref().map(|s| s.format.format);
        let request = SwapchainRequest { width, height, vsync: self.vsync };
        let (swapchain, notes) = match Swapchain::new(&self.device, &self.surface, request, old) {
            Ok(made) => made,
            // Minimised between the resize event and now.
            Err(Error::Presentation(message)) if message.contains("no area") => return Ok(false),
            Err(e) => return Err(e),
        };
        for note in notes {
            if !self.notes.contains(&note) {
                self.notes.push(note);
            }
        }
        let extent = swapchain.extent;
        let usage = vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::TRANSFER_SRC;
        self.picture = Some(Image::new(&self.device, "view picture", extent.width, extent.height, picture_format(swapchain.encodes_srgb), usage)?);
        self.readback = Some(Buffer::new(&self.device, "screenshot", extent.width as u64 * extent.height as u64 * 8, vk::BufferUsageFlags::TRANSFER_DST, MemoryLocation::GpuToCpu)?);
        let rendering = DynamicRendering { color_attachment_format: swapchain.format.format, depth_attachment_format: None, stencil_attachment_format: None };
        match &mut self.panel {
            None => {
                let options = Options { in_flight_frames: 1, srgb_framebuffer: swapchain.encodes_srgb, ..Options::default() };
                let panel = Renderer::with_default_allocator(&self.device.instance.raw, self.device.physical, self.device.raw().clone(), RenderMode::DynamicRendering(rendering), options)
                    .map_err(|e| Error::Presentation(format!("the panel's renderer: {e}")))?;
                self.panel = Some(panel);
            }
            // Another format: the same renderer (and the textures egui sent it once) with a new pipeline.
            Some(panel) if old_format != Some(swapchain.format.format) => {
                panel.set_render_mode(RenderMode::DynamicRendering(rendering)).map_err(|e| Error::Presentation(format!("the panel's renderer: {e}")))?;
            }
            Some(_) => {}
        }
        self.swapchain = Some(swapchain);
        self.stale = false;
        Ok(true)
    }

    /// The picture of `settings` from `sources`, with `overlay` drawn over it, presented; and
    /// read back when `screenshot` (the swapchain image after the panel, or the composed
    /// picture where the surface's images cannot be copied from).
    pub fn present(&mut self, sources: &Sources, settings: &Settings, overlay: Option<Overlay>, screenshot: bool) -> Result<Presented> {
        if self.stale && !self.remake()? {
            return Ok(Presented::Skipped);
        }
        let swapchain = self.swapchain.as_ref().ok_or_else(|| Error::Other("no swapchain".into()))?;
        let index = match swapchain.acquire(&self.acquired)? {
            Acquired::Image { index, suboptimal } => {
                self.stale |= suboptimal;
                index
            }
            Acquired::OutOfDate => {
                self.stale = true;
                return Ok(Presented::Skipped);
            }
            Acquired::NotYet => return Ok(Presented::Skipped),
        };
        let picture = self.picture.as_ref().ok_or_else(|| Error::Other("no picture".into()))?;
        let panel = self.panel.as_mut().ok_or_else(|| Error::Other("no panel renderer".into()))?;
        if let Some(overlay) = &overlay {
            for (id, deltas) in &overlay.textures.set {
                for delta in deltas {
                    // The renderer submits its upload itself: under the queue's lock.
                    let pool = self.upload_pool.raw;
                    self.device.with_queue(|queue| panel.set_texture(queue, pool, *id, delta))?.map_err(|e| Error::Presentation(format!("the panel's textures: {e}")))?;
                }
            }
        }
        let (width, height) = (swapchain.extent.width, swapchain.extent.height);
        let cmd = &self.cmd;
        cmd.begin()?;
        self.compose.record(cmd, sources, settings, picture, swapchain.encodes_srgb)?;
        swapchain.transition(cmd, index, ImageUse::Acquired, ImageUse::TransferDst);
        swapchain.blit_from(cmd, picture, index);
        swapchain.transition(cmd, index, ImageUse::TransferDst, ImageUse::ColourTargetBlended);
        if let Some(overlay) = &overlay {
            let attachment = [vk::RenderingAttachmentInfo::default()
                .image_view(swapchain.view(index))
                .image_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL)
                .load_op(vk::AttachmentLoadOp::LOAD)
                .store_op(vk::AttachmentStoreOp::STORE)];
            let area = vk::Rect2D { offset: vk::Offset2D::default(), extent: swapchain.extent };
            let rendering = vk::RenderingInfo::default().render_area(area).layer_count(1).color_attachments(&attachment);
            // SAFETY: recording; the view is the acquired image's, in COLOR_ATTACHMENT_OPTIMAL.
            unsafe { self.device.raw().cmd_begin_rendering(cmd.raw(), &rendering) };
            panel.cmd_draw(cmd.raw(), swapchain.extent, overlay.pixels_per_point, overlay.primitives).map_err(|e| Error::Presentation(format!("the panel: {e}")))?;
            // SAFETY: ends the rendering begun above.
            unsafe { self.device.raw().cmd_end_rendering(cmd.raw()) };
        }
        let readback = self.readback.as_ref().ok_or_else(|| Error::Other("no readback".into()))?;
        let from_swapchain = screenshot && swapchain.can_read_back;
        if from_swapchain {
            swapchain.transition(cmd, index, ImageUse::ColourTargetBlended, ImageUse::TransferSrc);
            swapchain.copy_to_buffer(cmd, index, readback);
            swapchain.transition(cmd, index, ImageUse::TransferSrc, ImageUse::Present);
        } else {
            swapchain.transition(cmd, index, ImageUse::ColourTargetBlended, ImageUse::Present);
            if screenshot {
                picture.copy_to_buffer(cmd, ImageUse::TransferSrc.layout(), readback);
            }
        }
        if screenshot {
            cmd.memory_barrier(vk::PipelineStageFlags::TRANSFER, vk::AccessFlags::TRANSFER_WRITE, vk::PipelineStageFlags::HOST, vk::AccessFlags::HOST_READ);
        }
        cmd.end()?;
        let rendered = swapchain.rendered(index);
        self.device.submit_with_semaphores_and_wait(cmd, &[(self.acquired.raw, vk::PipelineStageFlags::TRANSFER)], &[rendered.raw])?;
        if let Some(overlay) = &overlay {
            for &id in &overlay.textures.free {
                panel.free_texture(id).map_err(|e| Error::Presentation(format!("the panel's textures: {e}")))?;
            }
        }
        let fresh = swapchain.present(index)?;
        self.stale |= !fresh;
        let screenshot = if !screenshot {
            None
        } else if from_swapchain {
            let mut texels: Vec<u8> = readback.read(width as usize * height as usize * 4)?;
            swapchain.to_rgba8(&mut texels);
            Some(texels)
        } else if swapchain.encodes_srgb {
            let halves: Vec<u16> = readback.read(width as usize * height as usize * 4)?;
            Some(halves.into_iter().map(linear_half_to_byte).collect())
        } else {
            Some(readback.read::<u8>(width as usize * height as usize * 4)?)
        };
        Ok(Presented::Shown { width, height, screenshot })
    }
}

/// A linear picture's channel (an f16) as the byte an sRGB swapchain would hold.
fn linear_half_to_byte(half: u16) -> u8 {
    let value = half::f16::from_bits(half).to_f32().clamp(0.0, 1.0);
    let encoded = if value <= 0.0031308 { value * 12.92 } else { 1.055 * value.powf(1.0 / 2.4) - 0.055 };
    (encoded * 255.0).round() as u8
}

#[cfg(test)]
mod tests {
    use super::linear_half_to_byte;

    #[test]
    fn a_linear_half_becomes_its_srgb_byte() {
        assert_eq!(linear_half_to_byte(0x0000), 0); // 0
        assert_eq!(linear_half_to_byte(0x3C00), 255); // 1
        // 0.5 encodes as 1.055 · 0.5^(1/2.4) − 0.055 = 0.73536, × 255 = 187.5: 188
        assert_eq!(linear_half_to_byte(0x3800), 188);
        // the linear segment: 2^-10 × 12.92 × 255 = 3.2: 3
        assert_eq!(linear_half_to_byte(0x1400), 3);
        assert_eq!(linear_half_to_byte(0xBC00), 0); // −1 clamps to 0
        assert_eq!(linear_half_to_byte(0x7C00), 255); // +∞ clamps to 1
    }
}
