//! Shader modules, descriptor sets and compute/graphics pipelines.

use super::Device;
use crate::error::{Result, VkResultExt};
use ash::vk;
use std::sync::Arc;

/// A shader module, alive only while a pipeline is created from it.
struct ShaderModule<'a> {
    device: &'a Device,
    raw: vk::ShaderModule,
}

impl<'a> ShaderModule<'a> {
    fn new(device: &'a Device, name: &str, words: &[u32]) -> Result<ShaderModule<'a>> {
        let info = vk::ShaderModuleCreateInfo::default().code(words);
        // SAFETY: `words` is SPIR-V produced by build.rs.
        let raw = unsafe { device.raw.create_shader_module(&info, None) }.call("vkCreateShaderModule")?;
        device.set_name(raw, name);
        Ok(ShaderModule { device, raw })
    }
}

impl Drop for ShaderModule<'_> {
    fn drop(&mut self) {
        // SAFETY: pipelines do not need their modules after creation.
        unsafe { self.device.raw.destroy_shader_module(self.raw, None) };
    }
}

pub struct DescriptorSetLayout {
    device: Arc<Device>,
    pub(crate) raw: vk::DescriptorSetLayout,
    bindings: Vec<(u32, vk::DescriptorType, u32)>,
}

impl DescriptorSetLayout {
    /// A layout of `bindings` (binding, type, descriptor count), visible to `stages`.
    pub fn with_counts(device: &Arc<Device>, name: &str, bindings: &[(u32, vk::DescriptorType, u32)], stages: vk::ShaderStageFlags) -> Result<Self> {
        let raw_bindings: Vec<_> = bindings
            .iter()
            .map(|&(binding, ty, count)| {
                vk::DescriptorSetLayoutBinding::default().binding(binding).descriptor_type(ty).descriptor_count(count).stage_flags(stages)
            })
            .collect();
        let info = vk::DescriptorSetLayoutCreateInfo::default().bindings(&raw_bindings);
        // SAFETY: valid device and create info.
        let raw = unsafe { device.raw.create_descriptor_set_layout(&info, None) }.call("vkCreateDescriptorSetLayout")?;
        device.set_name(raw, name);
        Ok(DescriptorSetLayout { device: device.clone(), raw, bindings: bindings.to_vec() })
    }
}

impl Drop for DescriptorSetLayout {
    fn drop(&mut self) {
        // SAFETY: sets and layouts made from it hold no reference to it after creation.
        unsafe { self.device.raw.destroy_descriptor_set_layout(self.raw, None) };
    }
}

pub struct PipelineLayout {
    device: Arc<Device>,
    pub(crate) raw: vk::PipelineLayout,
}

impl PipelineLayout {
    pub fn new(device: &Arc<Device>, name: &str, sets: &[&DescriptorSetLayout], push: Option<vk::PushConstantRange>) -> Result<Self> {
        let set_layouts: Vec<_> = sets.iter().map(|s| s.raw).collect();
        let ranges: Vec<_> = push.into_iter().collect();
        let info = vk::PipelineLayoutCreateInfo::default().set_layouts(&set_layouts).push_constant_ranges(&ranges);
        // SAFETY: valid device and create info.
        let raw = unsafe { device.raw.create_pipeline_layout(&info, None) }.call("vkCreatePipelineLayout")?;
        device.set_name(raw, name);
        Ok(PipelineLayout { device: device.clone(), raw })
    }
}

impl Drop for PipelineLayout {
    fn drop(&mut self) {
        // SAFETY: no pending submission uses it.
        unsafe { self.device.raw.destroy_pipeline_layout(self.raw, None) };
    }
}

pub struct ComputePipeline {
    device: Arc<Device>,
    pub(crate) raw: vk::Pipeline,
}

impl ComputePipeline {
    /// A compute pipeline with `int` specialisation constants, as (constant_id, value) pairs.
    pub fn specialised(device: &Arc<Device>, name: &str, layout: &PipelineLayout, words: &[u32], constants: &[(u32, i32)]) -> Result<Self> {
        let module = ShaderModule::new(device, name, words)?;
        let entries: Vec<vk::SpecializationMapEntry> = constants
            .iter()
            .enumerate()
            .map(|(i, &(id, _))| vk::SpecializationMapEntry { constant_id: id, offset: 4 * i as u32, size: 4 })
            .collect();
        let data: Vec<u8> = constants.iter().flat_map(|(_, c)| c.to_ne_bytes()).collect();
        let specialization = vk::SpecializationInfo::default().map_entries(&entries).data(&data);
        let mut stage = vk::PipelineShaderStageCreateInfo::default().stage(vk::ShaderStageFlags::COMPUTE).module(module.raw).name(c"main");
        if !constants.is_empty() {
            stage = stage.specialization_info(&specialization);
        }
        // DISPATCH_BASE: a dispatch may start at a workgroup other than (0, 0, 0), so a long
        // pass can be split into bands of rows (`AoPasses::run_tiled`).
        let info = [vk::ComputePipelineCreateInfo::default().stage(stage).layout(layout.raw).flags(vk::PipelineCreateFlags::DISPATCH_BASE)];
        // SAFETY: valid module and layout.
        let raw = unsafe { device.raw.create_compute_pipelines(vk::PipelineCache::null(), &info, None) }
            .map_err(|(_, result)| result)
            .call("vkCreateComputePipelines")?[0];
        device.set_name(raw, name);
        Ok(ComputePipeline { device: device.clone(), raw })
    }
}

impl Drop for ComputePipeline {
    fn drop(&mut self) {
        // SAFETY: no pending submission uses it.
        unsafe { self.device.raw.destroy_pipeline(self.raw, None) };
    }
}

/// A rasterisation pipeline over the mesh vertex layout (interleaved position, normal, albedo:
/// 36 bytes), for the G-buffer (colour targets + depth) and shadow (depth only) passes.
pub struct GraphicsPipeline {
    device: Arc<Device>,
    pub(crate) raw: vk::Pipeline,
}

/// Bytes per mesh vertex: position, normal and albedo, three `vec3` each.
pub const VERTEX_STRIDE: u32 = 36;

impl GraphicsPipeline {
    /// `fragment = None` makes a depth-only pipeline; the vertex shader is fed the first
    /// `attributes` of (position, normal, albedo), at locations 0, 1, 2.
    #[allow(clippy::too_many_arguments)]
    pub fn new_raster(
        device: &Arc<Device>,
        name: &str,
        layout: &PipelineLayout,
        vertex: &[u32],
        fragment: Option<&[u32]>,
        colour_formats: &[vk::Format],
        depth_format: vk::Format,
        attributes: usize,
    ) -> Result<Self> {
        let vs = ShaderModule::new(device, &format!("{name} vs"), vertex)?;
        let fs = match fragment {
            Some(words) => Some(ShaderModule::new(device, &format!("{name} fs"), words)?),
            None => None,
        };
        let mut stages = vec![vk::PipelineShaderStageCreateInfo::default().stage(vk::ShaderStageFlags::VERTEX).module(vs.raw).name(c"main")];
        if let Some(fs) = &fs {
            stages.push(vk::PipelineShaderStageCreateInfo::default().stage(vk::ShaderStageFlags::FRAGMENT).module(fs.raw).name(c"main"));
        }
        let bindings = [vk::VertexInputBindingDescription { binding: 0, stride: VERTEX_STRIDE, input_rate: vk::VertexInputRate::VERTEX }];
        let all = [
            vk::VertexInputAttributeDescription { location: 0, binding: 0, format: vk::Format::R32G32B32_SFLOAT, offset: 0 },
            vk::VertexInputAttributeDescription { location: 1, binding: 0, format: vk::Format::R32G32B32_SFLOAT, offset: 12 },
            vk::VertexInputAttributeDescription { location: 2, binding: 0, format: vk::Format::R32G32B32_SFLOAT, offset: 24 },
        ];
        let attributes = &all[..attributes.clamp(1, 3)];
        let vertex_input =
            vk::PipelineVertexInputStateCreateInfo::default().vertex_binding_descriptions(&bindings).vertex_attribute_descriptions(attributes);
        let assembly = vk::PipelineInputAssemblyStateCreateInfo::default().topology(vk::PrimitiveTopology::TRIANGLE_LIST);
        let viewport = vk::PipelineViewportStateCreateInfo::default().viewport_count(1).scissor_count(1);
        let raster = vk::PipelineRasterizationStateCreateInfo::default()
            .polygon_mode(vk::PolygonMode::FILL)
            .cull_mode(vk::CullModeFlags::NONE)
            .front_face(vk::FrontFace::COUNTER_CLOCKWISE)
            .line_width(1.0);
        let multisample = vk::PipelineMultisampleStateCreateInfo::default().rasterization_samples(vk::SampleCountFlags::TYPE_1);
        let depth = vk::PipelineDepthStencilStateCreateInfo::default()
            .depth_test_enable(true)
            .depth_write_enable(true)
            .depth_compare_op(vk::CompareOp::LESS);
        let blend_attachments: Vec<_> = colour_formats
            .iter()
            .map(|_| vk::PipelineColorBlendAttachmentState::default().color_write_mask(vk::ColorComponentFlags::RGBA))
            .collect();
        let blend = vk::PipelineColorBlendStateCreateInfo::default().attachments(&blend_attachments);
        let dynamic_states = [vk::DynamicState::VIEWPORT, vk::DynamicState::SCISSOR];
        let dynamic = vk::PipelineDynamicStateCreateInfo::default().dynamic_states(&dynamic_states);
        let mut rendering =
            vk::PipelineRenderingCreateInfo::default().color_attachment_formats(colour_formats).depth_attachment_format(depth_format);
        let info = [vk::GraphicsPipelineCreateInfo::default()
            .stages(&stages)
            .vertex_input_state(&vertex_input)
            .input_assembly_state(&assembly)
            .viewport_state(&viewport)
            .rasterization_state(&raster)
            .multisample_state(&multisample)
            .depth_stencil_state(&depth)
            .color_blend_state(&blend)
            .dynamic_state(&dynamic)
            .layout(layout.raw)
            .push_next(&mut rendering)];
        // SAFETY: all referenced state lives across the call.
        let raw = unsafe { device.raw.create_graphics_pipelines(vk::PipelineCache::null(), &info, None) }
            .map_err(|(_, result)| result)
            .call("vkCreateGraphicsPipelines")?[0];
        device.set_name(raw, name);
        Ok(GraphicsPipeline { device: device.clone(), raw })
    }
}

impl Drop for GraphicsPipeline {
    fn drop(&mut self) {
        // SAFETY: no pending submission uses it.
        unsafe { self.device.raw.destroy_pipeline(self.raw, None) };
    }
}

/// One descriptor set in a pool of its own (the passes need a handful, made once).
pub struct DescriptorSet {
    device: Arc<Device>,
    pool: vk::DescriptorPool,
    pub(crate) raw: vk::DescriptorSet,
}

/// What to bind at one binding.
pub enum Binding<'a> {
    StorageImage(&'a super::Image),
    /// Storage images given by their views (in GENERAL layout), as one array binding: the
    /// levels of a mip chain written one by one.
    StorageImageViews(&'a [vk::ImageView]),
    /// An image read with `texelFetch` and no sampler (all its levels), in GENERAL layout.
    SampledImage(&'a super::Image),
    UniformBuffer(&'a super::Buffer),
    /// A buffer read through its typed view (`texelFetch` on a `textureBuffer`).
    UniformTexelBuffer(&'a super::TexelBuffer),
    /// Depth images sampled with a comparison sampler (shadow maps), in
    /// DEPTH_STENCIL_READ_ONLY_OPTIMAL, as one array binding.
    ShadowMaps(&'a [&'a super::Image], &'a Sampler),
}

impl DescriptorSet {
    pub fn new(device: &Arc<Device>, name: &str, layout: &DescriptorSetLayout) -> Result<Self> {
        let mut sizes: Vec<vk::DescriptorPoolSize> = Vec::new();
        for &(_, ty, count) in &layout.bindings {
            match sizes.iter_mut().find(|s| s.ty == ty) {
                Some(s) => s.descriptor_count += count,
                None => sizes.push(vk::DescriptorPoolSize { ty, descriptor_count: count }),
            }
        }
        let info = vk::DescriptorPoolCreateInfo::default().max_sets(1).pool_sizes(&sizes);
        // SAFETY: valid device and create info.
        let pool = unsafe { device.raw.create_descriptor_pool(&info, None) }.call("vkCreateDescriptorPool")?;
        let mut set = DescriptorSet { device: device.clone(), pool, raw: vk::DescriptorSet::null() };
        device.set_name(pool, &format!("{name} pool"));
        let layouts = [layout.raw];
        let alloc = vk::DescriptorSetAllocateInfo::default().descriptor_pool(pool).set_layouts(&layouts);
        // SAFETY: the pool has room for exactly this set.
        set.raw = unsafe { device.raw.allocate_descriptor_sets(&alloc) }.call("vkAllocateDescriptorSets")?[0];
        device.set_name(set.raw, name);
        Ok(set)
    }

    /// Points the set's bindings at resources (storage images in GENERAL layout).
    pub fn write(&self, bindings: &[(u32, Binding<'_>)]) {
        let images: Vec<Vec<vk::DescriptorImageInfo>> = bindings
            .iter()
            .map(|(_, b)| match b {
                Binding::StorageImage(img) | Binding::SampledImage(img) => {
                    vec![vk::DescriptorImageInfo::default().image_view(img.view).image_layout(vk::ImageLayout::GENERAL)]
                }
                Binding::StorageImageViews(views) => {
                    views.iter().map(|&v| vk::DescriptorImageInfo::default().image_view(v).image_layout(vk::ImageLayout::GENERAL)).collect()
                }
                Binding::ShadowMaps(maps, sampler) => maps
                    .iter()
                    .map(|m| {
                        vk::DescriptorImageInfo::default()
                            .image_view(m.view)
                            .sampler(sampler.raw)
                            .image_layout(vk::ImageLayout::DEPTH_STENCIL_READ_ONLY_OPTIMAL)
                    })
                    .collect(),
                _ => vec![],
            })
            .collect();
        let buffers: Vec<[vk::DescriptorBufferInfo; 1]> = bindings
            .iter()
            .map(|(_, b)| match b {
                Binding::UniformBuffer(buf) => {
                    [vk::DescriptorBufferInfo::default().buffer(buf.raw).offset(0).range(vk::WHOLE_SIZE)]
                }
                _ => [vk::DescriptorBufferInfo::default()],
            })
            .collect();
        let views: Vec<[vk::BufferView; 1]> = bindings
            .iter()
            .map(|(_, b)| match b {
                Binding::UniformTexelBuffer(t) => [t.view],
                _ => [vk::BufferView::null()],
            })
            .collect();
        let writes: Vec<_> = bindings
            .iter()
            .enumerate()
            .map(|(i, (binding, b))| {
                let w = vk::WriteDescriptorSet::default().dst_set(self.raw).dst_binding(*binding);
                match b {
                    Binding::StorageImage(_) | Binding::StorageImageViews(_) => {
                        w.descriptor_type(vk::DescriptorType::STORAGE_IMAGE).image_info(&images[i])
                    }
                    Binding::SampledImage(_) => w.descriptor_type(vk::DescriptorType::SAMPLED_IMAGE).image_info(&images[i]),
                    Binding::ShadowMaps(..) => w.descriptor_type(vk::DescriptorType::COMBINED_IMAGE_SAMPLER).image_info(&images[i]),
                    Binding::UniformBuffer(_) => w.descriptor_type(vk::DescriptorType::UNIFORM_BUFFER).buffer_info(&buffers[i]),
                    Binding::UniformTexelBuffer(_) => w.descriptor_type(vk::DescriptorType::UNIFORM_TEXEL_BUFFER).texel_buffer_view(&views[i]),
                }
            })
            .collect();
        // SAFETY: the set is not in use by a pending submission; the resources are alive.
        unsafe { self.device.raw.update_descriptor_sets(&writes, &[]) };
    }
}

/// A comparison sampler for shadow maps: linear filtering of the depth test (2×2 PCF), clamped.
pub struct Sampler {
    device: Arc<Device>,
    pub(crate) raw: vk::Sampler,
}

impl Sampler {
    pub fn shadow(device: &Arc<Device>, name: &str) -> Result<Sampler> {
        let info = vk::SamplerCreateInfo::default()
            .mag_filter(vk::Filter::LINEAR)
            .min_filter(vk::Filter::LINEAR)
            .address_mode_u(vk::SamplerAddressMode::CLAMP_TO_EDGE)
            .address_mode_v(vk::SamplerAddressMode::CLAMP_TO_EDGE)
            .address_mode_w(vk::SamplerAddressMode::CLAMP_TO_EDGE)
            .compare_enable(true)
            .compare_op(vk::CompareOp::LESS_OR_EQUAL)
            .max_lod(0.0);
        // SAFETY: valid device and create info.
        let raw = unsafe { device.raw.create_sampler(&info, None) }.call("vkCreateSampler")?;
        device.set_name(raw, name);
        Ok(Sampler { device: device.clone(), raw })
    }
}

impl Drop for Sampler {
    fn drop(&mut self) {
        // SAFETY: no pending submission uses it.
        unsafe { self.device.raw.destroy_sampler(self.raw, None) };
    }
}

impl Drop for DescriptorSet {
    fn drop(&mut self) {
        // SAFETY: destroying the pool frees its set; no pending submission uses it.
        unsafe { self.device.raw.destroy_descriptor_pool(self.pool, None) };
    }
}
